// k-fold cross-validation: block boundaries, equivalence with training on the other blocks by
// hand, classification scored at the original rate after upsampling.
#include <catch2/catch.hpp>

#include <cmath>

#include "rcnav/engine/classification.hpp"
#include "rcnav/engine/cross_validation.hpp"
#include "rcnav/engine/metrics.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/ridge.hpp"
#include "random_data.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_engine_cross_validation {

using namespace rcnav;
using namespace rcnav::engine;
using rcnav::test::random_matrix;

TEST_CASE("contiguous blocks cover the rows, and the first rows mod k blocks are one longer", "[cv]") {
  CHECK(contiguous_blocks(10, 3) == std::vector<Block>{{0, 4}, {4, 7}, {7, 10}});
  CHECK(contiguous_blocks(9, 3) == std::vector<Block>{{0, 3}, {3, 6}, {6, 9}});
  const auto b = contiguous_blocks(126000 / 20, 7);  // ch4.event.sinar at d_t = 20
  REQUIRE(b.size() == 7);
  CHECK(b.front().begin == 0);
  CHECK(b.back().end == 6300);
  for (const Block& x : b) CHECK(x.size() == 900);
  CHECK(contiguous_blocks(5, 5).back() == Block{4, 5});
  CHECK_THROWS_AS(contiguous_blocks(4, 5), InvalidArgument);
  CHECK_THROWS_AS(contiguous_blocks(4, 0), InvalidArgument);
}

TEST_CASE("each fold equals ridge on the other blocks' rows of one harvest", "[cv]") {
  ReservoirSpec s;
  s.size = 20;
  s.warmup = 30;
  s.ridge = 1e-3;
  s.spectral_radius = 0.9;
  const Esn esn = Esn::generate(s, 2, 1);
  const MatrixXd U = random_matrix(701, 2, 1);
  MatrixXd Y(701, 1);
  for (Index t = 0; t < 701; ++t) Y(t, 0) = t >= 2 ? U(t - 2, 0) * U(t, 1) : 0.0;
  CrossValidationOptions o;
  o.folds = 7;
  o.task = TaskKind::Regression;
  const CrossValidationResult cv = cross_validate(esn, U, Y, MatrixXd(), o);
  REQUIRE(cv.folds.size() == 7);

  HarvestOptions h;
  h.extended = true;
  const MatrixXd Z = harvest(esn, U, MatrixXd(), h);  // the whole series, once
  // The 671 rows after the 30-row warm-up, in 7 blocks (the first 6 of 96 rows, the last 95).
  auto blocks = contiguous_blocks(701 - 30, 7);
  for (Block& b : blocks) b.begin += 30, b.end += 30;
  CHECK(blocks.front() == Block{30, 126});
  CHECK(blocks.back() == Block{606, 701});
  double mean_test = 0.0;
  for (int k = 0; k < 7; ++k) {
    CHECK(cv.folds[static_cast<std::size_t>(k)].test == blocks[static_cast<std::size_t>(k)]);
    std::vector<Index> train_rows;
    for (int j = 0; j < 7; ++j)
      if (j != k)
        for (Index r = blocks[static_cast<std::size_t>(j)].begin; r < blocks[static_cast<std::size_t>(j)].end; ++r)
          train_rows.push_back(r);
    MatrixXd X(static_cast<Index>(train_rows.size()), Z.cols()), T(X.rows(), 1);
    for (std::size_t i = 0; i < train_rows.size(); ++i) {
      X.row(static_cast<Index>(i)) = Z.row(train_rows[i]);
      T.row(static_cast<Index>(i)) = Y.row(train_rows[i]);
    }
    kernels::RidgeOptions ro;
    ro.lambda = 1e-3;
    ro.unpenalized = {Z.cols() - 1};
    const MatrixXd W = kernels::ridge_fit(X, T, ro);
    const Block test = blocks[static_cast<std::size_t>(k)];
    const MatrixXd P = Z.middleRows(test.begin, test.size()) * W;
    const double expected = mean_nmse(P, Y.middleRows(test.begin, test.size()));
    const FoldResult& f = cv.folds[static_cast<std::size_t>(k)];
    CHECK(f.test_scores.nmse == Approx(expected).epsilon(1e-8));
    CHECK(f.test_scores.samples == test.size());
    CHECK(f.train.samples == static_cast<Index>(train_rows.size()));
    mean_test += expected / 7;
  }
  CHECK(cv.mean_test.nmse == Approx(mean_test).epsilon(1e-8));
  CHECK(cv.mean_train.nmse < cv.mean_test.nmse);  // training error is the optimistic one
}

TEST_CASE("classification CV with d_t > 1 scores upsampled outputs at the original rate", "[cv]") {
  // Class = sign of a slowly switching input level: learnable from u in z.
  Rng rng(5);
  const Index T = 2400;
  MatrixXd U(T, 1);
  std::vector<int> labels(T);
  double level = 1.0;
  for (Index t = 0; t < T; ++t) {
    if (t % 60 == 0) level = rng.sign();
    U(t, 0) = level + 0.05 * rng.normal();
    labels[static_cast<std::size_t>(t)] = level > 0 ? 1 : 0;
  }
  const MatrixXd targets = one_vs_all(labels, 2);
  ReservoirSpec s;
  s.size = 30;
  s.downsample = 4;
  s.downsample_mode = DownsampleMode::Decimate;
  s.warmup = 10;
  s.output_function = OutputFunction::Wta;
  const Esn esn = Esn::generate(s, 1, 2);
  CrossValidationOptions o;
  o.folds = 8;
  const CrossValidationResult cv = cross_validate(esn, U, fisher_relabel(targets), targets, o);
  REQUIRE(cv.folds.size() == 8);
  // 600 reservoir rows; the 590 after the warm-up (10 rows) in 8 blocks: 6 of 74 rows, 2 of 73
  // (fold 0 = reservoir rows [10, 84), fold 7 = [527, 600)). Each is scored over the original
  // rows it stands for, shifted back by 2 (each original row takes its nearest reservoir row):
  // fold 0 = [10 * 4 - 2, 84 * 4 - 2) = [38, 334), fold 7 = [527 * 4 - 2, 2400) = [2106, 2400).
  CHECK(cv.folds[0].test == Block{10, 84});
  CHECK(cv.folds[0].scored == Block{38, 334});
  CHECK(cv.folds[0].test_scores.samples == 296);
  CHECK(cv.folds[3].test_scores.samples == 74 * 4);
  CHECK(cv.folds[7].scored == Block{2106, 2400});
  CHECK(cv.folds[7].test_scores.samples == 294);
  CHECK(cv.folds[3].train.samples == 2400 - 38 - 74 * 4);
  CHECK(cv.folds[3].train.correct == Approx(cv.folds[3].train.classification_rate * cv.folds[3].train.samples));
  CHECK(cv.mean_test.classification_rate > 0.9);
  CHECK(cv.mean_test.true_positive_rate.size() == 2);
  CHECK(std::isnan(cv.mean_test.nmse));
}

TEST_CASE("cross-validation argument errors", "[cv]") {
  ReservoirSpec s;
  s.size = 10;
  const Esn esn = Esn::generate(s, 1, 1);
  const MatrixXd U = random_matrix(100, 1, 1);
  CrossValidationOptions o;
  o.folds = 1;
  CHECK_THROWS_AS(cross_validate(esn, U, random_matrix(100, 1, 2), MatrixXd(), o), InvalidArgument);
  o.folds = 4;
  CHECK_THROWS_AS(cross_validate(esn, U, random_matrix(99, 1, 2), MatrixXd(), o), InvalidArgument);
}

TEST_CASE("held-out tail blocks (chapter 7) end with the thesis's held-out sixth", "[cv]") {
  const auto b = holdout_tail_blocks(3600, 5.0 / 6.0, 6);
  REQUIRE(b.size() == 6);
  for (int k = 0; k < 6; ++k) {
    CHECK(b[static_cast<std::size_t>(k)].begin == 600 * k);
    CHECK(b[static_cast<std::size_t>(k)].end == 600 * (k + 1));
  }
  // Uneven: 4,001 samples, n_train = floor(4001 * 5 / 6) = 3334, split into 5 blocks before it.
  const auto u = holdout_tail_blocks(4001, 5.0 / 6.0, 6);
  CHECK(u[0].begin == 0);
  CHECK(u[0].end == 666);
  CHECK(u[4].end == 3334);
  CHECK(u[5].begin == 3334);
  CHECK(u[5].end == 4001);
  for (std::size_t k = 1; k < u.size(); ++k) CHECK(u[k].begin == u[k - 1].end);
  REQUIRE_THROWS_WITH(holdout_tail_blocks(3600, 5.0 / 6.0, 1), Catch::Contains("folds = 1"));
  REQUIRE_THROWS_AS(holdout_tail_blocks(3, 0.5, 6), rcnav::InvalidArgument);
}

TEST_CASE("cross-validation on states harvested once: the held-out split is the last fold", "[cv]") {
  Rng rng(9);
  const Index T = 1500;
  MatrixXd U(T, 1);
  std::vector<int> labels(T);
  double level = 1.0;
  for (Index t = 0; t < T; ++t) {
    if (t % 50 == 0) level = rng.sign();
    U(t, 0) = level + 0.1 * rng.normal();
    labels[static_cast<std::size_t>(t)] = level > 0 ? 1 : 0;
  }
  const MatrixXd eval = one_vs_all(labels, 2);
  ReservoirSpec s;
  s.size = 25;
  s.downsample = 3;
  s.warmup = 7;
  s.output_function = OutputFunction::Wta;
  const Esn esn = Esn::generate(s, 1, 2);
  const HarvestedSeries states = harvest_series(esn, U);
  CHECK(states.length == T);
  CHECK(states.z.rows() == 500);
  const MatrixXd train_rr = downsample(s, fisher_relabel(eval));
  CrossValidationOptions o;
  o.folds = 5;
  const CrossValidationResult all = cross_validate_series(esn, states, train_rr, eval, o);
  REQUIRE(all.folds.size() == 5);
  // The harvesting entry point gives the same folds.
  const CrossValidationResult inside = cross_validate(esn, U, fisher_relabel(eval), eval, o);
  CHECK(inside.mean_test.classification_rate == all.mean_test.classification_rate);
  CHECK(inside.mean_train.correct == all.mean_train.correct);

  o.first_fold = 4;
  const CrossValidationResult last = cross_validate_series(esn, states, train_rr, eval, o);
  REQUIRE(last.folds.size() == 1);
  CHECK(last.folds[0].test == all.folds[4].test);
  CHECK(last.folds[0].test_scores.correct == all.folds[4].test_scores.correct);
  CHECK(last.folds[0].train.correct == all.folds[4].train.correct);
  CHECK(last.last_readout.weights == all.last_readout.weights);
  CHECK(last.last_test_outputs == all.last_test_outputs);
  CHECK(last.last_test_outputs.rows() == last.folds[0].scored.size());
  CHECK(last.folds[0].scored.end == T);

  o.first_fold = 5;
  CHECK_THROWS_WITH(cross_validate_series(esn, states, train_rr, eval, o), Catch::Contains("first fold: 5"));
  o.first_fold = 0;
  o.folds = 494;  // 493 rows after the warm-up
  CHECK_THROWS_WITH(cross_validate_series(esn, states, train_rr, eval, o), Catch::Contains("493 rows"));
  o.folds = 5;
  CHECK_THROWS_WITH(cross_validate_series(esn, states, train_rr, eval.topRows(T - 1), o),
                    Catch::Contains("eval targets"));
}

}  // namespace rcnav_test_engine_cross_validation
