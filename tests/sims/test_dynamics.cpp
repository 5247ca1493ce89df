// Blinking and moving obstacles follow their seeds; events fire on entry with the right
// heading and last their duration; location and room labels.
#include <catch2/catch.hpp>

#include <memory>
#include <string>
#include <vector>

#include "rcnav/sims/events.hpp"
#include "rcnav/sims/map.hpp"
#include "rcnav/sims/world.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_sims_dynamics {

using namespace rcnav::sims;

namespace {

std::shared_ptr<const WorldGeometry> arena(bool movers = true) {
  std::string text = R"(
[map]
name = "arena"
size = [400, 300]
[[wall]]
rect = [0, 0, 400, 300]
[[wall]]
rect = [180, 120, 220, 180]
[[blinker]]
rect = [50, 50, 70, 70]
on_steps = [3, 30]
off_steps = [3, 30]
[[blinker]]
rect = [300, 50, 320, 70]
on_steps = [10, 10]
off_steps = [4, 4]
start_on = false
[[location]]
label = 1
at = [50, 150]
[[location]]
label = 2
at = [350, 150]
[[room]]
label = 7
rect = [0, 0, 200, 300]
[[event]]
label = 4
rect = [100, 0, 120, 300]
heading_deg = [-45, 45]
duration = 5
)";
  if (movers) text += "[[mover]]\nat = [100, 200]\nradius = 10\nspeed = 1.5\nturn_std_deg = 20\n"
                      "[[mover]]\nat = [300, 200]\nradius = 10\nspeed = 1.5\n";
  return std::make_shared<const WorldGeometry>(parse_map(text, "arena"));
}

struct Trace {
  std::vector<int> blink;
  std::vector<double> mover;
};

Trace trace(std::uint64_t seed, Vec2 robot, int steps, bool movers) {
  World w(arena(movers), seed);
  Trace t;
  for (int i = 0; i < steps; ++i) {
    w.advance(robot, 10);
    t.blink.push_back(w.blinker_on(0) + 2 * w.blinker_on(1));
    if (movers) {
      t.mover.push_back(w.mover_position(0).x);
      t.mover.push_back(w.mover_position(1).y);
    }
  }
  return t;
}

}  // namespace

TEST_CASE("blinkers and movers follow their seeds", "[sims][dynamics]") {
  const Trace a = trace(5, {350, 250}, 2000, true), b = trace(5, {350, 250}, 2000, true);
  const Trace c = trace(6, {350, 250}, 2000, true);
  REQUIRE(a.blink == b.blink);
  REQUIRE(a.mover == b.mover);
  REQUIRE(a.blink != c.blink);
  REQUIRE(a.mover != c.mover);
  // Without movers, a robot elsewhere (touching no obstacle) does not change the schedule.
  REQUIRE(trace(5, {350, 250}, 2000, false).blink == trace(5, {30, 280}, 2000, false).blink);
}

TEST_CASE("blink periods follow the map's ranges", "[sims][dynamics]") {
  const Trace t = trace(1, {350, 250}, 3000, false);
  // Blinker 1 has fixed periods: 4 steps off then 10 on, starting off.
  std::vector<int> runs;
  int run = 1;
  for (std::size_t i = 1; i < t.blink.size(); ++i) {
    if (((t.blink[i] >> 1) & 1) == ((t.blink[i - 1] >> 1) & 1)) ++run;
    else {
      runs.push_back(run);
      run = 1;
    }
  }
  REQUIRE(runs.size() > 100);
  for (std::size_t i = 1; i < runs.size(); ++i) REQUIRE(runs[i] == (i % 2 ? 10 : 4));
  // Blinker 0's periods all lie in [3, 30] and take many values.
  std::vector<int> r0;
  run = 1;
  for (std::size_t i = 1; i < t.blink.size(); ++i) {
    if ((t.blink[i] & 1) == (t.blink[i - 1] & 1)) ++run;
    else {
      r0.push_back(run);
      run = 1;
    }
  }
  for (std::size_t i = 1; i < r0.size(); ++i) {
    REQUIRE(r0[i] >= 3);
    REQUIRE(r0[i] <= 30);
  }
}

TEST_CASE("moving obstacles move slowly and never enter walls or the robot", "[sims][dynamics]") {
  World w(arena(), 3);
  const Vec2 robot{150, 150};
  Vec2 prev = w.mover_position(0);
  double travelled = 0;
  for (int i = 0; i < 5000; ++i) {
    w.advance(robot, 10);
    const Vec2 p = w.mover_position(0);
    REQUIRE(norm(p - prev) <= 1.5 + 1e-9);
    travelled += norm(p - prev);
    prev = p;
    for (int m = 0; m < 2; ++m) {
      const Vec2 q = w.mover_position(m);
      REQUIRE_FALSE(w.geometry().walls().capsule_hits(q, q, 10));
      REQUIRE(norm(q - robot) >= 20 - 1e-9);
    }
    REQUIRE(norm(w.mover_position(0) - w.mover_position(1)) >= 20 - 1e-9);
  }
  REQUIRE(travelled > 1000);  // it does move
  // A ray hits a mover: cast from its left at its current position.
  const Vec2 q = w.mover_position(1);
  const RayHit h = w.cast({q.x - 40, q.y}, {1, 0}, 300);
  REQUIRE(h.kind == HitKind::Mover);
  REQUIRE(h.distance == Approx(30).margin(10 * (1 - std::cos(3.14159 / 8)) + 1e-9));
}

TEST_CASE("events fire on entry with the right heading and last their duration", "[sims][dynamics]") {
  const auto g = arena();
  EventTracker ev(g->spec());
  std::vector<int> labels;
  // Walk east across the band x in [100, 120] at 5 d.u. per step, then back west.
  for (double x = 80; x <= 140; x += 5) labels.push_back(ev.update({x, 150, 0}));
  std::vector<int> back;
  for (double x = 140; x >= 80; x -= 5) back.push_back(ev.update({x, 150, std::numbers::pi}));
  // Enters at x = 100 (index 4): active for 5 steps.
  REQUIRE(labels == std::vector<int>{0, 0, 0, 0, 4, 4, 4, 4, 4, 0, 0, 0, 0});
  // Westward the heading is out of range: nothing.
  for (int l : back) REQUIRE(l == 0);
  // A robot that starts inside the region has not entered it.
  EventTracker fresh(g->spec());
  REQUIRE(fresh.update({110, 150, 0}) == 0);
  REQUIRE(heading_in_range(deg2rad(170), deg2rad(160), deg2rad(-160)));
  REQUIRE_FALSE(heading_in_range(0, deg2rad(160), deg2rad(-160)));
}

TEST_CASE("location and room labels", "[sims][dynamics]") {
  const auto g = arena();
  REQUIRE(g->location_at({60, 100}) == 1);
  REQUIRE(g->location_at({300, 10}) == 2);
  REQUIRE(g->room_at({100, 100}) == 7);
  REQUIRE(g->room_at({300, 100}) == 0);
  REQUIRE(g->location_index(2) == 1);
  REQUIRE(g->location_index(9) == -1);
}

}  // namespace rcnav_test_sims_dynamics
