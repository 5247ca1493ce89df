// Chapter 4 localisation with the e-puck: the simulated e-puck 2 in E2 (ch4.loc.E2,
// ch4.room.E2) and the real e-puck stand-in in E3 (ch4.loc.E3, ch4.room.E3). A tiny
// configuration of each runs end to end on ODE physics with the right rows, claims and
// figures; the leak comparison equals separate runs of the same weights; the distance to a
// label change against a hand-computed case; bad configs fail with clear errors.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include "common/protocol.hpp"
#include "common/classification_task.hpp"
#include "rcnav/experiments/registry.hpp"
#include "rcnav/experiments/runner.hpp"
#include "rcnav/kernels/random.hpp"
#include "experiment_runs.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_experiments_ch4_epuck_localisation {

using namespace rcnav::experiments;
namespace fs = std::filesystem;
using rcnav::Index;
using rcnav::MatrixXd;
using rcnav::test::row_named;

namespace {

// A short run of E2 itself, tiny reservoirs, three blocks (the last one held out).
const std::vector<std::string> kTiny = {"data.steps=9000",       "reservoir.size=30",    "reservoir.warmup=10",
                                        "protocol.reservoirs=2", "protocol.folds=3",     "protocol.cv_reservoirs=1"};

RunSummary run_tiny(const std::string& id, std::vector<std::string> extra = {}) {
  auto o = kTiny;
  o.insert(o.end(), extra.begin(), extra.end());
  return rcnav::test::run_with(id, o, rcnav::test::fresh_dir("ch4_epuck", id));
}

double sum_of_counts(const nlohmann::json& counts) {
  double s = 0;
  for (const auto& [label, n] : counts.items()) s += n.get<double>();
  return s;
}

void check_common(const RunSummary& s) {
  for (const auto& row : s.result.rows) {
    INFO(row.metric);
    if (std::isfinite(row.rcnav_mean)) REQUIRE((row.rcnav_mean >= 0.0 && row.rcnav_mean <= 100.0));
  }
  REQUIRE(row_named(s, "test CR (leak no)").n == 2);
  REQUIRE(row_named(s, "test CR (leak yes(3), 3 pools, leak ").n == 2);
  REQUIRE(row_named(s, "test CR over all 3 blocks").n == 1);
  for (const auto& f : s.result.figures) REQUIRE(fs::file_size(s.out_dir / f.file) > 200);
}

}  // namespace

TEST_CASE("ch4.loc.E2 runs end to end in E2 and compares no leak with 3 leak pools", "[ch4][epuck]") {
  const auto s = run_tiny("ch4.loc.E2");
  check_common(s);
  REQUIRE(row_named(s, "test CR (leak no)").thesis.value() == Approx(78.9));
  REQUIRE(row_named(s, "test CR (leak yes(3)").thesis.value() == Approx(85.1));
  REQUIRE(row_named(s, "single-run test CR (Fig. 4.13(a)").thesis.value() == Approx(77.7));
  REQUIRE(row_named(s, "single-run test CR (Fig. 4.13(b)").thesis.value() == Approx(84.0));
  REQUIRE(s.result.figures.size() == 2);
  REQUIRE(s.result.claims.size() == 1);
  // Every step has a location label (the nearest of the 30 points).
  REQUIRE(s.result.details()["location_steps"].size() == 30);
  REQUIRE(sum_of_counts(s.result.details()["location_steps"]) == 9000);
  REQUIRE(s.result.details()["inputs"].get<int>() == 10);  // 8 sensors + 2 wheel speeds
  REQUIRE(s.result.details()["run"]["collisions"].get<int>() == 0);  // the waypoint follower keeps off the walls
}

TEST_CASE("ch4.room.E2 gives the per-room rates of Table 4.8 and checks where the errors fall", "[ch4][epuck]") {
  const auto s = run_tiny("ch4.room.E2");
  check_common(s);
  REQUIRE(row_named(s, "test CR (leak yes(3)").thesis.value() == Approx(93.1));
  REQUIRE(row_named(s, "test TP room 1").thesis.value() == Approx(95.4));
  REQUIRE(row_named(s, "test TP room 4").thesis.value() == Approx(93.1));
  REQUIRE(row_named(s, "test TP room 2 (all blocks, cross-validated)").n == 1);
  REQUIRE(row_named(s, "single-run test CR (Fig. 4.15").thesis.value() == Approx(93.6));
  REQUIRE(s.result.figures.size() == 1);
  REQUIRE(s.result.claims.size() == 1);
  REQUIRE(s.result.claims[0].text == "most room errors fall at room transitions (E2)");
  REQUIRE(sum_of_counts(s.result.details()["room_steps"]) == 9000);
}

TEST_CASE("ch4.loc.E3 and ch4.room.E3 run the wall-following real e-puck stand-in on its 8 sensors", "[ch4][epuck]") {
  const std::vector<std::string> e3 = {"data.steps=3000", "reservoir.warmup=50"};
  const auto loc = run_tiny("ch4.loc.E3", e3);
  check_common(loc);
  REQUIRE(row_named(loc, "test CR (leak yes(3), 3 pools, leak 0.005/0.01/0.2)").thesis.value() == Approx(83.3));
  REQUIRE(loc.result.details()["location_steps"].size() == 34);
  REQUIRE(sum_of_counts(loc.result.details()["location_steps"]) == 3000);
  REQUIRE(loc.result.details()["run"]["side_switches"].get<int>() >= 0);
  REQUIRE(loc.result.figures.size() == 1);  // Fig. 4.14
  const auto room = run_tiny("ch4.room.E3", e3);
  REQUIRE(row_named(room, "single-run test CR (Fig. 4.16").thesis.value() == Approx(98.1));
  REQUIRE(room.result.details()["room_steps"].size() == 4);
  REQUIRE_FALSE(row_named(room, "test TP room 1").thesis.has_value());  // Table 4.8 gives none for E3
  REQUIRE(loc.result.details()["inputs"].get<int>() == 8);  // the 8 distance sensors alone (n_i = 8)
  REQUIRE_THROWS_WITH(run_tiny("ch4.loc.E3", {"data.steps=3000", "controller.kind=\"drunk\""}),
                      Catch::Contains("controller.kind") && Catch::Contains("drunk"));
}

TEST_CASE("the leak comparison runs the same weights with and without leak", "[ch4]") {
  // Three classes following a slow square wave of the first input.
  const Index T = 900;
  rcnav::Rng rng(5);
  MatrixXd u(T, 3);
  std::vector<int> cls(static_cast<std::size_t>(T));
  for (Index t = 0; t < T; ++t) {
    cls[static_cast<std::size_t>(t)] = static_cast<int>((t / 50) % 3);
    u(t, 0) = cls[static_cast<std::size_t>(t)] - 1.0 + 0.3 * rng.normal();
    u(t, 1) = rng.normal();
    u(t, 2) = std::sin(0.01 * static_cast<double>(t));
  }
  const ClassData data = make_class_data(u, cls, {1, 2, 3}, Relabel::None);
  rcnav::engine::ReservoirSpec pooled;
  pooled.size = 24;
  pooled.warmup = 5;
  pooled.downsample = 2;
  pooled.output_function = rcnav::engine::OutputFunction::Wta;
  pooled.pools = {{0.5, 0, 0.1}, {0.5, 0, 1.0}};
  const std::uint64_t seed = 99;
  const auto runs = compare_leak(pooled, data, {3, 2, 1}, 2, seed, nullptr);
  REQUIRE(runs.plain.size() == 2);
  REQUIRE(runs.cv.size() == 1);
  for (int r = 0; r < 2; ++r) {
    auto plain = pooled;
    plain.pools.clear();
    plain.leak = 1.0;
    plain.seed = reservoir_seed(seed, r);
    auto leaky = pooled;
    leaky.seed = plain.seed;
    REQUIRE(runs.plain[static_cast<std::size_t>(r)].test_cr == run_classification(plain, data, 3, 2).test_cr);
    REQUIRE(runs.leak[static_cast<std::size_t>(r)].test_cr == run_classification(leaky, data, 3, 2).test_cr);
    if (r == 0) REQUIRE(runs.cv[0] == run_classification(leaky, data, 3, 0).test_cr);
  }
  // The pools make a difference (the comparison is not of one network with itself).
  REQUIRE(runs.plain[0].train_cr != runs.leak[0].train_cr);
}

TEST_CASE("steps to the nearest label change", "[ch4]") {
  // Changes at t = 3 (1 -> 2) and t = 5 (2 -> 3).
  REQUIRE(steps_to_label_change({1, 1, 1, 2, 2, 3}) == std::vector<long>{3, 2, 1, 0, 1, 0});
  const auto none = steps_to_label_change({4, 4, 4});
  for (long d : none) REQUIRE(d > 3);
  REQUIRE(steps_to_label_change({}).empty());
}

TEST_CASE("bad E2 configs fail with clear errors", "[ch4][epuck]") {
  REQUIRE_THROWS_WITH(run_tiny("ch4.room.E2", {"world.map=\"E1\""}),
                      Catch::Contains("world.map") && Catch::Contains("[[room]]"));
  REQUIRE_THROWS_WITH(run_tiny("ch4.loc.E2", {"protocol.folds=1"}), Catch::Contains("protocol.folds"));
  REQUIRE_THROWS_WITH(run_tiny("ch4.loc.E2", {"robot.variant=\"epuck9\""}), Catch::Contains("robot.variant"));
}

}  // namespace rcnav_test_experiments_ch4_epuck_localisation
