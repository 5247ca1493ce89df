// ch3.tmaze end to end on a tiny configuration: a row per table cell, percentages in range,
// the two claims checked, figures written, and bad settings rejected by key.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>
#include "rcnav/experiments/registry.hpp"
#include "rcnav/experiments/runner.hpp"
#include "rcnav/kernels/error.hpp"
#include "temp_paths.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_experiments_ch3_tmaze {

using namespace rcnav::experiments;
namespace fs = std::filesystem;

TEST_CASE("ch3.tmaze runs end to end on a tiny configuration", "[ch3][tmaze]") {
  register_builtin_experiments();
  const Experiment& e = *require_experiment("ch3.tmaze");
  const Config c = make_config(e, Protocol::Full,
                               {"reservoir.size=20", "data.episodes=4", "protocol.reservoirs=2", "protocol.runs=2"});
  const fs::path dir = rcnav::test::unique_temp_path("ch3_tmaze");
  fs::create_directories(dir);
  RunContext ctx{c, Protocol::Full, dir, 11, 0, nullptr, "ch3.tmaze"};
  const auto r = e.run(ctx);

  // 2 noise levels x 2 mazes x 2 robot models x 2 sides, the driver's run length per maze, and
  // the cue-to-turn gap per maze and model (first noise level).
  REQUIRE(r.rows.size() == 16 + 2 + 4);
  int with_thesis = 0, gap_rows = 0;
  for (const auto& row : r.rows) {
    if (row.metric.rfind("cue-to-turn gap", 0) == 0) {
      ++gap_rows;
      REQUIRE(row.unit == "steps");
      REQUIRE(row.thesis.has_value() == (row.metric.find("7 sensors") != std::string::npos));
      if (row.n > 0) REQUIRE(row.rcnav_mean >= 1.0);  // a turn after the last sighting, never at it
      continue;
    }
    REQUIRE(std::isfinite(row.rcnav_mean));
    if (row.unit == "%") {
      REQUIRE(row.rcnav_mean >= 0.0);
      REQUIRE(row.rcnav_mean <= 100.0);
      REQUIRE(row.n == 2);
      with_thesis += row.thesis.has_value() ? 1 : 0;
    } else {
      REQUIRE(row.unit == "steps");
      REQUIRE(row.rcnav_mean > 5.0);   // the driver needs tens of steps to reach an arm
      REQUIRE(row.rcnav_mean < 200.0);
    }
  }
  REQUIRE(with_thesis == 16);
  REQUIRE(gap_rows == 4);
  // Success percentages are multiples of 100 / (runs / 2) for each reservoir.
  REQUIRE(r.claims.size() == 4);
  REQUIRE(r.claims[0].text == "7 sensors beat 3 in the T-maze");
  REQUIRE(r.claims[1].text == "the longer T-maze is harder");
  REQUIRE(r.claims[2].text.find("cue-to-turn gap") != std::string::npos);
  REQUIRE(r.claims[3].text == "more sensor noise hurts maze B-7 most");
  REQUIRE(r.figures.size() == 4);
  for (const auto& f : r.figures) REQUIRE(fs::exists(dir / f.file));
  REQUIRE(r.details()["conditions"].size() == 4);
  REQUIRE(r.details()["conditions"][0]["driver_steps"].size() == 4);
}

TEST_CASE("ch3.tmaze rejects bad settings with the key in the message", "[ch3][tmaze]") {
  register_builtin_experiments();
  const Experiment& e = *require_experiment("ch3.tmaze");
  const auto fails = [&](const std::string& set, const std::string& key) {
    const Config c = make_config(e, Protocol::Full, {set});
    RunContext ctx{c, Protocol::Full, "", 1, 0, nullptr, "ch3.tmaze"};
    REQUIRE_THROWS_WITH(e.run(ctx), Catch::Contains(key));
  };
  fails("protocol.runs=3", "protocol.runs");
  fails("mazes.test_steps=[38]", "mazes");
  fails("robot.test_noise=[2.0]", "robot.test_noise");
  fails("robot.sensors=[]", "robot.sensors");
}

}  // namespace rcnav_test_experiments_ch3_tmaze
