// The SINAR robot: kinematics, collisions (never inside a wall, step back, counted), refusal
// of bad poses, captures and the respawn rules, holding and teleporting.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>

#include "rcnav/kernels/error.hpp"
#include "rcnav/sims/map.hpp"
#include "rcnav/sims/rollout.hpp"
#include "rcnav/sims/sinar/robot.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_sims_robot {

using namespace rcnav::sims;
using namespace rcnav::sims::sinar;
using Catch::Matchers::Contains;

namespace {

std::shared_ptr<const WorldGeometry> geometry(const std::string& text) {
  return std::make_shared<const WorldGeometry>(parse_map(text, "test"));
}

const char* kCorridor = R"(
[map]
name = "corridor"
size = [400, 100]
[start]
at = [50, 50]
[targets]
policy = "restore_others"
[[wall]]
rect = [0, 0, 400, 100]
[[target]]
name = "east"
rect = [370, 45, 380, 55]
[[target]]
name = "west"
rect = [20, 45, 30, 55]
)";

RobotOptions quiet(RobotOptions o) {
  o.noise = {0, 0};
  return o;
}

}  // namespace

TEST_CASE("the robot turns, then moves along its new heading", "[sims][robot]") {
  auto o = quiet(sinar2());
  o.turn_noise_deg = o.speed_noise = 0;
  SinarSim sim(geometry(kCorridor), o, 1, {100, 50, 0});
  sim.step({10, 5}, false);
  REQUIRE(sim.pose().heading == Approx(deg2rad(10)));
  REQUIRE(sim.pose().x == Approx(100 + 5 * std::cos(deg2rad(10))));
  REQUIRE(sim.pose().y == Approx(50 + 5 * std::sin(deg2rad(10))));
  // Limits: at most 15 degrees and 17 d.u. per step, never backwards.
  sim.step({90, 100}, false);
  REQUIRE(sim.last_applied().turn_deg == 15);
  REQUIRE(sim.last_applied().speed == 17);
  sim.step({-90, -3}, false);
  REQUIRE(sim.last_applied().turn_deg == -15);
  REQUIRE(sim.last_applied().speed == 0);
  // SINAR 1 moves at a constant 0.28 whatever the speed command.
  SinarSim one(geometry(kCorridor), quiet(sinar1()), 1, {100, 50, 0});
  one.step({0, 17}, false);
  REQUIRE(one.pose().x == Approx(100.28));
  // Held: no motion at all.
  one.step({15, 17}, true);
  REQUIRE(one.pose().x == Approx(100.28));
  REQUIRE(one.pose().heading == 0);
}

TEST_CASE("bad poses are refused with a clear message", "[sims][robot]") {
  auto g = geometry(kCorridor);
  REQUIRE_THROWS_WITH(SinarSim(g, sinar1(), 1, {5, 50, 0}), Contains("overlaps a wall") && Contains("corridor"));
  REQUIRE_THROWS_WITH(SinarSim(g, sinar1(), 1, {500, 50, 0}), Contains("outside map"));
  SinarSim sim(g, sinar1(), 1);
  REQUIRE_THROWS_WITH(sim.teleport({200, 95, 0}), Contains("teleport") && Contains("overlaps"));
  sim.teleport({200, 60, 1.0});
  REQUIRE(sim.pose().x == 200);
  auto o = sinar1();
  o.range = -5;
  REQUIRE_THROWS_WITH(SinarSim(g, o, 1), Contains("range") && Contains("-5"));
}

TEST_CASE("a blocked move steps back, turns a little and is counted", "[sims][robot]") {
  auto o = quiet(sinar2());
  o.turn_noise_deg = o.speed_noise = 0;
  o.step_back = 1.0;
  o.collision_turn_deg = 10;
  SinarSim sim(geometry(kCorridor), o, 3, {385, 50, 0});  // 5 d.u. from the east wall
  const StepOutcome out = sim.step({0, 10}, false);
  REQUIRE(out.collided);
  REQUIRE(sim.collisions() == 1);
  REQUIRE(sim.pose().x == Approx(384));  // one step back
  const double turned = std::abs(rad2deg(sim.pose().heading));
  REQUIRE(turned >= 5);
  REQUIRE(turned <= 10);
}

TEST_CASE("the robot never ends a step inside a wall", "[sims][robot]") {
  // A random driver at full speed bouncing around a cluttered room.
  auto g = geometry(R"(
[map]
name = "clutter"
size = [300, 300]
[start]
at = [150, 150]
[[wall]]
rect = [0, 0, 300, 300]
[[wall]]
points = [[60, 60], [120, 80], [90, 130]]
[[wall]]
points = [[200, 40], [200, 140]]
closed = false
[[wall]]
rect = [180, 200, 260, 230]
[[blinker]]
rect = [40, 200, 90, 250]
on_steps = [5, 20]
off_steps = [5, 20]
)");
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SinarSim sim(g, sinar2(), seed);
    rcnav::Rng rng(seed);
    FunctionController wild([&](const Observation&) { return Action{rng.uniform(-15, 15), rng.uniform(0, 17)}; });
    RolloutOptions ro;
    ro.steps = 3000;
    const Recording rec = run_rollout(sim, wild, ro);
    REQUIRE(rec.collisions() > 0);
    for (std::size_t t = 0; t < rec.size(); ++t) {
      const Pose p = rec.pose_at(t);
      REQUIRE_FALSE(g->walls().capsule_hits(p.position(), p.position(), sim.body_radius()));
    }
    REQUIRE_FALSE(sim.world().blocked(sim.pose().position(), sim.pose().position(), sim.body_radius()));
  }
}

TEST_CASE("capture and respawn rules", "[sims][robot]") {
  auto o = quiet(sinar2());
  o.turn_noise_deg = o.speed_noise = 0;
  SECTION("restore_others: capturing one puts the other back (S1, S3)") {
    SinarSim sim(geometry(kCorridor), o, 1, {340, 50, 0});
    REQUIRE(sim.world().visible_targets() == 2);
    StepOutcome out{};
    for (int i = 0; i < 5 && out.captured < 0; ++i) out = sim.step({0, 10}, false);
    REQUIRE(out.captured == 0);  // "east"
    REQUIRE_FALSE(sim.world().target_visible(0));
    REQUIRE(sim.world().target_visible(1));
    // Drive west to the other one: capturing it restores the first.
    sim.teleport({60, 50, std::numbers::pi});
    out = {};
    for (int i = 0; i < 5 && out.captured < 0; ++i) out = sim.step({0, 10}, false);
    REQUIRE(out.captured == 1);
    REQUIRE(sim.world().target_visible(0));
    REQUIRE_FALSE(sim.world().target_visible(1));
    REQUIRE(sim.captures() == 2);
  }
  SECTION("one_random: exactly one visible, another appears on capture (S4-S7)") {
    std::string text = kCorridor;
    text.replace(text.find("restore_others"), 14, "one_random");
    text += "[[target]]\nrect = [200, 10, 210, 20]\n";
    auto g = geometry(text);
    int first_counts[3] = {0, 0, 0};
    for (std::uint64_t seed = 0; seed < 60; ++seed) {
      World w(g, seed);
      REQUIRE(w.visible_targets() == 1);
      int vis = -1;
      for (int i = 0; i < 3; ++i)
        if (w.target_visible(i)) vis = i;
      ++first_counts[vis];
      // Capture it with a circle placed on it: another (never the same) appears.
      const Vec2 at = g->spec().targets[vis].shape.bounds().lo;
      REQUIRE(w.capture(at, 5) == vis);
      REQUIRE(w.visible_targets() == 1);
      REQUIRE_FALSE(w.target_visible(vis));
    }
    for (int c : first_counts) REQUIRE(c > 5);  // all three get drawn
  }
  SECTION("stay_captured") {
    std::string text = kCorridor;
    text.replace(text.find("restore_others"), 14, "stay_captured");
    World w(geometry(text), 1);
    REQUIRE(w.capture({375, 50}, 5) == 0);
    REQUIRE(w.capture({375, 50}, 5) == -1);
    REQUIRE(w.visible_targets() == 1);
  }
}

}  // namespace rcnav_test_sims_robot
