// Generative reservoir computing (chapter 6): forcing schedules against the engine's harvest
// and free run, the situated switch, per-run masks against single runs, a coupled-sine
// generator in full free run, and fault tolerance on a toy (a broken input replaced by the
// network's own prediction beats zeroing it).
#include <catch2/catch.hpp>

#include <cmath>

#include "rcnav/engine/esn.hpp"
#include "rcnav/engine/grc.hpp"
#include "rcnav/engine/metrics.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "random_data.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_engine_grc {

using namespace rcnav;
using namespace rcnav::engine;
using rcnav::test::random_matrix;

namespace {

// Two coupled oscillators (a sine and its quadrature), period 20 steps.
MatrixXd coupled_sines(Index rows, Index offset = 0) {
  MatrixXd y(rows, 2);
  for (Index t = 0; t < rows; ++t) {
    const double a = 2.0 * M_PI * static_cast<double>(t + offset) / 20.0;
    y(t, 0) = 0.5 * std::sin(a);
    y(t, 1) = 0.5 * std::cos(a);
  }
  return y;
}

ReservoirSpec small_spec(Index n_r = 40) {
  ReservoirSpec s;
  s.size = n_r;
  s.spectral_radius = 0.9;
  s.input_fraction = 1.0;
  s.input_scaling = 0.5;
  s.feedback = true;
  s.feedback_fraction = 1.0;
  s.feedback_scaling = 0.5;
  s.noise_variance = 1e-4;  // Table 6.2: N(0, 0.0001) read as a variance
  s.ridge = 1e-6;
  s.warmup = 20;
  s.seed = 11;
  return s;
}

// A model with 2 inputs and 3 nodes trained on random data (any trained readout will do for
// the equivalence checks).
Esn mixed_model() {
  Esn esn = make_generative(small_spec(), 2, 3);
  train_generative(esn, random_matrix(200, 2, 1), 0.5 * random_matrix(200, 3, 2));
  return esn;
}

double max_abs_diff(const MatrixXd& a, const MatrixXd& b) {
  REQUIRE(a.rows() == b.rows());
  REQUIRE(a.cols() == b.cols());
  return (a - b).cwiseAbs().maxCoeff();
}

}  // namespace

TEST_CASE("an all-forced generative run equals harvesting with teacher forcing", "[grc]") {
  const Esn esn = mixed_model();
  const MatrixXd u = random_matrix(80, 2, 3), f = 0.5 * random_matrix(80, 3, 4);
  GenerateOptions o;
  o.keep_states = true;
  const GenerativeRun r = generate(esn, u, f, ForcingSchedule::all_forced(), o);
  HarvestOptions h;
  h.inputs_downsampled = true;
  h.extended = true;
  const MatrixXd z = harvest(esn, u, f, h);
  CHECK(max_abs_diff(r.states[0], z.leftCols(esn.size())) < 1e-12);
  CHECK(max_abs_diff(r.outputs[0], esn.readout().predict_rows(z)) < 1e-12);
  // Everything forced: what is fed back is exactly the environment's values.
  CHECK(max_abs_diff(r.fed_back[0], f) == 0.0);
}

TEST_CASE("an all-free generative run equals the engine's free run", "[grc]") {
  const Esn esn = mixed_model();
  const MatrixXd u = random_matrix(60, 2, 5);
  const GenerativeRun r = generate(esn, u, MatrixXd(), ForcingSchedule::all_free());
  RunOptions ro;
  ro.inputs_downsampled = true;
  const MatrixXd y = predict(esn, u, ro);
  CHECK(max_abs_diff(r.outputs[0], y) < 1e-12);
  // Free: the prediction itself is fed back.
  CHECK(max_abs_diff(r.fed_back[0], r.outputs[0]) == 0.0);
}

TEST_CASE("a constant subset forced equals RunOptions::forced (inverse / forward model)", "[grc]") {
  const Esn esn = mixed_model();
  const MatrixXd u = random_matrix(50, 2, 6), f = 0.5 * random_matrix(50, 3, 7);
  const std::vector<bool> mask = {true, false, true};
  const GenerativeRun r = generate(esn, u, f, ForcingSchedule::constant(mask));
  RunOptions ro;
  ro.inputs_downsampled = true;
  ro.forced = mask;
  ro.forced_values = std::span<const MatrixXd>(&f, 1);
  CHECK(max_abs_diff(r.outputs[0], predict(esn, u, ro)) < 1e-12);
  CHECK(max_abs_diff(r.fed_back[0].col(0), f.col(0)) == 0.0);
  CHECK(max_abs_diff(r.fed_back[0].col(1), r.outputs[0].col(1)) == 0.0);
}

TEST_CASE("switching from forced to free at step k equals a free run from the situated state", "[grc]") {
  const Esn esn = mixed_model();
  const Index T = 70, k = 30;
  const MatrixXd u = random_matrix(T, 2, 8), f = 0.5 * random_matrix(T, 3, 9);
  const std::vector<bool> all(3, true), none(3, false);
  const GenerativeRun whole = generate(esn, u, f, ForcingSchedule::switch_at(k, all, none));

  const SituatedState s = drive(esn, u.topRows(k), f.topRows(k));
  CHECK(max_abs_diff(s.feedback.transpose(), f.row(k - 1)) == 0.0);
  GenerateOptions o;
  o.start_state = s.x;
  o.start_feedback = s.feedback;
  const GenerativeRun rest = generate(esn, u.bottomRows(T - k), MatrixXd(), ForcingSchedule::all_free(), o);
  CHECK(max_abs_diff(whole.outputs[0].bottomRows(T - k), rest.outputs[0]) < 1e-12);
  CHECK(max_abs_diff(whole.end_state, rest.end_state) < 1e-12);

  // The same switch as a T x n_o mask matrix and as a callback.
  NodeMask m(T, 3);
  m.topRows(k).setConstant(true);
  m.bottomRows(T - k).setConstant(false);
  const GenerativeRun by_matrix = generate(esn, u, f, ForcingSchedule::per_step(m));
  CHECK(max_abs_diff(by_matrix.outputs[0], whole.outputs[0]) == 0.0);
  const GenerativeRun by_callback = generate(
      esn, u, f, ForcingSchedule::from_callback([&](Index t, NodeMask& mk) { mk.setConstant(t < k); }));
  CHECK(max_abs_diff(by_callback.outputs[0], whole.outputs[0]) == 0.0);
}

TEST_CASE("batched runs with a different mask per run equal single runs", "[grc]") {
  const Esn esn = mixed_model();
  std::vector<MatrixXd> u, f;
  for (int b = 0; b < 3; ++b) {
    u.push_back(random_matrix(40, 2, 20 + b));
    f.push_back(0.5 * random_matrix(40, 3, 30 + b));
  }
  NodeMask masks(3, 3);
  masks << true, false, false,  //
      false, true, false,       //
      true, true, false;        // column b = mask of run b
  const GenerativeRun batch = generate(esn, u, f, ForcingSchedule::per_run(masks));
  for (int b = 0; b < 3; ++b) {
    INFO("run " << b);
    std::vector<bool> mb(3);
    for (int i = 0; i < 3; ++i) mb[static_cast<std::size_t>(i)] = masks(i, b);
    const GenerativeRun single = generate(esn, u[static_cast<std::size_t>(b)], f[static_cast<std::size_t>(b)],
                                          ForcingSchedule::constant(mb));
    CHECK(max_abs_diff(batch.outputs[static_cast<std::size_t>(b)], single.outputs[0]) < 1e-10);
    CHECK(max_abs_diff(batch.fed_back[static_cast<std::size_t>(b)], single.fed_back[0]) < 1e-10);
  }
}

TEST_CASE("a GRC trained on coupled sines regenerates them in free run from a situated start", "[grc]") {
  Esn esn = make_generative(small_spec(80), 0, 2);
  const MatrixXd train_signal = coupled_sines(400);
  const TrainReport rep = train_generative(esn, MatrixXd(), train_signal);
  CHECK(rep.samples == 400 - 20);
  // Drive over the training signal, then dream the next 200 steps.
  const SituatedState s = drive(esn, MatrixXd(400, 0), train_signal);
  GenerateOptions o;
  o.start_state = s.x;
  o.start_feedback = s.feedback;
  o.steps = 200;
  const GenerativeRun dream = generate(esn, MatrixXd(), MatrixXd(), ForcingSchedule::all_free(), o);
  const MatrixXd truth = coupled_sines(200, 400);
  const VectorXd err = nmse(dream.outputs[0], truth);
  INFO("free-run NMSE " << err.transpose());
  CHECK(err.maxCoeff() < 0.01);
  // Without the situated start (x = 0, nothing fed back) the phase is arbitrary: the error of
  // the same comparison is large, so the check above depends on the start.
  GenerateOptions cold;
  cold.steps = 200;
  const GenerativeRun lost = generate(esn, MatrixXd(), MatrixXd(), ForcingSchedule::all_free(), cold);
  CHECK(nmse(lost.outputs[0], truth).maxCoeff() > 0.1);
}

TEST_CASE("fault tolerance: a broken input replaced by the GRC's prediction beats zeroing it", "[grc]") {
  // Four inputs: sines of one frequency and different phases (any one is a linear mix of the
  // others); the target is their mean, so it needs the broken channel 0 too.
  const Index T = 700, n_train = 500;
  MatrixXd u(T, 4), y(T, 1);
  for (Index t = 0; t < T; ++t) {
    for (Index i = 0; i < 4; ++i) u(t, i) = 0.5 * std::sin(2.0 * M_PI * t / 23.0 + 1.3 * static_cast<double>(i));
    y(t, 0) = 0.25 * u.row(t).sum() + 0.3 * u(t, 0);
  }
  ReservoirSpec s = small_spec(60);
  s.feedback = false;
  Esn rc = Esn::generate(s, 4, 1);
  train(rc, u.topRows(n_train), y.topRows(n_train));

  // The GRC: the same reservoir with the 4 inputs and the output as nodes. Input node i after
  // step t carries u row t+1 (so u_t enters at step t, as in the RC); the output node y_t.
  ReservoirSpec gs = s;
  gs.readout_input = false;
  Esn grc = inputs_as_nodes(rc, gs);
  REQUIRE(grc.outputs() == 5);
  REQUIRE(grc.inputs() == 0);
  MatrixXd teacher(T - 1, 5);
  teacher.leftCols(4) = u.bottomRows(T - 1);
  teacher.col(4) = y.topRows(T - 1);
  // With its input nodes forced, the GRC's reservoir is the RC's (started from u_0).
  train_generative(grc, MatrixXd(), MatrixXd(teacher.topRows(n_train)));
  HarvestOptions plain;
  plain.inputs_downsampled = true;
  {
    GenerateOptions o;
    o.keep_states = true;
    o.start_feedback = teacher.row(0).transpose();
    o.start_feedback.topRows(4) = u.row(0).transpose();
    const MatrixXd xr = harvest(rc, u.topRows(100), MatrixXd(), plain);
    const GenerativeRun g = generate(grc, MatrixXd(), MatrixXd(teacher.topRows(100)),
                                     ForcingSchedule::constant({true, true, true, true, false}), o);
    CHECK(max_abs_diff(g.states[0], xr) < 1e-12);
  }

  // Test over times n_train .. T-2 with channel 0 broken. RC: the channel reads 0.
  const Index n_test = T - 1 - n_train;
  MatrixXd u_broken = u.middleRows(n_train, n_test);
  u_broken.col(0).setZero();
  RunOptions ro;
  ro.inputs_downsampled = true;
  ro.start_state = harvest(rc, u.topRows(n_train), MatrixXd(), plain).bottomRows(1).transpose();
  const MatrixXd y_rc = predict(rc, u_broken, ro);
  // GRC: situated at the end of training, node 0 then feeds back its own prediction.
  const SituatedState start = drive(grc, MatrixXd(), MatrixXd(teacher.topRows(n_train)));
  GenerateOptions go;
  go.start_state = start.x;
  go.start_feedback = start.feedback;
  const MatrixXd f = teacher.middleRows(n_train, n_test);
  const GenerativeRun g = generate(grc, MatrixXd(), f, ForcingSchedule::constant({false, true, true, true, false}), go);
  const MatrixXd y_true = y.middleRows(n_train, n_test);
  const double e_rc = nmse(y_rc, y_true)(0);
  const double e_grc = nmse(g.outputs[0].col(4), y_true)(0);
  INFO("NMSE zeroed input " << e_rc << ", GRC-predicted input " << e_grc);
  CHECK(e_grc < 0.2 * e_rc);
  CHECK(e_grc < 0.05);
  // With no channel broken the GRC estimates as well as the RC (both small).
  const GenerativeRun ok =
      generate(grc, MatrixXd(), f, ForcingSchedule::constant({true, true, true, true, false}), go);
  CHECK(nmse(ok.outputs[0].col(4), y_true)(0) < 0.01);
  CHECK(nmse(predict(rc, u.middleRows(n_train, n_test), ro), y_true)(0) < 0.01);
}

TEST_CASE("state noise is applied while training and training is deterministic", "[grc]") {
  auto trained = [](double noise) {
    ReservoirSpec s = small_spec();
    s.noise_variance = noise;
    Esn esn = make_generative(s, 0, 2);
    train_generative(esn, MatrixXd(), coupled_sines(200));
    return esn.readout().weights;
  };
  const MatrixXd a = trained(1e-4), b = trained(1e-4), c = trained(0.0);
  CHECK(max_abs_diff(a, b) == 0.0);
  CHECK(max_abs_diff(a, c) > 1e-6);
}

TEST_CASE("bad generative-model arguments throw with the field named", "[grc]") {
  ReservoirSpec no_fb = small_spec();
  no_fb.feedback = false;
  CHECK_THROWS_AS(make_generative(no_fb, 1, 2), InvalidArgument);
  CHECK_THROWS_WITH(make_generative(no_fb, 1, 2), Catch::Contains("feedback"));
  CHECK_THROWS_AS(make_generative(small_spec(), 1, 0), InvalidArgument);

  const Esn esn = mixed_model();
  const MatrixXd u = random_matrix(10, 2, 1), f = random_matrix(10, 3, 2);
  // Mask of the wrong size.
  CHECK_THROWS_WITH(generate(esn, u, f, ForcingSchedule::constant({true, false})), Catch::Contains("forced"));
  // A forced node but no forced values.
  CHECK_THROWS_WITH(generate(esn, u, MatrixXd(), ForcingSchedule::all_forced()), Catch::Contains("forced"));
  // Forced values of the wrong length.
  CHECK_THROWS_WITH(generate(esn, u, MatrixXd(random_matrix(9, 3, 3)), ForcingSchedule::all_forced()),
                    Catch::Contains("forced[0]"));
  // A per-step mask shorter than the run.
  CHECK_THROWS_WITH(generate(esn, u, f, ForcingSchedule::per_step(NodeMask::Constant(5, 3, true))),
                    Catch::Contains("per-step mask"));
  // steps disagreeing with the inputs.
  GenerateOptions o;
  o.steps = 7;
  CHECK_THROWS_WITH(generate(esn, u, f, ForcingSchedule::all_forced(), o), Catch::Contains("steps"));
  // Teacher of the wrong width.
  Esn e2 = make_generative(small_spec(), 0, 2);
  CHECK_THROWS_WITH(train_generative(e2, MatrixXd(), random_matrix(50, 3, 4)), Catch::Contains("teacher[0]"));
  // inputs_as_nodes needs inputs.
  CHECK_THROWS_AS(inputs_as_nodes(e2, small_spec()), InvalidArgument);
}

}  // namespace rcnav_test_engine_grc
