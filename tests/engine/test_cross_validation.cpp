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

using namespace rcnav;
using namespace rcnav::engine;
using rcnav::test::random_matrix;

TEST_CASE("contiguous blocks cover the rows; the first rows mod k blocks are one longer", "[cv]") {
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
  const auto blocks = contiguous_blocks(701, 7);
  double mean_test = 0.0;
  for (int k = 0; k < 7; ++k) {
    CHECK(cv.folds[static_cast<std::size_t>(k)].test == blocks[static_cast<std::size_t>(k)]);
    std::vector<Index> train_rows;
    for (int j = 0; j < 7; ++j)
      if (j != k)
        for (Index r = std::max<Index>(blocks[static_cast<std::size_t>(j)].begin, 30);
             r < blocks[static_cast<std::size_t>(j)].end; ++r)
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
    const Block test{std::max<Index>(blocks[static_cast<std::size_t>(k)].begin, 30),
                     blocks[static_cast<std::size_t>(k)].end};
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
  // 600 reservoir rows in 8 blocks of 75; scored over the 75 * 4 = 300 original rows each
  // block stands for, shifted back by 2 (each original row takes its nearest reservoir row);
  // the warm-up (10 reservoir rows) covers original rows [0, 38).
  CHECK(cv.folds[0].test_scores.samples == 298 - 38);
  CHECK(cv.folds[3].test_scores.samples == 300);
  CHECK(cv.folds[7].test_scores.samples == 302);
  CHECK(cv.folds[3].train.samples == 2400 - 300 - 38);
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
