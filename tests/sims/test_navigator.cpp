// The navigator: path lengths of its distance field, a blinker closing the only door, and
// sharing fields between copies without changing any trajectory.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>

#include "rcnav/sims/map.hpp"
#include "rcnav/sims/rollout.hpp"
#include "rcnav/sims/sinar/navigator.hpp"
#include "rcnav/sims/sinar/robot.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_sims_navigator {

using namespace rcnav::sims;
using namespace rcnav::sims::sinar;

namespace {

// Two rooms joined by one door (x = 200, y 40..100) that a blinker can close.
std::shared_ptr<const WorldGeometry> two_rooms(bool blinker_on) {
  std::string text = R"(
[map]
name = "two rooms"
size = [400, 200]
[start]
at = [50, 100]
[targets]
policy = "stay_captured"
[[wall]]
rect = [0, 0, 400, 200]
[[wall]]
points = [[200, 0], [200, 40]]
closed = false
[[wall]]
points = [[200, 100], [200, 200]]
closed = false
[[target]]
rect = [340, 150, 350, 160]
[[blinker]]
rect = [195, 40, 205, 100]
on_steps = [100000, 100000]
off_steps = [100000, 100000]
)";
  text += blinker_on ? "start_on = true\n" : "start_on = false\n";
  return std::make_shared<const WorldGeometry>(parse_map(text, "two rooms"));
}

}  // namespace

TEST_CASE("path lengths follow the free space", "[sims][navigator]") {
  auto g = two_rooms(false);
  World w(g, 1);
  SinarSim sim(g, sinar1(), 1);
  NavigatorController nav(w, 10, sim.sensors());
  // In the target's room, 40 d.u. from its face: the path ends where the robot (radius 10,
  // plus half a 5 d.u. cell) touches it, about 40 - 12.5 d.u. away.
  const double direct = nav.path_length(0, {300, 155});
  REQUIRE(direct == Approx(40 - 12.5).margin(5));
  // From the other room the path goes through the door: longer than the straight line.
  const double through = nav.path_length(0, {50, 155});
  const double straight = norm(Vec2{345, 155} - Vec2{50, 155});
  REQUIRE(through > straight);
  REQUIRE(std::isfinite(through));
  // With the door closed by the blinker, the target is unreachable from the first room.
  auto closed = two_rooms(true);
  World wc(closed, 1);
  NavigatorController blocked(wc, 10, sim.sensors());
  REQUIRE(std::isinf(blocked.path_length(0, {50, 155})));
  REQUIRE(std::isfinite(blocked.path_length(0, {300, 155})));
}

TEST_CASE("the navigator reaches a target in the other room", "[sims][navigator]") {
  auto g = two_rooms(false);
  auto o = sinar_ch4();
  SinarSim sim(g, o, 3);
  NavigatorController nav(sim.world(), sim.body_radius(), sim.sensors());
  nav.reset(4);
  RolloutOptions ro;
  ro.steps = 6000;
  ro.stop = [](const RobotSim& s, const Observation&) { return s.world().visible_targets() == 0; };
  const Recording rec = run_rollout(sim, nav, ro);
  REQUIRE(rec.captures() == 1);
  REQUIRE(rec.size() < 6000);
  // About 400 d.u. of path at 0.28 d.u. per step.
  REQUIRE(rec.size() > 1000);
  REQUIRE(rec.collisions() <= 3);
}

TEST_CASE("a shared cache changes no trajectory", "[sims][navigator]") {
  auto g = std::make_shared<const WorldGeometry>(load_world("S5"));
  const auto run = [&](std::shared_ptr<NavigationCache> cache) {
    SinarSim sim(g, sinar_ch4(), 9);
    NavigatorController nav(sim.world(), sim.body_radius(), sim.sensors(), NavigatorOptions{}, cache);
    nav.reset(10);
    RolloutOptions ro;
    ro.steps = 8000;
    return run_rollout(sim, nav, ro).pose();
  };
  auto shared = std::make_shared<NavigationCache>(g, sinar_ch4().radius, NavigatorOptions{});
  const auto a = run(nullptr);
  const auto b = run(shared);
  const auto c = run(shared);  // fields already built by the previous run
  REQUIRE(a == b);
  REQUIRE(a == c);
}

}  // namespace rcnav_test_sims_navigator
