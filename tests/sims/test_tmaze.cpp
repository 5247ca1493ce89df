// The T-mazes and their rule driver: the correct arm in the noise-free case, the thesis's
// run-length statistics with the thesis's noise, the warm-up and the sign.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>

#include "rcnav/sims/map.hpp"
#include "rcnav/sims/sinar/robot.hpp"
#include "rcnav/sims/sinar/tmaze.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_sims_tmaze {

using namespace rcnav::sims;
using namespace rcnav::sims::sinar;

namespace {

struct Stats {
  double mean = 0, std = 0;
  int successes = 0, runs = 0;
  std::int64_t collisions = 0;
};

Stats drive(const std::string& maze, RobotOptions robot, int runs, std::uint64_t base) {
  auto g = std::make_shared<const WorldGeometry>(load_world(maze));
  SinarSim sim(g, robot, 1);
  const auto layout = TmazeLayout::from_map(g->spec());
  Stats s;
  double sum = 0, sum2 = 0;
  for (int k = 0; k < runs; ++k) {
    const Side side = k % 2 ? Side::Right : Side::Left;
    TmazeDriver driver(layout, side);
    const TmazeRun run = run_tmaze_episode(sim, driver, side, base + k, 100, true);
    sum += run.steps;
    sum2 += run.steps * run.steps;
    s.successes += run.success;
    s.collisions += run.recording.collisions();
    ++s.runs;
  }
  s.mean = sum / runs;
  s.std = std::sqrt(std::max(0.0, sum2 / runs - s.mean * s.mean));
  return s;
}

}  // namespace

TEST_CASE("the rule driver reaches the correct arm without noise", "[sims][tmaze]") {
  for (const char* maze : {"tmazeA", "tmazeB"})
    for (auto robot : {sinar2(), sinar3()}) {
      robot.noise = {0, 0};
      robot.turn_noise_deg = robot.speed_noise = 0;
      const Stats s = drive(maze, robot, 20, 100);
      REQUIRE(s.successes == s.runs);
      REQUIRE(s.collisions == 0);
    }
}

TEST_CASE("the rule driver's run lengths match the thesis with the thesis's noise", "[sims][tmaze]") {
  // Thesis 3.3.2: 26.3 (std 1.6) steps in maze A, 34.9 (std 1.5) in maze B.
  const Stats a = drive("tmazeA", sinar3(), 100, 7000);
  const Stats b = drive("tmazeB", sinar3(), 100, 8000);
  REQUIRE(a.successes == a.runs);
  REQUIRE(b.successes == b.runs);
  REQUIRE(a.mean == Approx(26.3).margin(1.0));
  REQUIRE(b.mean == Approx(34.9).margin(1.0));
  REQUIRE(a.std > 0.8);
  REQUIRE(a.std < 3.0);
  REQUIRE(b.std > 0.8);
  REQUIRE(b.std < 3.0);
}

TEST_CASE("an episode holds still for the warm-up and shows one sign", "[sims][tmaze]") {
  auto g = std::make_shared<const WorldGeometry>(load_world("tmazeA"));
  auto robot = sinar3();
  robot.noise = {0, 0};
  SinarSim sim(g, robot, 1);
  const auto layout = TmazeLayout::from_map(g->spec());
  TmazeDriver driver(layout, Side::Right);
  const TmazeRun run = run_tmaze_episode(sim, driver, Side::Right, 42, 60, true);
  const Recording& rec = run.recording;
  REQUIRE(rec.size() == static_cast<std::size_t>(20 + run.steps));
  for (std::size_t t = 0; t < 20; ++t) {
    REQUIRE(rec.held()[t] == 1);
    REQUIRE(rec.pose_at(t).x == rec.pose_at(0).x);
    REQUIRE(rec.action()[2 * t + 1] == 0.0);
  }
  REQUIRE(rec.held()[20] == 0);
  // The start is jittered within [-10, 10] and [-15, 15] degrees of the map's start.
  REQUIRE(std::abs(rec.pose_at(0).x - 340) <= 10);
  REQUIRE(std::abs(rec.pose_at(0).y - 30) <= 10);
  REQUIRE(std::abs(rad2deg(rec.pose_at(0).heading) - 90) <= 15);
  // Only right-side sensors (negative angles, the first three of seven) ever see red.
  bool seen = false;
  for (std::size_t t = 0; t < rec.size(); ++t)
    for (int k = 0; k < 7; ++k)
      if (colour_from_code(rec.colour()[t * 7 + k]) == Colour::Red) {
        REQUIRE(k < 3);
        seen = true;
      }
  REQUIRE(seen);
  REQUIRE(sim.world().object_visible(1));
  REQUIRE_FALSE(sim.world().object_visible(0));
  REQUIRE(run.success);
  REQUIRE(tmaze_success(layout, Side::Right, {381, 0}));
  REQUIRE_FALSE(tmaze_success(layout, Side::Left, {300, 0}));
  REQUIRE(tmaze_success(layout, Side::Left, {299.9, 0}));
}

}  // namespace rcnav_test_sims_tmaze
