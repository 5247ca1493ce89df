// Reservoir graphs (chapter 5's hierarchy): modules at rate 1 equal the same reservoirs run by
// hand; rate conversions against closed forms; stage 2 trains on upstream predictions, not
// labels; the online step equals the offline harvest; B rollouts in lockstep equal B single
// rollouts; bad graphs and bad calls throw naming the module.
#include <catch2/catch.hpp>

#include "rcnav/engine/classification.hpp"
#include "rcnav/engine/esn.hpp"
#include "rcnav/engine/readout.hpp"
#include "rcnav/engine/reservoir_graph.hpp"
#include "rcnav/kernels/error.hpp"
#include "random_data.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_engine_reservoir_graph {

using namespace rcnav;
using namespace rcnav::engine;
using Catch::Matchers::Contains;
using rcnav::test::random_matrix;

namespace {

ReservoirSpec small_reservoir(std::uint64_t seed, double leak = 1.0) {
  ReservoirSpec s;
  s.size = 30;
  s.spectral_radius = 0.9;
  s.input_fraction = 0.5;
  s.input_scaling = 0.8;
  s.leak = leak;
  s.warmup = 10;
  s.ridge = 1e-4;
  s.seed = seed;
  return s;
}

// A smooth random series: a moving average of uniform noise, so reservoirs see structure.
MatrixXd smooth_series(Index rows, Index cols, std::uint64_t seed) {
  const MatrixXd raw = random_matrix(rows + 4, cols, seed);
  MatrixXd out(rows, cols);
  for (Index t = 0; t < rows; ++t) out.row(t) = raw.middleRows(t, 5).colwise().mean();
  return out;
}

// Class of row t: the largest of the first n columns of x (a task a reservoir can learn, but
// not perfectly from a delayed, mixed view).
std::vector<int> argmax_labels(const MatrixXd& x, Index n) {
  std::vector<int> labels(static_cast<std::size_t>(x.rows()));
  for (Index t = 0; t < x.rows(); ++t) {
    Index best = 0;
    x.row(t).head(n).maxCoeff(&best);
    labels[static_cast<std::size_t>(t)] = static_cast<int>(best);
  }
  return labels;
}

MatrixXd hcat(const MatrixXd& a, const MatrixXd& b) {
  MatrixXd out(a.rows(), a.cols() + b.cols());
  out << a, b;
  return out;
}

MatrixXd stack_weights(const std::vector<Readout>& rs) {
  Index rows = 0;
  for (const Readout& r : rs) rows += r.outputs();
  MatrixXd W(rows, rs.front().features());
  Index at = 0;
  for (const Readout& r : rs) {
    W.middleRows(at, r.outputs()) = r.weights;
    at += r.outputs();
  }
  return W;
}

double max_abs(const MatrixXd& a) { return a.size() == 0 ? 0.0 : a.cwiseAbs().maxCoeff(); }

ModuleSpec module(std::string name, ReservoirSpec r, std::vector<InputSource> inputs,
                  std::vector<ReadoutSpec> readouts, int rate = 1,
                  InputSampling sampling = InputSampling::Last) {
  ModuleSpec m;
  m.name = std::move(name);
  m.reservoir = r;
  m.rate = rate;
  m.sampling = sampling;
  m.inputs = std::move(inputs);
  m.readouts = std::move(readouts);
  return m;
}

// The two-level hierarchy of chapter 5 in miniature: "loc" (slow, WTA over 3 classes, and a
// second WTA group) feeds "nav" (fast, identity readout of 2 "wheel speeds"), which also reads
// the 3 sensors and a 2-column goal.
GraphSpec hrc_spec(int loc_rate, InputSampling loc_sampling, int nav_rate,
                   InputSampling nav_sampling) {
  GraphSpec g;
  g.external_inputs = 5;  // 3 sensors, 2 goal columns
  g.modules.push_back(module("nav", small_reservoir(21),
                             {InputSource::external(0, 3), InputSource::outputs("loc", "current"),
                              InputSource::outputs("loc", "previous"), InputSource::external(3, 2)},
                             {{"wheels", 2, OutputFunction::Identity, 0.0}}, nav_rate, nav_sampling));
  g.modules.push_back(module("loc", small_reservoir(11, 0.3), {InputSource::external(0, 3)},
                             {{"current", 3, OutputFunction::Wta, 0.0},
                              {"previous", 3, OutputFunction::Wta, 0.0}},
                             loc_rate, loc_sampling));
  g.modules.front().expected_inputs = 3 + 3 + 3 + 2;
  return g;
}

struct HrcData {
  std::vector<MatrixXd> external, loc_targets, nav_targets;
};

// Sequences of 5 external columns with targets for loc (current class, class 20 rows ago) and
// nav (smooth functions of sensors and goal).
HrcData hrc_data(std::uint64_t seed, int sequences, Index rows) {
  HrcData d;
  for (int s = 0; s < sequences; ++s) {
    MatrixXd ext = smooth_series(rows, 5, seed + static_cast<std::uint64_t>(s));
    const std::vector<int> now = argmax_labels(ext, 3);
    std::vector<int> before(now.size());
    for (std::size_t t = 0; t < now.size(); ++t) before[t] = now[t >= 20 ? t - 20 : 0];
    d.external.push_back(ext);
    d.loc_targets.push_back(hcat(one_vs_all(now, 3), one_vs_all(before, 3)));
    MatrixXd wheels(rows, 2);
    wheels.col(0) = (ext.col(0) - ext.col(3)).array().tanh();
    wheels.col(1) = ext.col(1).array() * ext.col(4).array() + 0.3 * ext.col(2).array();
    d.nav_targets.push_back(wheels);
  }
  return d;
}

ReservoirGraph trained_hrc(const GraphSpec& spec) {
  ReservoirGraph g = ReservoirGraph::generate(spec);
  const HrcData stage1 = hrc_data(100, 2, 400), stage2 = hrc_data(200, 2, 300);
  g.fit_module("loc", stage1.external, stage1.loc_targets);
  g.fit_module("nav", stage2.external, stage2.nav_targets);
  return g;
}

}  // namespace

TEST_CASE("graph: rate conversions: module_steps and hold_upsample against closed forms", "[graph]") {
  CHECK(module_steps(0, 3) == 0);
  CHECK(module_steps(9, 3) == 3);
  CHECK(module_steps(10, 3) == 4);
  CHECK(module_steps(7, 1) == 7);
  MatrixXd y(3, 1);
  y << 1, 2, 3;
  const MatrixXd h = hold_upsample(y, 2, 5);  // rows 0,1 <- 1; 2,3 <- 2; 4 <- 3
  REQUIRE(h.rows() == 5);
  CHECK(h(0, 0) == 1);
  CHECK(h(1, 0) == 1);
  CHECK(h(2, 0) == 2);
  CHECK(h(3, 0) == 2);
  CHECK(h(4, 0) == 3);
  CHECK_THROWS_AS(hold_upsample(y, 2, 7), InvalidArgument);  // needs 4 module rows
}

TEST_CASE("graph: every module at rate 1 equals the same reservoirs run by hand", "[graph]") {
  // Modules listed out of order: c reads a and b, b reads a's WTA readout.
  GraphSpec spec;
  spec.external_inputs = 3;
  spec.modules.push_back(module("c", small_reservoir(3),
                                {InputSource::outputs("a"), InputSource::outputs("b")},
                                {{"y", 1, OutputFunction::Identity, 0.0}}));
  spec.modules.push_back(module("a", small_reservoir(1, 0.5), {InputSource::external(0, 2)},
                                {{"cls", 3, OutputFunction::Wta, 0.0},
                                 {"reg", 1, OutputFunction::Identity, 0.0}}));
  spec.modules.push_back(module("b", small_reservoir(2),
                                {InputSource::external(2, 1), InputSource::outputs("a", "cls")},
                                {{"y", 2, OutputFunction::Identity, 0.0}}));
  ReservoirGraph g = ReservoirGraph::generate(spec);
  CHECK(g.order() == std::vector<Index>{1, 2, 0});
  CHECK(g.input_size(0) == 4 + 2);
  CHECK(g.input_size(2) == 1 + 3);
  CHECK(g.output_offset(1, "reg") == 3);

  // One dataset per module (the thesis trains each stage on new routes).
  auto data = [](std::uint64_t seed) {
    std::vector<MatrixXd> ext{smooth_series(250, 3, seed), smooth_series(180, 3, seed + 1)};
    return ext;
  };
  const std::vector<MatrixXd> ext_a = data(10), ext_b = data(20), ext_c = data(30);
  auto targets_a = [](const std::vector<MatrixXd>& ext) {
    std::vector<MatrixXd> y;
    for (const MatrixXd& e : ext) {
      MatrixXd reg = (e.col(0).array() * e.col(1).array()).matrix();
      y.push_back(hcat(one_vs_all(argmax_labels(e, 3), 3), reg));
    }
    return y;
  };
  auto targets_smooth = [](const std::vector<MatrixXd>& ext, Index n) {
    std::vector<MatrixXd> y;
    for (const MatrixXd& e : ext) y.push_back(e.leftCols(n).array().sin().matrix());
    return y;
  };
  const auto ya = targets_a(ext_a);
  const auto yb = targets_smooth(ext_b, 2), yc = targets_smooth(ext_c, 1);
  g.fit_module("a", ext_a, ya);
  g.fit_module("b", ext_b, yb);
  g.fit_module("c", ext_c, yc);

  // By hand: the same specs and sizes give the same reservoirs.
  const Esn A = Esn::generate(small_reservoir(1, 0.5), 2, 4);
  const Esn B = Esn::generate(small_reservoir(2), 4, 2);
  const Esn C = Esn::generate(small_reservoir(3), 6, 1);
  HarvestOptions ext_opt;
  ext_opt.extended = true;
  auto hand_predict = [&](const Esn& e, const MatrixXd& U, const MatrixXd& W, Index wta) {
    const MatrixXd Z = harvest(e, U, MatrixXd(), ext_opt);
    MatrixXd Y = Z * W.transpose();
    if (wta > 0) Y.leftCols(wta) = winner_take_all(Y.leftCols(wta));
    return Y;
  };
  auto cols = [](const std::vector<MatrixXd>& ext, Index first, Index n) {
    std::vector<MatrixXd> out;
    for (const MatrixXd& e : ext) out.push_back(e.middleCols(first, n));
    return out;
  };
  const MatrixXd Wa = train_readout(A, cols(ext_a, 0, 2), ya).weights;
  CHECK(stack_weights(g.readouts(1)) == Wa);  // same inputs, same code: identical
  CHECK(g.harvest(1, ext_b[0]) == harvest(A, MatrixXd(ext_b[0].leftCols(2))));

  std::vector<MatrixXd> ub;
  for (const MatrixXd& e : ext_b)
    ub.push_back(hcat(e.col(2), hand_predict(A, e.leftCols(2), Wa, 3).leftCols(3)));
  const MatrixXd Wb = train_readout(B, ub, yb).weights;
  // b reads a's WTA outputs (+-1, equal whatever the rounding): identical inputs, identical fit.
  CHECK(stack_weights(g.readouts(2)) == Wb);

  std::vector<MatrixXd> uc;
  for (const MatrixXd& e : ext_c) {
    const MatrixXd ya_hand = hand_predict(A, e.leftCols(2), Wa, 3);
    const MatrixXd yb_hand = hand_predict(B, hcat(e.col(2), ya_hand.leftCols(3)), Wb, 0);
    uc.push_back(hcat(ya_hand, yb_hand));
  }
  const MatrixXd Wc = train_readout(C, uc, yc).weights;
  // c reads a's identity readout: Eigen's product and the graph's loop round differently
  // (~1e-16), which the ridge solve may amplify a little.
  CHECK(max_abs(stack_weights(g.readouts(0)) - Wc) <= 1e-8 * max_abs(Wc));

  // Predictions on a new series, module by module.
  const MatrixXd test = smooth_series(200, 3, 99);
  const std::vector<MatrixXd> y = g.predict(test);
  const MatrixXd ya_t = hand_predict(A, test.leftCols(2), Wa, 3);
  const MatrixXd yb_t = hand_predict(B, hcat(test.col(2), ya_t.leftCols(3)), Wb, 0);
  const MatrixXd yc_t = hand_predict(C, hcat(ya_t, yb_t), Wc, 0);
  CHECK(y[1].leftCols(3) == ya_t.leftCols(3));
  CHECK(max_abs(y[1].col(3) - ya_t.col(3)) <= 1e-12);
  CHECK(max_abs(y[2] - yb_t) <= 1e-12);
  CHECK(max_abs(y[0] - yc_t) <= 1e-8);
  CHECK(g.predict(2, test) == y[2]);
}

TEST_CASE("graph: module rates: Last is decimation, Mean the causal window mean, upstream held",
          "[graph]") {
  const MatrixXd ext = smooth_series(47, 2, 5);
  SECTION("Last equals the engine's Decimate downsampling, inputs and states") {
    GraphSpec spec;
    spec.external_inputs = 2;
    spec.modules.push_back(module("m", small_reservoir(4), {InputSource::external(0, 2)},
                                  {{"y", 1, OutputFunction::Identity, 0.0}}, 3));
    const ReservoirGraph g = ReservoirGraph::generate(spec);
    ReservoirSpec decimating = small_reservoir(4);
    decimating.downsample = 3;
    decimating.downsample_mode = DownsampleMode::Decimate;
    CHECK(g.inputs(0, ext) == downsample(decimating, ext));
    const Esn e = Esn::generate(decimating, 2, 1);
    CHECK(g.harvest(0, ext) == harvest(e, ext));
    CHECK(g.harvest(0, ext).rows() == 16);
  }
  SECTION("Mean: row k is the mean of base rows 3k-2 .. 3k, row 0 is base row 0") {
    GraphSpec spec;
    spec.external_inputs = 2;
    spec.modules.push_back(module("m", small_reservoir(4), {InputSource::external(1, 1)},
                                  {{"y", 1, OutputFunction::Identity, 0.0}}, 3,
                                  InputSampling::Mean));
    const ReservoirGraph g = ReservoirGraph::generate(spec);
    const MatrixXd U = g.inputs(0, ext);
    REQUIRE(U.rows() == 16);
    CHECK(U(0, 0) == ext(0, 1));
    for (Index k = 1; k < 16; ++k) {
      const double mean = (ext(3 * k - 2, 1) + ext(3 * k - 1, 1) + ext(3 * k, 1)) / 3.0;
      CHECK(U(k, 0) == Approx(mean).epsilon(1e-14));
    }
  }
  SECTION("a consumer at rate 2 reads an upstream at rate 4 as a hold (row floor(2k / 4))") {
    GraphSpec spec;
    spec.external_inputs = 2;
    spec.modules.push_back(module("up", small_reservoir(6), {InputSource::external(0, 2)},
                                  {{"y", 2, OutputFunction::Identity, 0.0}}, 4));
    spec.modules.push_back(module("down", small_reservoir(7),
                                  {InputSource::outputs("up"), InputSource::external(1, 1)},
                                  {{"y", 1, OutputFunction::Identity, 0.0}}, 2));
    ReservoirGraph g = ReservoirGraph::generate(spec);
    const std::vector<MatrixXd> train{smooth_series(200, 2, 8)};
    const std::vector<MatrixXd> targets{train[0].array().square().matrix()};
    CHECK_THROWS_WITH(g.inputs(1, ext), Contains("module 'down': input module 'up' is not trained"));
    g.fit_module("up", train, targets);
    const MatrixXd up = g.predict(0, ext);
    const MatrixXd U = g.inputs(1, ext);
    REQUIRE(U.rows() == 24);
    for (Index k = 0; k < U.rows(); ++k) {
      CHECK(U.row(k).head(2) == up.row(2 * k / 4));
      CHECK(U(k, 2) == ext(2 * k, 1));
    }
  }
}

TEST_CASE("graph: stage 2 trains on the upstream module's predictions, not on its labels", "[graph]") {
  const GraphSpec spec = hrc_spec(1, InputSampling::Last, 1, InputSampling::Last);
  ReservoirGraph g = ReservoirGraph::generate(spec);
  const HrcData stage1 = hrc_data(100, 2, 400), stage2 = hrc_data(200, 2, 300);
  CHECK_THROWS_WITH(g.fit_module("nav", stage2.external, stage2.nav_targets),
                    Contains("module 'nav': input module 'loc' is not trained"));
  g.fit_module("loc", stage1.external, stage1.loc_targets);
  g.fit_module("nav", stage2.external, stage2.nav_targets);

  const Index nav = g.index("nav"), loc = g.index("loc");
  const Esn by_hand = Esn::generate(spec.modules[0].reservoir, 11, 2);
  std::vector<MatrixXd> with_predictions, with_labels;
  Index wrong_rows = 0;
  for (std::size_t s = 0; s < stage2.external.size(); ++s) {
    const MatrixXd& e = stage2.external[s];
    const MatrixXd predicted = g.predict(loc, e);
    const MatrixXd& labels = stage2.loc_targets[s];
    for (Index t = 0; t < e.rows(); ++t) wrong_rows += predicted.row(t) != labels.row(t);
    with_predictions.push_back(hcat(hcat(e.leftCols(3), predicted), e.rightCols(2)));
    with_labels.push_back(hcat(hcat(e.leftCols(3), labels), e.rightCols(2)));
  }
  // The localisation module is imperfect (the previous class is the harder half), so labels
  // and predictions differ on some rows but not on all.
  CHECK(wrong_rows > 0);
  CHECK(wrong_rows < 600);
  const MatrixXd W_pred = train_readout(by_hand, with_predictions, stage2.nav_targets).weights;
  const MatrixXd W_label = train_readout(by_hand, with_labels, stage2.nav_targets).weights;
  CHECK(g.readouts(nav).front().weights == W_pred);
  CHECK(max_abs(g.readouts(nav).front().weights - W_label) > 1e-3);
}

TEST_CASE("graph: the online step equals the offline harvest, bit for bit", "[graph]") {
  struct Case {
    int loc_rate;
    InputSampling loc_sampling;
    int nav_rate;
    InputSampling nav_sampling;
    Precision precision;
  };
  const std::vector<Case> cases{
      {1, InputSampling::Last, 1, InputSampling::Last, Precision::Double},
      {10, InputSampling::Last, 5, InputSampling::Last, Precision::Double},  // the thesis's rates
      {4, InputSampling::Mean, 2, InputSampling::Last, Precision::Double},
      {3, InputSampling::Last, 5, InputSampling::Mean, Precision::Double},  // non-dividing rates
      {10, InputSampling::Mean, 5, InputSampling::Mean, Precision::Float},
  };
  for (const Case& c : cases) {
    CAPTURE(c.loc_rate, c.nav_rate, static_cast<int>(c.loc_sampling),
            static_cast<int>(c.nav_sampling));
    GraphSpec spec = hrc_spec(c.loc_rate, c.loc_sampling, c.nav_rate, c.nav_sampling);
    spec.modules[1].reservoir.precision = c.precision;
    const ReservoirGraph g = trained_hrc(spec);
    const MatrixXd test = smooth_series(103, 5, 777);  // not a multiple of any rate
    const std::vector<MatrixXd> offline = g.predict(test);
    std::vector<MatrixXd> held;
    for (Index m = 0; m < g.modules(); ++m)
      held.push_back(hold_upsample(offline[static_cast<std::size_t>(m)], g.module(m).rate, test.rows()));

    GraphState state(g);
    bool equal = true, flags = true;
    for (Index t = 0; t < test.rows(); ++t) {
      const std::vector<MatrixXd>& y = g.step(state, test.row(t).transpose());
      for (Index m = 0; m < g.modules(); ++m) {
        equal = equal && y[static_cast<std::size_t>(m)].col(0).transpose() ==
                             held[static_cast<std::size_t>(m)].row(t);
        flags = flags && state.updated(m) == (t % g.module(m).rate == 0);
      }
    }
    CHECK(equal);
    CHECK(flags);
    CHECK(state.steps() == test.rows());
    for (Index m = 0; m < g.modules(); ++m) {
      const MatrixXd x = g.harvest(m, test);
      CHECK(state.reservoir_state(m).col(0).transpose() == x.bottomRows(1));
    }
    // reset() starts the same rollout again.
    state.reset();
    const MatrixXd first = g.step(state, test.row(0).transpose())[0];
    CHECK(first.col(0).transpose() == held[0].row(0));
  }
}

TEST_CASE("graph: B rollouts in lockstep equal B single rollouts bit for bit", "[graph]") {
  // Bit for bit: the kernels' batched step equals its single-column step (narrow dense W and
  // Win included), and everything else in the graph's step (sampling, readouts) is computed
  // per column in a fixed order.
  const GraphSpec spec = hrc_spec(10, InputSampling::Mean, 5, InputSampling::Last);
  const ReservoirGraph g = trained_hrc(spec);
  constexpr Index B = 3, T = 120;
  std::vector<MatrixXd> series;
  for (Index b = 0; b < B; ++b) {
    MatrixXd e = smooth_series(T, 5, 300 + static_cast<std::uint64_t>(b));
    e.rightCols(2).bottomRows(T / 2).setConstant(b == 1 ? 1.0 : -1.0);  // the goal switches
    series.push_back(e);
  }
  GraphState batch(g, B);
  std::vector<GraphState> singles;
  for (Index b = 0; b < B; ++b) singles.emplace_back(g);
  MatrixXd u(5, B);
  double worst = 0.0;
  for (Index t = 0; t < T; ++t) {
    for (Index b = 0; b < B; ++b) u.col(b) = series[static_cast<std::size_t>(b)].row(t).transpose();
    const std::vector<MatrixXd> yb = g.step(batch, u);
    for (Index b = 0; b < B; ++b) {
      const std::vector<MatrixXd>& y1 =
          g.step(singles[static_cast<std::size_t>(b)], series[static_cast<std::size_t>(b)].row(t).transpose());
      for (Index m = 0; m < g.modules(); ++m)
        worst = std::max(worst, max_abs(yb[static_cast<std::size_t>(m)].col(b) -
                                        y1[static_cast<std::size_t>(m)].col(0)));
    }
  }
  CHECK(worst == 0.0);  // includes the WTA outputs: a flipped winner would give 2
  for (Index m = 0; m < g.modules(); ++m)
    for (Index b = 0; b < B; ++b)
      CHECK(max_abs(batch.reservoir_state(m).col(b) -
                    singles[static_cast<std::size_t>(b)].reservoir_state(m)) == 0.0);
  // The rollouts really differ (the test would pass vacuously otherwise).
  CHECK(max_abs(batch.reservoir_state(0).col(0) - batch.reservoir_state(0).col(1)) > 1e-3);
}

TEST_CASE("graph: bad graphs throw naming the module", "[graph]") {
  const ReservoirSpec r = small_reservoir(1);
  const std::vector<ReadoutSpec> one{{"y", 1, OutputFunction::Identity, 0.0}};
  auto spec_of = [](std::vector<ModuleSpec> modules, Index external = 4) {
    GraphSpec g;
    g.external_inputs = external;
    g.modules = std::move(modules);
    return g;
  };
  auto fails = [](const GraphSpec& g, const std::string& text) {
    CAPTURE(text);
    CHECK_THROWS_AS(g.validate(), InvalidArgument);
    CHECK_THROWS_WITH(ReservoirGraph::generate(g), Contains(text));
  };
  // Cycles, including a module reading itself.
  fails(spec_of({module("a", r, {InputSource::outputs("b")}, one),
                 module("b", r, {InputSource::external(0, 1), InputSource::outputs("a")}, one)}),
        "module 'a': input cycle a -> b -> a");
  fails(spec_of({module("x", r, {InputSource::external(0, 4)}, one),
                 module("a", r, {InputSource::outputs("c")}, one),
                 module("b", r, {InputSource::outputs("a")}, one),
                 module("c", r, {InputSource::outputs("b"), InputSource::outputs("x")}, one)}),
        "module 'a': input cycle a -> b -> c -> a");
  fails(spec_of({module("a", r, {InputSource::outputs("a")}, one)}), "module 'a': input cycle a -> a");
  // Sizes.
  fails(spec_of({module("nav", r, {InputSource::external(2, 3)}, one)}),
        "module 'nav': inputs[0]: external columns [2, 5) outside the 4 external inputs");
  ModuleSpec sized = module("nav", r, {InputSource::external(0, 4)}, one);
  sized.expected_inputs = 19;
  fails(spec_of({sized}), "module 'nav': inputs add up to 4 columns, expected_inputs = 19");
  fails(spec_of({module("nav", r, {InputSource::external(0, 0)}, one)}), "module 'nav': inputs[0]");
  fails(spec_of({module("nav", r, {}, one)}), "module 'nav': inputs: none given");
  fails(spec_of({module("nav", r, {InputSource::outputs("loc")}, one)}),
        "module 'nav': inputs[0]: unknown module 'loc'");
  fails(spec_of({module("loc", r, {InputSource::external(0, 1)}, one),
                 module("nav", r, {InputSource::outputs("loc", "room")}, one)}),
        "module 'nav': inputs[0]: module 'loc' has no readout 'room'");
  fails(spec_of({module("loc", r, {InputSource::external(0, 1)}, {})}), "module 'loc': readouts: none given");
  fails(spec_of({module("loc", r, {InputSource::external(0, 1)}, {{"y", 0, OutputFunction::Wta, 0.0}})}),
        "module 'loc': readout 'y': outputs 0 must be >= 1");
  // Rates and reservoir fields.
  fails(spec_of({module("loc", r, {InputSource::external(0, 1)}, one, 0)}), "module 'loc': rate: 0 must be >= 1");
  ReservoirSpec down = r;
  down.downsample = 10;
  fails(spec_of({module("loc", down, {InputSource::external(0, 1)}, one)}),
        "module 'loc': reservoir.downsample: 10 must be 1");
  ReservoirSpec bad = r;
  bad.spectral_radius = -1.0;
  fails(spec_of({module("loc", bad, {InputSource::external(0, 1)}, one)}),
        "module 'loc': reservoir.spectral_radius");
  ReservoirSpec fb = r;
  fb.feedback = true;
  fails(spec_of({module("loc", fb, {InputSource::external(0, 1)}, one)}), "module 'loc': reservoir.feedback");
  // Names.
  fails(spec_of({module("a", r, {InputSource::external(0, 1)}, one),
                 module("a", r, {InputSource::external(0, 1)}, one)}),
        "module 'a': name used twice");
  fails(spec_of({}), "modules: none given");
}

TEST_CASE("graph: bad calls throw naming the module or argument", "[graph]") {
  const GraphSpec spec = hrc_spec(2, InputSampling::Last, 1, InputSampling::Last);
  ReservoirGraph g = ReservoirGraph::generate(spec);
  const HrcData d = hrc_data(5, 1, 100);
  GraphState state(g);
  CHECK_THROWS_WITH(g.step(state, d.external[0].row(0).transpose()),
                    Contains("not trained"));
  const std::vector<MatrixXd> short_targets{d.loc_targets[0].leftCols(5)};
  CHECK_THROWS_WITH(g.fit_module("loc", d.external, short_targets),
                    Contains("module 'loc': targets[0]: shape 100 x 5, need 100 x 6"));
  const std::vector<MatrixXd> narrow{d.external[0].leftCols(4)};
  CHECK_THROWS_WITH(g.fit_module("loc", narrow, d.loc_targets),
                    Contains("module 'loc': external[0]: 4 columns, the graph has 5 external inputs"));
  CHECK_THROWS_WITH(g.index("lok"), Contains("no module named 'lok'"));
  g.fit_module("loc", d.external, d.loc_targets);
  g.fit_module("nav", d.external, d.nav_targets);
  CHECK_THROWS_WITH(g.step(state, MatrixXd::Zero(4, 1)), Contains("external: shape 4 x 1, need 5 x 1"));
  const ReservoirGraph other = trained_hrc(spec);
  CHECK_THROWS_WITH(other.step(state, d.external[0].row(0).transpose()),
                    Contains("state: made for another graph"));
  std::vector<Readout> wrong = g.readouts(g.index("loc"));
  wrong.pop_back();
  CHECK_THROWS_WITH(g.set_readouts(g.index("loc"), wrong), Contains("module 'loc': 1 readouts given"));
}

}  // namespace rcnav_test_engine_reservoir_graph
