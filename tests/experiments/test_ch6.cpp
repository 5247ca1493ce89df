// Chapter 6 (generative RC) experiments: a tiny configuration of each runs end to end on a
// small ring world (tests/support/ring_world.hpp, independent of the thesis maps); rows, claims and figures
// have the right shape, results repeat exactly (also with another thread count), and bad
// configs fail with clear errors.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include "rcnav/experiments/registry.hpp"
#include "rcnav/experiments/runner.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/threading.hpp"
#include "experiment_runs.hpp"
#include "ring_world.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_experiments_ch6 {

using namespace rcnav::experiments;
namespace fs = std::filesystem;
using rcnav::test::row_named;

namespace {

fs::path ring_map() { return rcnav::test::ring_world_file("ch6"); }

fs::path fresh_dir(const std::string& name) { return rcnav::test::fresh_dir("ch6", name); }

// The ring, a fast robot, a tiny reservoir, short decimated data.
std::vector<std::string> tiny(std::vector<std::string> extra) {
  std::vector<std::string> o = {"world.map=\"" + ring_map().string() + "\"",
                                "robot.speed=2.0",
                                "reservoir.size=30",
                                "reservoir.warmup=10",
                                "reservoir.downsample=5",
                                "protocol.reservoirs=2",
                                "protocol.train_samples=200",
                                "protocol.test_samples=60"};
  o.insert(o.end(), extra.begin(), extra.end());
  return o;
}

RunSummary run_tiny(const std::string& id, const std::vector<std::string>& extra = {}) {
  return rcnav::test::run_with(id, tiny(extra), fresh_dir(id));
}

void check_rows(const RunSummary& s) {
  REQUIRE_FALSE(s.result.rows.empty());
  for (const auto& row : s.result.rows) {
    INFO(row.metric);
    REQUIRE(row.experiment == s.id);
    REQUIRE_FALSE(row.thesis.has_value());  // chapter 6 gives no numbers
    REQUIRE(std::isfinite(row.rcnav_mean));
    if (row.unit == "d.u." || row.unit == "NMSE" || row.unit == "ratio") REQUIRE(row.rcnav_mean >= 0.0);
    if (row.unit == "%") REQUIRE((row.rcnav_mean >= 0.0 && row.rcnav_mean <= 100.0));
  }
  for (const auto& f : s.result.figures) REQUIRE(fs::file_size(s.out_dir / f.file) > 200);
  REQUIRE(fs::exists(s.out_dir / "table.csv"));
}

}  // namespace

TEST_CASE("every chapter 6 experiment is registered with its config", "[ch6]") {
  register_builtin_experiments();
  for (const char* id : {"ch6.map.S4", "ch6.map.S5", "ch6.map.S4color", "ch6.path.S4", "ch6.faulttol.S5"}) {
    INFO(id);
    const auto e = find_experiment(id);
    REQUIRE(e != nullptr);
    REQUIRE(e->chapter() == 6);
    REQUIRE_FALSE(e->default_config().empty());
    REQUIRE_NOTHROW(make_config(*e, Protocol::Quick, {}));
    REQUIRE_NOTHROW(make_config(*e, Protocol::Full, {}));
  }
}

TEST_CASE("ch6.map.S4 draws the real and the generated map and scores both", "[ch6]") {
  const auto s = run_tiny("ch6.map.S4");
  check_rows(s);
  REQUIRE(row_named(s, "real noisy map: mean distance").n == 1);
  REQUIRE(row_named(s, "generated map: mean distance").n == 2);
  // Points of a map lie inside the 300 x 200 ring: no point is farther than the ring's size
  // from every wall.
  REQUIRE(row_named(s, "generated map: mean distance").rcnav_mean < 100.0);
  REQUIRE(row_named(s, "generated map: points / real").rcnav_mean > 0.0);
  REQUIRE(s.result.claims.size() == 1);
  REQUIRE(s.result.figures.size() == 2);
}

TEST_CASE("ch6 map results repeat exactly, with 1 or 2 threads", "[ch6]") {
  rcnav::set_thread_count(1);
  const auto a = run_tiny("ch6.map.S4");
  rcnav::set_thread_count(2);
  const auto b = run_tiny("ch6.map.S4");
  rcnav::set_thread_count(0);
  REQUIRE(a.result.rows.size() == b.result.rows.size());
  for (std::size_t i = 0; i < a.result.rows.size(); ++i) {
    INFO(a.result.rows[i].metric);
    REQUIRE(a.result.rows[i].rcnav_mean == b.result.rows[i].rcnav_mean);
  }
  // Another seed gives another run (the check above can fail).
  register_builtin_experiments();
  ExperimentRunOptions o;
  o.protocol = Protocol::Full;
  o.overrides = tiny({});
  o.out_dir = fresh_dir("seed");
  o.quiet = true;
  o.seed = 7;
  const auto c = run_experiment(*require_experiment("ch6.map.S4"), o);
  REQUIRE(c.result.rows[0].rcnav_mean != a.result.rows[0].rcnav_mean);
}

TEST_CASE("ch6.map.S4color compares the maps without and with colour nodes", "[ch6]") {
  const auto s = run_tiny("ch6.map.S4color");
  check_rows(s);
  REQUIRE(row_named(s, "generated map (without colour): mean distance").n == 2);
  REQUIRE(row_named(s, "generated map (with colour): mean distance").n == 2);
  REQUIRE(s.result.claims.size() == 1);
  REQUIRE(s.result.figures.size() == 3);
}

TEST_CASE("ch6.path.S4 dreams a path and a map from the situated state", "[ch6]") {
  const auto s = run_tiny("ch6.path.S4");
  check_rows(s);
  REQUIRE(row_named(s, "dreamed path: mean distance to the true path").n == 2);
  REQUIRE(row_named(s, "dreamed positions inside").unit == "%");
  // A dream that moves at all has a positive length; one that runs away is far longer than the
  // true path.
  const auto& length = row_named(s, "dreamed path length");
  REQUIRE(length.n == 2);
  REQUIRE(length.rcnav_mean > 0.0);
  REQUIRE(std::isfinite(length.rcnav_mean));
  REQUIRE(s.result.details()["nodes"] == 20);
  REQUIRE(s.result.figures.size() == 2);
}

TEST_CASE("ch6.faulttol.S5 gives an RC and a GRC error per broken-sensor count", "[ch6]") {
  const auto s = run_tiny("ch6.faulttol.S5", {"faults.broken_counts=[0, 3, 17]", "faults.runs=3",
                                              "reservoir.downsample_mode=\"resample\""});
  check_rows(s);
  REQUIRE(s.result.rows.size() == 6);
  // 2 reservoirs x 3 runs behind every row; all 17 sensors broken still gives a GRC estimate.
  REQUIRE(row_named(s, "plain RC test NMSE, 0 broken").n == 6);
  REQUIRE(row_named(s, "GRC test NMSE, 17 broken").n == 6);
  REQUIRE(s.result.details()["rc_mean_nmse"].size() == 3);
  REQUIRE(s.result.claims.size() == 1);
  REQUIRE(s.result.figures.size() == 2);
}

TEST_CASE("bad chapter 6 configs fail with clear errors", "[ch6]") {
  REQUIRE_THROWS_WITH(run_tiny("ch6.map.S4", {"reservoir.downsample_mode=\"resample\""}),
                      Catch::Contains("downsample_mode"));
  REQUIRE_THROWS_WITH(run_tiny("ch6.map.S4", {"reservoir.feedback=false"}), Catch::Contains("feedback"));
  REQUIRE_THROWS_WITH(run_tiny("ch6.map.S5", {"protocol.train_samples=5"}), Catch::Contains("train_samples"));
  REQUIRE_THROWS_WITH(run_tiny("ch6.map.S4", {"map.max_reading=2.0"}), Catch::Contains("map.max_reading"));
  REQUIRE_THROWS_WITH(run_tiny("ch6.faulttol.S5", {"faults.broken_counts=[0, 99]"}),
                      Catch::Contains("faults.broken_counts"));
  REQUIRE_THROWS_WITH(run_tiny("ch6.faulttol.S5", {"faults.runs=0"}), Catch::Contains("faults.runs"));
  REQUIRE_THROWS_WITH(run_tiny("ch6.path.S4", {"reservoir.feedback=false"}), Catch::Contains("feedback"));
}

}  // namespace rcnav_test_experiments_ch6
