// The experiment toolkit (experiments/src/common): the ESN-as-controller adapter, data-stream
// seeds, catalogue experiments and the built-in registration list, the percent view of the
// engine's cross-validation.
#include <catch2/catch.hpp>

#include <array>
#include <vector>

#include "common/classification_task.hpp"
#include "common/esn_controller.hpp"
#include "common/protocol.hpp"
#include "common/sinar_recording.hpp"
#include "rcnav/engine/classification.hpp"
#include "rcnav/engine/esn.hpp"
#include "rcnav/experiments/configs.hpp"
#include "rcnav/experiments/registry.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_experiments_common {

using namespace rcnav;
using namespace rcnav::experiments;

namespace {

// A network with 3 inputs and 2 outputs, a fixed readout.
engine::Esn controller_network() {
  engine::ReservoirSpec spec;
  spec.size = 15;
  spec.seed = 4;
  engine::Esn esn = engine::Esn::generate(spec, 3, 2);
  engine::Readout r;
  r.layout = esn.layout();
  Rng rng(8);
  r.weights.resize(2, r.layout.features());
  for (Index i = 0; i < r.weights.size(); ++i) r.weights(i) = rng.normal();
  esn.set_readout(r);
  return esn;
}

// u = (first distance, second distance, behaviour).
ControllerCodec three_inputs() {
  ControllerCodec codec;
  codec.inputs = 3;
  codec.encode = [](const sims::Observation& obs, double* u) {
    u[0] = obs.distance[0];
    u[1] = obs.distance[1];
    u[2] = obs.behaviour;
  };
  return codec;
}

}  // namespace

TEST_CASE("the ESN controller acts as the network run by hand, one robot or a batch", "[common]") {
  const engine::Esn esn = controller_network();
  EsnController one(esn, three_inputs());
  EsnController other(esn, three_inputs());
  EsnBatchController both(esn, three_inputs(), 2);
  engine::EsnRunner by_hand(esn, 1);
  std::array<double, 2> d0{0.2, 0.7}, d1{0.9, 0.1};
  for (int t = 0; t < 12; ++t) {
    d0[0] = 0.05 * t;
    d1[1] = 1.0 - 0.04 * t;
    sims::Observation a, b;
    a.distance = d0;
    b.distance = d1;
    a.behaviour = t % 2;
    b.behaviour = 1.0;
    VectorXd u(3);
    u << d0[0], d0[1], a.behaviour;
    const MatrixXd y = by_hand.step(u);
    const sims::Action act = one.act(a);
    CHECK(act.turn_deg == y(0, 0));  // output 0 = turn, output 1 = speed
    CHECK(act.speed == y(1, 0));
    CHECK(one.last_output(1) == y(1, 0));
    const sims::Action act_b = other.act(b);
    std::array<sims::Observation, 2> obs{a, b};
    std::array<sims::Action, 2> acts;
    both.act(obs, acts);
    CHECK(acts[0].turn_deg == Approx(act.turn_deg).epsilon(1e-12));
    CHECK(acts[1].speed == Approx(act_b.speed).epsilon(1e-12));
  }
  CHECK(one.state().size() == 15);
  one.reset(0);
  sims::Observation zero;
  std::array<double, 2> z{0.0, 0.0};
  zero.distance = z;
  engine::EsnRunner fresh(esn, 1);
  CHECK(one.act(zero).turn_deg == fresh.step(VectorXd::Zero(3))(0, 0));

  // A custom decoder replaces turn/speed.
  ControllerCodec flipped = three_inputs();
  flipped.decode = [](const double* y, Index) {
    sims::Action a;
    a.turn_deg = -y[0];
    return a;
  };
  EsnController mirrored(esn, flipped);
  EsnController plain(esn, three_inputs());
  sims::Observation obs;
  obs.distance = d0;
  CHECK(mirrored.act(obs).turn_deg == -plain.act(obs).turn_deg);

  ControllerCodec wrong = three_inputs();
  wrong.inputs = 4;
  CHECK_THROWS_WITH(EsnController(esn, wrong), Catch::Contains("4"));
  std::array<sims::Observation, 1> one_obs{obs};
  std::array<sims::Action, 1> one_act;
  CHECK_THROWS_AS(both.act(one_obs, one_act), InvalidArgument);
}

TEST_CASE("data-stream seeds hash the experiment ID into the run's seed", "[common]") {
  const Config config = Config::parse("[protocol]\nreservoirs = 1\n", "test.toml");
  RunContext c{config, Protocol::Quick, "", 1234, 0, nullptr, "ch4.loc.S6"};
  CHECK(data_seed(c, {kRecording}) == derive_seed(1234, {hash_name("ch4.loc.S6"), 1}));
  CHECK(data_seed(c, {kFaultDraws, 3, 4}) == derive_seed(1234, {hash_name("ch4.loc.S6"), 2, 3, 4}));
  CHECK(data_seed(c, {kRecording}) != data_seed(c, {kSecondRecording}));
  RunContext other = c;
  other.id = "ch4.loc.S7";
  CHECK(data_seed(other, {kRecording}) != data_seed(c, {kRecording}));
  RunContext anonymous = c;
  anonymous.id.clear();
  CHECK_THROWS_AS(data_seed(anonymous, {kRecording}), InvalidArgument);
}

TEST_CASE("catalogue experiments take their chapter, text and config from the catalogue", "[common]") {
  register_builtin_experiments();
  int implemented = 0;
  for (const CatalogueEntry& e : catalogue()) {
    const auto x = find_experiment(e.id);
    if (!x) continue;
    ++implemented;
    CHECK(x->id() == e.id);
    CHECK(x->chapter() == e.chapter);
    CHECK(x->measures() == e.measures);
    CHECK(x->default_config() == std::string(embedded_config(e.id)));
  }
  // Every embedded config belongs to a registered experiment (builtin_experiments.def).
  for (const auto& id : embedded_config_ids()) CHECK(find_experiment(id) != nullptr);
  CHECK(implemented == static_cast<int>(embedded_config_ids().size()));

  struct Toy final : CatalogueExperiment {
    explicit Toy(std::string id) : CatalogueExperiment(std::move(id)) {}
    ExperimentResult run(const RunContext&) const override { return {}; }
  };
  CHECK_THROWS_WITH(Toy("ch9.nothing"), Catch::Contains("'ch9.nothing' is not in the catalogue"));
  CHECK_THROWS_AS(Toy("appA.rl.braitenberg"), InvalidArgument);  // in the catalogue, but no config yet
}

TEST_CASE("the percent view of a cross-validation, and the held-out split is its last fold", "[common]") {
  Rng rng(3);
  const Index T = 1200;
  MatrixXd u(T, 2);
  std::vector<int> cls(T);
  for (Index t = 0; t < T; ++t) {
    const int k = static_cast<int>((t / 40) % 3);
    cls[static_cast<std::size_t>(t)] = k;
    u(t, 0) = (k == 1) + 0.1 * rng.normal();
    u(t, 1) = (k == 2) + 0.1 * rng.normal();
  }
  const ClassData data = make_class_data(u, cls, {1, 2, 3}, Relabel::Classes);
  engine::ReservoirSpec spec;
  spec.size = 20;
  spec.downsample = 2;
  spec.warmup = 5;
  spec.output_function = engine::OutputFunction::Wta;
  spec.seed = 6;
  const ClassificationOutcome all = run_classification(spec, data, 4, 0);
  REQUIRE(all.folds.size() == 4);
  double mean = 0.0;
  for (const FoldScore& f : all.folds) mean += f.test_cr / 4;
  CHECK(all.test_cr == Approx(mean).epsilon(1e-14));
  CHECK(all.test_cr > 80.0);
  CHECK(all.test_tp.size() == 3);
  const ClassificationOutcome held_out = run_classification(spec, data, 4, 3);
  const ClassificationOutcome last = last_fold_only(all);
  REQUIRE(held_out.folds.size() == 1);
  CHECK(held_out.test_cr == last.test_cr);
  CHECK(held_out.train_cr == last.train_cr);
  CHECK(held_out.folds[0].test == last.folds[0].test);
  CHECK(held_out.last_outputs == all.last_outputs);
  CHECK(held_out.folds[0].test.end == T);
  // Fold rows at the original rate: the last fold ends at the series end, folds tile.
  for (std::size_t k = 1; k < all.folds.size(); ++k) CHECK(all.folds[k].test.begin == all.folds[k - 1].test.end);
}

TEST_CASE("one reader of the robot table: keys over the base, ranges from validate", "[common]") {
  using rcnav::experiments::Config;
  const auto base = rcnav::sims::sinar::sinar1();
  // Only what the table names changes; colour noise follows the distance noise unless given.
  auto o = rcnav::experiments::robot_options_from_config(
      Config::parse("[robot]\nsensors = 9\ndistance_noise = 0.05\n", "t.toml"), base);
  CHECK(o.sensors == 9);
  CHECK(o.noise.distance_std == 0.05);
  CHECK(o.noise.colour_std == 0.05);
  CHECK(o.radius == base.radius);
  CHECK(o.constant_speed == base.constant_speed);
  o = rcnav::experiments::robot_options_from_config(
      Config::parse("[robot]\ndistance_noise = 0.05\ncolour_noise = 0.01\nturn_noise_deg = 3.0\n", "t.toml"), base);
  CHECK(o.noise.colour_std == 0.01);
  CHECK(o.turn_noise_deg == 3.0);
  CHECK(o.sensors == base.sensors);
  // One rule for every chapter: a std above the normalised readings' range is refused, naming
  // the config, the key and the value.
  CHECK_THROWS_WITH(rcnav::experiments::robot_options_from_config(
                        Config::parse("[robot]\ndistance_noise = 2.0\n", "t.toml"), base),
                    Catch::Contains("t.toml: parameter 'robot.distance_noise' = 2") && Catch::Contains("distance_std"));
  CHECK_THROWS_WITH(rcnav::experiments::robot_options_from_config(
                        Config::parse("[robot]\nsensors = 400\n", "t.toml"), base),
                    Catch::Contains("'robot.sensors' = 400"));
  // Chapters 4-7 see distance sensors only.
  CHECK_FALSE(rcnav::experiments::robot_from_config(Config::parse("[robot]\nsensors = 17\n", "t.toml")).colour_sensors);
}

}  // namespace rcnav_test_experiments_common
