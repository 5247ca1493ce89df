// Closed loop: free run with output feedback, forcing a subset of outputs (GRC mixed mode),
// starting from a given state, batches equal single runs.
#include <catch2/catch.hpp>

#include <cmath>

#include "rcnav/engine/closed_loop_training.hpp"
#include "rcnav/engine/esn.hpp"
#include "rcnav/engine/metrics.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "random_data.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_engine_runner {

using namespace rcnav;
using namespace rcnav::engine;
using rcnav::test::random_matrix;

namespace {

MatrixXd sine(Index rows, Index offset = 0) {
  MatrixXd y(rows, 1);
  for (Index t = 0; t < rows; ++t) y(t, 0) = 0.5 * std::sin(2.0 * M_PI * static_cast<double>(t + offset) / 25.0);
  return y;
}

// A pattern generator without inputs (chapter 6 "dreaming"): y_t = 0.5 sin(2 pi t / 25).
Esn sine_generator() {
  ReservoirSpec s;
  s.size = 60;
  s.spectral_radius = 0.9;
  s.feedback = true;
  s.feedback_fraction = 1.0;
  s.feedback_scaling = 1.0;
  s.noise_variance = 1e-6;  // state noise (2.20) stabilises the closed loop
  s.ridge = 1e-6;
  s.warmup = 100;
  s.readout_input = false;
  Esn esn = Esn::generate(s, 0, 1);
  const MatrixXd none(600, 0);
  train(esn, none, sine(600));
  return esn;
}

}  // namespace

TEST_CASE("a trained generator continues the sine in free run from its situated state", "[runner]") {
  const Esn esn = sine_generator();
  // Teacher-forced (situated) phase over the training signal, then free run.
  EsnRunner runner(esn);
  OutputForcing forced{{true}, MatrixXd(1, 1)};
  const MatrixXd teach = sine(600);
  const MatrixXd u(0, 1);
  for (Index t = 0; t < 600; ++t) {
    forced.values(0, 0) = teach(t, 0);
    runner.step(u, forced);
  }
  MatrixXd free(200, 1);
  for (Index t = 0; t < 200; ++t) free(t, 0) = runner.step(u)(0, 0);
  const double e = nmse(free, sine(200, 600))(0);
  INFO("free-run NMSE " << e);
  CHECK(e < 0.05);

  // run() from the same state gives the same outputs.
  EsnRunner again(esn);
  for (Index t = 0; t < 600; ++t) {
    forced.values(0, 0) = teach(t, 0);
    again.step(u, forced);
  }
  RunOptions o;
  o.steps = 200;
  o.start_state = again.state();
  o.start_feedback = again.feedback();
  CHECK(run(esn, {}, o)[0] == free);
}

TEST_CASE("forcing a subset of outputs feeds back forced values for those, predictions for the rest", "[runner]") {
  ReservoirSpec s;
  s.size = 12;
  s.feedback = true;
  s.feedback_fraction = 1.0;
  s.readout_output = true;  // y_prev also enters z: checks what is fed back exactly
  s.warmup = 5;
  Esn esn = Esn::generate(s, 1, 2);
  train(esn, random_matrix(80, 1, 1), random_matrix(80, 2, 2));
  const MatrixXd U = random_matrix(20, 1, 3), truth = random_matrix(20, 2, 4);

  EsnRunner runner(esn);
  OutputForcing f{{true, false}, MatrixXd::Zero(2, 1)};
  MatrixXd prev_pred = MatrixXd::Zero(2, 1);
  for (Index t = 0; t < 20; ++t) {
    f.values(0, 0) = truth(t, 0);
    const MatrixXd y = runner.step(U.row(t).transpose(), f);
    // Fed back: output 0 forced to the truth, output 1 the prediction.
    CHECK(runner.feedback()(0, 0) == truth(t, 0));
    CHECK(runner.feedback()(1, 0) == y(1, 0));
    // z holds the feedback of the previous step.
    const ReadoutLayout l = esn.layout();
    CHECK(runner.extended_state()(l.output_offset(), 0) == (t > 0 ? truth(t - 1, 0) : 0.0));
    CHECK(runner.extended_state()(l.output_offset() + 1, 0) == prev_pred(1, 0));
    prev_pred = y;
  }
  // run() with the same mask and values gives the same outputs.
  RunOptions o;
  o.forced = {true, false};
  const MatrixXd values = truth;
  o.forced_values = std::span<const MatrixXd>(&values, 1);
  const MatrixXd via_run = run(esn, std::span<const MatrixXd>(&U, 1), o)[0];
  CHECK(via_run.row(19) == prev_pred.transpose());
}

TEST_CASE("batched free runs equal single runs, and reset and set_state", "[runner]") {
  ReservoirSpec s;
  s.size = 20;
  s.feedback = true;
  s.warmup = 5;
  Esn esn = Esn::generate(s, 2, 1);
  train(esn, random_matrix(100, 2, 1), random_matrix(100, 1, 2));
  const std::vector<MatrixXd> inputs{random_matrix(30, 2, 5), random_matrix(30, 2, 6), random_matrix(11, 2, 7)};
  const auto batched = run(esn, inputs);
  for (std::size_t k = 0; k < inputs.size(); ++k) CHECK(batched[k].isApprox(predict(esn, inputs[k]), 1e-12));

  EsnRunner r(esn, 2);
  MatrixXd u = random_matrix(2, 2, 8);
  r.step(u);
  CHECK_FALSE(r.state().isZero());
  r.reset();
  CHECK(r.state().isZero());
  CHECK(r.feedback().isZero());
  const MatrixXd x0 = random_matrix(20, 2, 9);
  r.set_state(x0);
  CHECK(r.state() == x0);
  CHECK_THROWS_AS(r.set_state(random_matrix(20, 3, 9)), InvalidArgument);
  CHECK_THROWS_AS(r.step(random_matrix(3, 2, 1)), InvalidArgument);
  CHECK_THROWS_AS(r.step(u, OutputForcing{{true, true}, MatrixXd::Zero(1, 2)}), InvalidArgument);
}

TEST_CASE("float models run close to their double twins", "[runner]") {
  ReservoirSpec s;
  s.size = 30;
  s.warmup = 10;
  Esn d = Esn::generate(s, 2, 1);
  s.precision = Precision::Float;
  Esn f = Esn::generate(s, 2, 1);
  const MatrixXd U = random_matrix(150, 2, 1), Y = random_matrix(150, 1, 2);
  train(d, U, Y);
  train(f, U, Y);
  const MatrixXd V = random_matrix(50, 2, 3);
  const MatrixXd pd = predict(d, V), pf = predict(f, V);
  CHECK((pd - pf).cwiseAbs().maxCoeff() < 1e-3);
  CHECK(pd != pf);  // really computed in float
}

TEST_CASE("run upsamples back to the original rate on request", "[runner]") {
  ReservoirSpec s;
  s.size = 10;
  s.downsample = 3;
  s.warmup = 2;
  Esn esn = Esn::generate(s, 1, 1);
  train(esn, random_matrix(90, 1, 1), random_matrix(90, 1, 2));
  const MatrixXd V = random_matrix(31, 1, 3);
  const MatrixXd low = predict(esn, V);
  CHECK(low.rows() == 11);
  RunOptions o;
  o.upsample = true;
  const MatrixXd high = predict(esn, V, o);
  REQUIRE(high.rows() == 31);
  CHECK(high.row(4) == low.row(1));
  CHECK(high.row(30) == low.row(10));
}

namespace {

// A robot-like pose task: y moves by 0.01 per step in direction u0 = +-1 and bounces at 0 and
// 1; u1 signals only the last 0.1 before either end (a wall in sensor range). Between the
// ends the position must be integrated through the feedback loop. Both inputs carry
// N(0, input_noise) noise.
struct BounceTask {
  MatrixXd u, y;
};

BounceTask bounce(Index rows, std::uint64_t seed, double input_noise) {
  Rng rng(seed);
  BounceTask b{MatrixXd(rows, 2), MatrixXd(rows, 1)};
  double y = 0.5, d = 1.0;
  for (Index t = 0; t < rows; ++t) {
    if (rng.uniform() < 0.004) d = -d;
    y += 0.01 * d;
    if (y > 1.0) {
      y = 2.0 - y;
      d = -1.0;
    }
    if (y < 0.0) {
      y = -y;
      d = 1.0;
    }
    b.u(t, 0) = d + input_noise * rng.normal();
    b.u(t, 1) = std::max(0.0, 1.0 - std::min(y, 1.0 - y) / 0.1) + input_noise * rng.normal();
    b.y(t, 0) = y;
  }
  return b;
}

Esn bounce_model() {
  ReservoirSpec s;
  s.size = 100;
  s.spectral_radius = 0.9;
  s.input_scaling = 0.5;
  s.feedback = true;
  s.feedback_fraction = 0.5;
  s.feedback_scaling = 0.5;
  s.noise_variance = 1e-6;
  s.ridge = 1e-6;
  s.warmup = 50;
  s.seed = 11;
  return Esn::generate(s, 2, 1);
}

// Free run over the test inputs from the zero state with the true first output fed back.
double free_run_nmse(const Esn& esn, const BounceTask& test) {
  EsnRunner runner(esn);
  runner.set_state(VectorXd::Zero(esn.size()), test.y.topRows(1));
  MatrixXd out(test.u.rows() - 1, 1);
  for (Index t = 1; t < test.u.rows(); ++t) out(t - 1, 0) = runner.step(test.u.row(t).transpose())(0, 0);
  return nmse(out, test.y.bottomRows(test.y.rows() - 1))(0);
}

TrainingSums teacher_forced_sums(const Esn& esn, const BounceTask& data) {
  return accumulate_training_sums(esn, std::span<const MatrixXd>(&data.u, 1), std::span<const MatrixXd>(&data.y, 1));
}

}  // namespace

TEST_CASE("closed-loop training keeps a free run bounded where teacher forcing's diverges", "[runner][closed_loop]") {
  // Input noise as large as the signal: the teacher-forced readout's loop runs away.
  const BounceTask data = bounce(3000, 1, 1.0), test = bounce(1500, 2, 1.0);
  Esn esn = bounce_model();
  TrainingSums sums = teacher_forced_sums(esn, data);
  esn.set_readout(solve_readout(esn, sums));
  const double teacher_forced = free_run_nmse(esn, test);
  ClosedLoopOptions o;
  o.passes = 16;
  const TrainReport report = train_closed_loop(esn, sums, data.u, data.y, o);
  const double closed_loop = free_run_nmse(esn, test);
  INFO("free-run NMSE: teacher forcing " << teacher_forced << ", closed loop " << closed_loop);
  CHECK(teacher_forced > 5.0);
  CHECK(closed_loop < 1.5);
  // The sums hold the teacher-forced rows and 16 passes of closed-loop rows.
  CHECK(report.samples == 17 * (3000 - 50));
}

TEST_CASE("one closed-loop pass adds exactly the states of a free run from a forced warm-up", "[runner][closed_loop]") {
  const BounceTask data = bounce(400, 3, 0.1);
  Esn esn = bounce_model();
  TrainingSums sums = teacher_forced_sums(esn, data);
  esn.set_readout(solve_readout(esn, sums));
  // By hand: teacher-force the 50 warm-up rows, run free after, collect z.
  const Index w = esn.spec().warmup;
  EsnRunner loop(esn);
  OutputForcing all{{true}, MatrixXd(1, 1)};
  MatrixXd z(data.u.rows() - w, esn.layout().features());
  for (Index t = 0; t < data.u.rows(); ++t) {
    if (t < w) {
      all.values(0, 0) = data.y(t, 0);
      loop.step(data.u.row(t).transpose(), all);
    } else {
      loop.step(data.u.row(t).transpose());
      z.row(t - w) = loop.extended_state().col(0).transpose();
    }
  }
  TrainingSums expected = sums;
  expected.gram.add(z, data.y.bottomRows(data.y.rows() - w));
  ClosedLoopOptions o;
  o.passes = 1;
  train_closed_loop(esn, sums, data.u, data.y, o);
  CHECK((sums.gram.xtx() - expected.gram.xtx()).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((sums.gram.xty() - expected.gram.xty()).cwiseAbs().maxCoeff() < 1e-9);
  CHECK(sums.target_sum(0) == Approx(2.0 * expected.target_sum(0)).epsilon(1e-12));
  CHECK((esn.readout().weights - solve_readout(esn, expected).weights).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("a fully forced runner with state noise reproduces the harvested training states", "[runner][closed_loop]") {
  const BounceTask data = bounce(200, 4, 0.1);
  ReservoirSpec s = bounce_model().spec();
  s.noise_variance = 1e-3;
  const Esn esn = Esn::generate(s, 2, 1);
  HarvestOptions ho;
  ho.training = true;
  const MatrixXd harvested = harvest(esn, data.u, data.y, ho);
  EsnRunner runner(esn);
  runner.enable_state_noise({0});
  OutputForcing all{{true}, MatrixXd(1, 1)};
  double worst = 0.0;
  for (Index t = 0; t < data.u.rows(); ++t) {
    all.values(0, 0) = data.y(t, 0);
    runner.step(data.u.row(t).transpose(), all);
    worst = std::max(worst, (runner.state().col(0).transpose() - harvested.row(t)).cwiseAbs().maxCoeff());
  }
  CHECK(worst < 1e-12);
  // Another stream draws other noise.
  EsnRunner other(esn);
  other.enable_state_noise({1});
  all.values(0, 0) = data.y(0, 0);
  other.step(data.u.row(0).transpose(), all);
  CHECK((other.state().col(0).transpose() - harvested.row(0)).cwiseAbs().maxCoeff() > 1e-4);
  REQUIRE_THROWS_WITH(other.enable_state_noise({0, 1}), Catch::Contains("streams"));
}

TEST_CASE("closed-loop training rejects bad options and models", "[runner][closed_loop]") {
  const BounceTask data = bounce(200, 5, 0.1);
  Esn esn = bounce_model();
  TrainingSums sums = teacher_forced_sums(esn, data);
  ClosedLoopOptions o;
  REQUIRE_THROWS_WITH(train_closed_loop(esn, sums, data.u, data.y, o), Catch::Contains("trained"));
  esn.set_readout(solve_readout(esn, sums));
  o.passes = 0;
  REQUIRE_THROWS_WITH(train_closed_loop(esn, sums, data.u, data.y, o), Catch::Contains("closed_loop.passes: 0"));
  o.passes = 2;
  REQUIRE_THROWS_WITH(train_closed_loop(esn, sums, data.u.leftCols(1), data.y, o), Catch::Contains("inputs"));
  REQUIRE_THROWS_WITH(train_closed_loop(esn, sums, data.u, data.y.topRows(10), o), Catch::Contains("targets"));
  MatrixXd bad = data.u;
  bad(7, 1) = std::nan("");
  REQUIRE_THROWS_WITH(train_closed_loop(esn, sums, bad, data.y, o), Catch::Contains("NaN"));
  ReservoirSpec s = esn.spec();
  s.feedback = false;
  Esn plain = Esn::generate(s, 2, 1);
  TrainingSums ps = teacher_forced_sums(plain, data);
  plain.set_readout(solve_readout(plain, ps));
  REQUIRE_THROWS_WITH(train_closed_loop(plain, ps, data.u, data.y, o), Catch::Contains("feedback"));
}

}  // namespace rcnav_test_engine_runner
