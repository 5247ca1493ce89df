// Harvesting: equations (2.1), (2.9), (2.10), (2.14) against a hand loop; teacher forcing;
// equivalence of batched, streamed and stepped code paths; state noise only for training.
#include <catch2/catch.hpp>

#include <cmath>

#include "rcnav/engine/esn.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "random_data.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_engine_harvest {

using namespace rcnav;
using namespace rcnav::engine;
using rcnav::test::random_matrix;

namespace {

// A 4-unit model with inputs, feedback, bias and per-unit leak rates.
Esn tiny_model(LeakForm form, ReservoirSpec spec = {}) {
  ExternalWeights w;
  w.W = kernels::ReservoirMatrix<double>::from_dense(random_matrix(4, 4, 1, 0.5));
  w.Win = kernels::ReservoirMatrix<double>::from_dense(random_matrix(4, 2, 2));
  w.Wfb = kernels::ReservoirMatrix<double>::from_dense(random_matrix(4, 1, 3));
  w.bias = random_matrix(4, 1, 4, 0.3).col(0);
  w.leak = (VectorXd(4) << 0.3, 0.6, 0.9, 1.0).finished();
  spec.leak_form = form;
  spec.warmup = 0;
  return Esn::from_weights(spec, w, 1);
}

// The equations written out, one unit at a time.
MatrixXd hand_loop(const Esn& esn, const MatrixXd& U, const MatrixXd& Y) {
  const MatrixXd W = esn.op().W.to_dense(), Win = esn.op().Win.to_dense(),
                 Wfb = esn.op().Wfb.to_dense();
  const VectorXd b = esn.op().bias, a = esn.op().leak;
  const Index n = W.rows();
  VectorXd x = VectorXd::Zero(n);
  MatrixXd states(U.rows(), n);
  for (Index t = 0; t < U.rows(); ++t) {
    VectorXd next(n);
    for (Index i = 0; i < n; ++i) {
      double pre = b(i);
      for (Index j = 0; j < n; ++j) pre += W(i, j) * x(j);
      for (Index j = 0; j < U.cols(); ++j) pre += Win(i, j) * U(t, j);
      for (Index j = 0; j < Y.cols(); ++j) pre += Wfb(i, j) * (t > 0 ? Y(t - 1, j) : 0.0);
      next(i) = esn.op().form == LeakForm::After
                    ? (1 - a(i)) * x(i) + a(i) * std::tanh(pre)
                    : std::tanh((1 - a(i)) * x(i) + a(i) * pre);
    }
    x = next;
    states.row(t) = x.transpose();
  }
  return states;
}

}  // namespace

TEST_CASE("teacher-forced harvest matches a hand loop of the equations", "[harvest]") {
  const MatrixXd U = random_matrix(25, 2, 10);
  const MatrixXd Y = random_matrix(25, 1, 11);
  for (LeakForm form : {LeakForm::After, LeakForm::Over}) {
    const Esn esn = tiny_model(form);
    const MatrixXd X = harvest(esn, U, Y);
    INFO("form " << to_string(form));
    CHECK(X.isApprox(hand_loop(esn, U, Y), 1e-12));
  }
}

TEST_CASE("extended states are (x, u, y_prev, 1) with warm-up drop", "[harvest]") {
  ReservoirSpec spec;
  spec.readout_output = true;
  Esn esn = tiny_model(LeakForm::After, spec);
  const MatrixXd U = random_matrix(12, 2, 20), Y = random_matrix(12, 1, 21);
  HarvestOptions h;
  h.extended = true;
  const MatrixXd Z = harvest(esn, U, Y, h);
  const MatrixXd X = harvest(esn, U, Y);
  REQUIRE(Z.cols() == 4 + 2 + 1 + 1);
  CHECK(Z.leftCols(4) == X);
  CHECK(Z.middleCols(4, 2) == U);
  CHECK(Z(0, 6) == 0.0);
  CHECK(Z.col(6).tail(11) == Y.col(0).head(11));
  CHECK((Z.col(7).array() == 1.0).all());

  spec.warmup = 5;
  ExternalWeights w{esn.op().W, esn.op().Win, esn.op().Wfb, esn.op().bias, esn.op().leak};
  spec.readout_output = true;
  const Esn with_warmup = Esn::from_weights(spec, w, 1);
  h.drop_warmup = true;
  const MatrixXd Zw = harvest(with_warmup, U, Y, h);
  CHECK(Zw == Z.bottomRows(7));
}

TEST_CASE("feedback without a teacher is an error, and shapes are checked", "[harvest]") {
  const Esn esn = tiny_model(LeakForm::After);
  const MatrixXd U = random_matrix(5, 2, 1);
  CHECK_THROWS_AS(harvest(esn, U), InvalidArgument);
  CHECK_THROWS_AS(harvest(esn, random_matrix(5, 3, 1), random_matrix(5, 1, 2)), InvalidArgument);
  CHECK_THROWS_AS(harvest(esn, U, random_matrix(4, 1, 2)), InvalidArgument);
}

TEST_CASE("batched sequences, streamed blocks and kernels::harvest agree", "[harvest]") {
  ReservoirSpec spec;
  spec.size = 30;
  spec.bias = true;
  spec.leak = 0.7;
  const Esn esn = Esn::generate(spec, 3, 2);
  std::vector<MatrixXd> inputs{random_matrix(40, 3, 1), random_matrix(40, 3, 2),
                               random_matrix(17, 3, 3)};
  const std::vector<MatrixXd> batched = harvest(esn, inputs);
  for (std::size_t s = 0; s < inputs.size(); ++s)
    CHECK(batched[s].isApprox(harvest(esn, inputs[s]), 1e-13));  // a batch = separate runs

  // Blocks of 7 rows concatenate to the whole harvest.
  std::vector<MatrixXd> streamed(3);
  for (std::size_t s = 0; s < 3; ++s) streamed[s].resize(inputs[s].rows(), 30);
  harvest_blocks(esn, inputs, {}, {}, 7, [&](Index s, Index first, const Eigen::Ref<const MatrixXd>& z) {
    CHECK(z.rows() <= 7);
    streamed[static_cast<std::size_t>(s)].middleRows(first, z.rows()) = z;
  });
  for (std::size_t s = 0; s < 3; ++s) CHECK(streamed[s] == batched[s]);

  // The kernel's own batched harvest computes the same states.
  std::vector<MatrixXd> same_length{inputs[0], inputs[1]}, kernel_states(2);
  kernels::harvest<double>(esn.op(), same_length, {}, kernel_states);
  CHECK(kernel_states[0].isApprox(batched[0], 1e-12));
  CHECK(kernel_states[1].isApprox(batched[1], 1e-12));
}

TEST_CASE("state noise is added only when harvesting for training, reproducibly", "[harvest]") {
  ReservoirSpec spec;
  spec.size = 20;
  spec.noise_variance = 1e-4;
  const Esn esn = Esn::generate(spec, 1, 1);
  const MatrixXd U = random_matrix(50, 1, 3);
  HarvestOptions train;
  train.training = true;
  const MatrixXd clean = harvest(esn, U), noisy = harvest(esn, U, MatrixXd(), train);
  CHECK(clean != noisy);
  CHECK(noisy == harvest(esn, U, MatrixXd(), train));
  // Noise of std 0.01 per step: the difference is of that order, not more.
  const double rms = std::sqrt((noisy - clean).array().square().mean());
  CHECK(rms > 0.003);
  CHECK(rms < 0.1);
  // The noise stream is the one kernels::harvest draws with the documented seed.
  std::vector<MatrixXd> in{U}, out(1);
  kernels::HarvestNoise k;
  k.noise_std = 1e-2;
  k.seed = noise_seed(spec);
  kernels::harvest<double>(esn.op(), in, {}, out, k);
  CHECK(out[0].isApprox(noisy, 1e-12));
  // Another sequence index draws another noise stream.
  train.first_sequence = 1;
  CHECK(harvest(esn, U, MatrixXd(), train) != noisy);
}

TEST_CASE("EsnRunner with every output forced reproduces teacher-forced harvesting", "[harvest][runner]") {
  const Esn esn = tiny_model(LeakForm::Over);
  const MatrixXd U = random_matrix(15, 2, 5), Y = random_matrix(15, 1, 6);
  const MatrixXd X = harvest(esn, U, Y);
  EsnRunner runner(esn);
  OutputForcing forcing{{true}, MatrixXd(1, 1)};
  for (Index t = 0; t < U.rows(); ++t) {
    forcing.values(0, 0) = Y(t, 0);
    runner.step(U.row(t).transpose(), forcing);
    CHECK(runner.state().col(0).transpose() == X.row(t));
  }
  CHECK_THROWS_AS(runner.step(U.row(0).transpose()), InvalidArgument);  // untrained free run
}

TEST_CASE("downsampling: decimation keeps every d-th row, and resample length is ceil(T/d)", "[harvest]") {
  ReservoirSpec spec;
  spec.downsample = 4;
  spec.downsample_mode = DownsampleMode::Decimate;
  const MatrixXd x = random_matrix(10, 2, 9);
  const MatrixXd d = downsample(spec, x);
  REQUIRE(d.rows() == 3);
  CHECK(d.row(0) == x.row(0));
  CHECK(d.row(1) == x.row(4));
  CHECK(d.row(2) == x.row(8));
  spec.downsample_mode = DownsampleMode::Resample;
  CHECK(downsample(spec, random_matrix(101, 2, 9)).rows() == 26);
  // Each original row takes the nearest reservoir row (row k stands at time 4k).
  const MatrixXd up = upsample(spec, d, 10);
  REQUIRE(up.rows() == 10);
  CHECK(up.row(1) == d.row(0));
  CHECK(up.row(2) == d.row(1));
  CHECK(up.row(5) == d.row(1));
  CHECK(up.row(6) == d.row(2));
  CHECK(up.row(9) == d.row(2));

  // The harvest of a downsampled model equals a harvest of the downsampled inputs.
  spec.size = 10;
  spec.downsample_mode = DownsampleMode::Decimate;
  const Esn esn = Esn::generate(spec, 2, 1);
  HarvestOptions pre;
  pre.inputs_downsampled = true;
  CHECK(harvest(esn, x) == harvest(esn, d, MatrixXd(), pre));
}

}  // namespace rcnav_test_engine_harvest
