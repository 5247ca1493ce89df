// Chapter 4 SINAR experiments: a tiny configuration of each runs end to end on a small ring
// world (tests/support/ring_world.hpp, so the test does not depend on the thesis maps), and its outputs have
// the right shape and sane ranges; bad configs fail with clear errors.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include "rcnav/experiments/registry.hpp"
#include "rcnav/experiments/runner.hpp"
#include "rcnav/kernels/error.hpp"
#include "ch4/kidnap_recovery.hpp"
#include "common/sinar_recording.hpp"
#include "experiment_runs.hpp"
#include "ring_world.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_experiments_ch4_sinar {

using namespace rcnav::experiments;
namespace fs = std::filesystem;
using rcnav::test::row_named;

namespace {

fs::path ring_map() { return rcnav::test::ring_world_file("ch4"); }

fs::path fresh_dir(const std::string& name) { return rcnav::test::fresh_dir("ch4", name); }

// Overrides shared by every tiny run: the ring world, a fast robot, a tiny reservoir.
std::vector<std::string> tiny(std::vector<std::string> extra) {
  std::vector<std::string> o = {"world.map=\"" + ring_map().string() + "\"", "robot.speed=2.0",
                                "reservoir.size=30", "reservoir.warmup=10", "protocol.reservoirs=2"};
  o.insert(o.end(), extra.begin(), extra.end());
  return o;
}

RunSummary run_tiny(const std::string& id, const std::vector<std::string>& extra) {
  return rcnav::test::run_with(id, tiny(extra), fresh_dir(id));
}

void check_rows(const RunSummary& s) {
  REQUIRE_FALSE(s.result.rows.empty());
  for (const auto& row : s.result.rows) {
    INFO(row.metric);
    REQUIRE(row.experiment == s.id);
    if (row.unit == "%" && std::isfinite(row.rcnav_mean)) {
      REQUIRE(row.rcnav_mean >= 0.0);
      REQUIRE(row.rcnav_mean <= 100.0);
    }
    REQUIRE(row.n >= 0);
  }
  for (const auto& f : s.result.figures) REQUIRE(fs::file_size(s.out_dir / f.file) > 200);
  REQUIRE(fs::exists(s.out_dir / "table.csv"));
}

}  // namespace

TEST_CASE("every chapter 4 SINAR experiment is registered with its config", "[ch4]") {
  register_builtin_experiments();
  for (const char* id : {"ch4.event.sinar", "ch4.event.epuck", "ch4.event.epuck.dtsweep", "ch4.resample-vs-size", "ch4.pose.S4", "ch4.pose.S5", "ch4.loc.S6",
                         "ch4.loc.S6mov", "ch4.loc.S7", "ch4.loc.E2", "ch4.loc.E3", "ch4.loc.noact", "ch4.room.E2", "ch4.room.E3", "ch4.kidnap.S6"}) {
    INFO(id);
    const auto e = find_experiment(id);
    REQUIRE(e != nullptr);
    REQUIRE(e->chapter() == 4);
    // Both protocols give a valid config.
    REQUIRE(make_config(*e, Protocol::Full, {}).integer("protocol.reservoirs") >= 1);
    REQUIRE(make_config(*e, Protocol::Quick, {}).integer("protocol.reservoirs") >= 1);
  }
}

TEST_CASE("ch4.event.sinar runs end to end on a tiny configuration", "[ch4]") {
  const auto s = run_tiny("ch4.event.sinar", {"data.steps=8000", "reservoir.downsample=5", "protocol.folds=3"});
  check_rows(s);
  const auto& test = row_named(s, "test CR");
  REQUIRE(test.n == 2);
  REQUIRE(std::isfinite(test.rcnav_mean));
  REQUIRE(test.thesis.value() == Approx(93.2));
  // "No event" dominates the ring, so any sensible detector beats chance by far.
  REQUIRE(test.rcnav_mean > 50.0);
  REQUIRE(row_named(s, "test TP event 1").n >= 1);
  REQUIRE(s.result.figures.size() == 1);
}

TEST_CASE("ch4.event.epuck runs end to end in E1 with the e-puck on ODE physics", "[ch4][epuck]") {
  // E1 itself (an e-puck world needs centimetres and waypoints), a short run, tiny reservoirs.
  const std::vector<std::string> o = {"data.steps=12000", "reservoir.size=30", "reservoir.warmup=10",
                                      "protocol.reservoirs=2", "protocol.folds=3"};
  const auto s = rcnav::test::run_with("ch4.event.epuck", o, fresh_dir("ch4.event.epuck"));
  check_rows(s);
  const auto& test = row_named(s, "test CR");
  REQUIRE(test.n == 2);
  REQUIRE(test.thesis.value() == Approx(92.3));
  REQUIRE(test.rcnav_mean > 50.0);  // "no event" dominates E1 as S3
  REQUIRE(row_named(s, "test TP event 4").n == 2);
  REQUIRE(s.result.details()["run"]["collisions"].get<int>() == 0);  // the waypoint follower keeps off the walls
  REQUIRE(s.result.details()["event_steps"].size() == 4);
  // The e-puck keys are checked.
  auto bad = [&](const std::string& kv) {
    auto with = o;
    with.push_back(kv);
    return rcnav::test::run_with("ch4.event.epuck", with, fresh_dir("ch4.event.epuck.bad"));
  };
  REQUIRE_THROWS_WITH(bad("robot.variant=\"epuck9\""), Catch::Contains("robot.variant") && Catch::Contains("epuck9"));
  REQUIRE_THROWS_WITH(bad("robot.dynamics=\"fast\""), Catch::Contains("robot.dynamics"));
  REQUIRE_THROWS_WITH(bad("world.robot=\"rover\""), Catch::Contains("world.robot"));
}

TEST_CASE("ch4.resample-vs-size gives one row per grid point and the plot", "[ch4]") {
  const auto s = run_tiny("ch4.resample-vs-size", {"data.steps=6000", "reservoir.downsample=5", "protocol.folds=3",
                                                   "grid.downsample=[2,5]", "grid.size=[10,30]"});
  check_rows(s);
  REQUIRE(s.result.rows.size() == 4);
  REQUIRE_FALSE(s.result.claims.empty());
  REQUIRE(s.result.details()["grid"].size() == 4);
}

TEST_CASE("ch4.event.epuck.dtsweep runs the Fig. 4.5 grid in E1 and reports the best d_t beside the thesis's",
          "[ch4][epuck]") {
  const std::vector<std::string> o = {"data.steps=9000", "reservoir.warmup=10", "protocol.reservoirs=2",
                                      "protocol.folds=3", "grid.downsample=[5,15]", "grid.size=[10,30]"};
  const auto s = rcnav::test::run_with("ch4.event.epuck.dtsweep", o, fresh_dir("ch4.event.epuck.dtsweep"));
  check_rows(s);
  REQUIRE(s.result.rows.size() == 5);  // 4 grid points + the best d_t
  const auto& best = row_named(s, "best d_t (n_r = 30)");
  REQUIRE(best.thesis.value() == Approx(15.0));
  const double b = best.rcnav_mean;
  REQUIRE((b == 5.0 || b == 15.0));
  REQUIRE(s.result.details()["best_downsample_largest_reservoir"] == static_cast<int>(b));
  // The claims on reservoir size; no d_t beyond 30 in this grid, so no deterioration claim.
  REQUIRE(s.result.claims.size() == 2);
  REQUIRE(s.result.figures.at(0).file == "fig4_5_dtsweep_epuck.svg");
}

TEST_CASE("ch4.pose.S4 regresses the pose with output feedback", "[ch4]") {
  const auto s = run_tiny("ch4.pose.S4", {"reservoir.downsample=5", "protocol.train_samples=400",
                                          "protocol.test_samples=100"});
  check_rows(s);
  const auto& r = row_named(s, "test NMSE (mean");
  REQUIRE(r.n == 2);
  REQUIRE(std::isfinite(r.rcnav_mean));
  REQUIRE(r.rcnav_mean >= 0.0);
  REQUIRE(r.thesis.value() == Approx(0.025));
  // The config's closed-loop passes add their own rows (and figure) beside the thesis protocol.
  const auto& cl = row_named(s, "test NMSE (mean of x, y, heading), closed-loop trained");
  REQUIRE(cl.n == 2);
  REQUIRE(std::isfinite(cl.rcnav_mean));
  REQUIRE(cl.thesis.value() == Approx(0.025));
  WARN("tiny S4 free-run NMSE: teacher forcing " << r.rcnav_mean << ", closed loop " << cl.rcnav_mean);
  REQUIRE(s.result.figures.size() == 2);
  REQUIRE(s.result.details()["closed_loop_passes"] == 32);
  // Without passes: the thesis's rows only.
  const auto plain = run_tiny("ch4.pose.S4", {"reservoir.downsample=5", "protocol.train_samples=400",
                                              "protocol.test_samples=100", "training.closed_loop_passes=0"});
  REQUIRE(plain.result.figures.size() == 1);
  for (const auto& row : plain.result.rows) REQUIRE(row.metric.find("closed-loop") == std::string::npos);
  REQUIRE(row_named(plain, "test NMSE (mean").rcnav_mean == Approx(r.rcnav_mean).epsilon(1e-12));
}

TEST_CASE("ch4.loc.S6 compares leak and no leak with a claim", "[ch4]") {
  const auto s = run_tiny("ch4.loc.S6", {"data.steps=12000", "reservoir.downsample=10", "protocol.folds=4"});
  check_rows(s);
  REQUIRE(row_named(s, "test CR (leak no)").n == 2);
  REQUIRE(row_named(s, "test CR (leak yes").n == 2);
  REQUIRE(row_named(s, "train CR (leak no)").thesis.value() == Approx(94.0));
  REQUIRE(s.result.claims.size() == 1);
  // The ring's 8 locations are easy: far above the 12.5 % of guessing.
  REQUIRE(row_named(s, "test CR (leak yes").rcnav_mean > 30.0);
  REQUIRE(s.result.details()["locations"] == 8);
  // The cross-validated row equals the leak rows of a run that cross-validates everything.
  const auto& cv = row_named(s, "test CR over all 4 blocks");
  REQUIRE(cv.n == 2);
  const auto all = run_tiny("ch4.loc.S6", {"data.steps=12000", "reservoir.downsample=10", "protocol.folds=4",
                                           "protocol.cross_validate=true"});
  REQUIRE(row_named(all, "test CR (leak yes").rcnav_mean == Approx(cv.rcnav_mean).epsilon(1e-12));
  for (const auto& r : all.result.rows) REQUIRE(r.metric.rfind("test CR over all", 0) != 0);  // no duplicate row
}

TEST_CASE("ch4.loc.noact runs the detector with and without the actuator input", "[ch4]") {
  const auto s = run_tiny("ch4.loc.noact", {"data.steps=12000", "reservoir.downsample=10", "protocol.folds=4"});
  check_rows(s);
  REQUIRE(s.result.rows.size() == 4);
  const auto& with = row_named(s, "test CR (sensors + actuator, n_i = 18");
  const auto& without = row_named(s, "test CR (sensors only, n_i = 17");
  REQUIRE(with.thesis.value() == Approx(90.7));
  REQUIRE_FALSE(without.thesis.has_value());  // the thesis gives no number, only "similar"
  REQUIRE(without.rcnav_mean > 30.0);          // far above the ring's 12.5 % of guessing
  REQUIRE(s.result.claims.size() == 1);
  REQUIRE(s.result.claims[0].passed == (std::fabs(with.rcnav_mean - without.rcnav_mean) <= 5.0));
}

TEST_CASE("ch4.kidnap.S6 reports the recovery after each teleport", "[ch4]") {
  const auto s = run_tiny("ch4.kidnap.S6", {"data.steps=12000", "reservoir.downsample=10", "kidnap.test_steps=3000",
                                            "kidnap.at=[1000,2000]", "kidnap.to=[3,7]", "kidnap.confirm_steps=10",
                                            "kidnap.plot_after=200"});
  check_rows(s);
  REQUIRE(s.result.figures.size() == 2);
  REQUIRE(s.result.details()["kidnaps_reservoir0"].size() == 2);
  REQUIRE(s.result.details()["kidnaps_reservoir0"][0]["to"] == 3);
}

TEST_CASE("the navigator keeps capturing S6's targets, the explorer mostly wanders", "[ch4]") {
  // Why ch4.loc.S6, S6mov, the kidnapping and ch7 record with the navigator: the thesis's
  // controller "keeps on capturing targets indefinitely" (docs/ch4.md).
  register_builtin_experiments();
  const auto explorer = make_config(*find_experiment("ch4.loc.S6"), Protocol::Full, {"controller.kind=explorer"});
  const auto navigator = make_config(*find_experiment("ch4.loc.S6"), Protocol::Full, {});
  REQUIRE(controller_kind(navigator) == "navigator");
  const auto geometry = load_geometry(navigator);
  const auto by_navigator = record_run(navigator, geometry, 3, 30000);
  const auto by_explorer = record_run(explorer, geometry, 3, 30000);
  REQUIRE(by_navigator.captures() >= 8);
  REQUIRE(by_navigator.captures() >= 2 * std::max<std::int64_t>(1, by_explorer.captures()));
  // Same seed, same run: the navigator's recording is deterministic.
  const auto again = record_run(navigator, geometry, 3, 30000);
  REQUIRE(again.distance() == by_navigator.distance());
}

TEST_CASE("bad chapter 4 configs fail with clear errors", "[ch4]") {
  REQUIRE_THROWS_WITH(run_tiny("ch4.loc.S6", {"controller.kind=wanderer"}), Catch::Contains("controller.kind"));
  REQUIRE_THROWS_WITH(run_tiny("ch4.loc.S6", {"controller.navigator_noise_deg=-1"}),
                      Catch::Contains("controller.navigator_noise_deg"));
  REQUIRE_THROWS_WITH(run_tiny("ch4.loc.S7", {"reservoir.size=0"}), Catch::Contains("size"));
  REQUIRE_THROWS_WITH(run_tiny("ch4.loc.S7", {"targets.relabel=sometimes"}), Catch::Contains("targets.relabel"));
  REQUIRE_THROWS_WITH(run_tiny("ch4.kidnap.S6", {"kidnap.to=[99,3]"}), Catch::Contains("location 99"));
  REQUIRE_THROWS_WITH(run_tiny("ch4.kidnap.S6", {"kidnap.at=[5]", "kidnap.to=[3,4]"}), Catch::Contains("kidnap.at"));
  REQUIRE_THROWS_WITH(run_tiny("ch4.pose.S5", {"reservoir.feedback=false"}), Catch::Contains("feedback"));
  REQUIRE_THROWS(run_tiny("ch4.event.sinar", {"world.map=\"/nonexistent/map.toml\""}));
}

TEST_CASE("kidnap recovery: steps and locations passed, none when correct from the kidnap on", "[ch4][kidnap]") {
  using rcnav::experiments::ch4::locations_passed;
  using rcnav::experiments::ch4::recovery;
  //                            t: 0  1  2  3  4  5  6  7  8  9
  const std::vector<int> truth{5, 5, 5, 6, 6, 7, 7, 7, 7, 7};
  const std::vector<int> late{1, 1, 1, 1, 1, 1, 7, 7, 7, 7};    // correct from t = 6
  const auto r = recovery(truth, late, 1, 10, 3);
  CHECK(r.steps == 5);  // kidnap at 1, first of 3 correct steps at 6
  CHECK(r.end == 6);
  CHECK(r.passed == std::vector<int>{5, 6, 7});
  CHECK(locations_passed(r) == 2);
  // Correct from the kidnap on: nothing passed (the bug: an empty list gave size - 1 = -1).
  const auto at_once = recovery(truth, truth, 5, 10, 3);
  CHECK(at_once.steps == 0);
  CHECK(at_once.passed.empty());
  CHECK(locations_passed(at_once) == 0);
  // Never confirmed: steps -1, the passed list covers the window.
  const auto never = recovery(truth, late, 1, 8, 3);
  CHECK(never.steps == -1);
  CHECK(never.end == 8);
}

}  // namespace rcnav_test_experiments_ch4_sinar
