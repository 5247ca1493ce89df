// e-puck motion on ODE physics and in kinematic mode: straight lines, turns in place and arcs
// at the expected rates, stochastic slip, walls that are never crossed.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>

#include "rcnav/kernels/error.hpp"
#include "rcnav/sims/epuck/sim.hpp"
#include "rcnav/sims/map.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_sims_epuck_motion {

using namespace rcnav::sims;
using namespace rcnav::sims::epuck;

namespace {

std::shared_ptr<const WorldGeometry> arena() {
  return std::make_shared<const WorldGeometry>(parse_map(R"(
[map]
name = "arena"
unit = "cm"
size = [200, 200]
[start]
at = [100, 100]
[[wall]]
rect = [0, 0, 200, 200]
[[wall]]
rect = [140, 20, 160, 60]
)",
                                                         "arena"));
}

EpuckOptions options(Variant v, Dynamics dyn, double slip = 0.0) {
  EpuckOptions o;
  o.model = epuck_model(v);
  o.dynamics = dyn;
  o.slip_noise = slip;
  o.sensor_noise = false;
  return o;
}

Pose drive(EpuckSim& sim, WheelSpeeds w, double seconds) {
  const int n = static_cast<int>(std::lround(seconds / sim.options().model.control_dt));
  for (int k = 0; k < n; ++k) sim.step_wheels(w);
  return sim.true_pose();
}

}  // namespace

TEST_CASE("equal wheel speeds drive straight at r * omega", "[epuck][motion]") {
  const auto geo = arena();
  for (Dynamics dyn : {Dynamics::Physics, Dynamics::Kinematic}) {
    EpuckSim sim(geo, options(Variant::Epuck2, dyn), 1, {40, 100, 0});
    const double t = 0.032 * 250;  // 8 s
    const Pose p = drive(sim, {300, 300}, t);
    const double expected = wheel_cm_per_s(sim.options().model, 300) * t;
    // Without slip noise the ODE robot tracks the ideal within 0.5 % (its tyres do not
    // slip at this acceleration); the kinematic robot exactly.
    CHECK(p.x - 40 == Approx(expected).epsilon(dyn == Dynamics::Physics ? 5e-3 : 1e-12));
    CHECK(std::fabs(p.y - 100) < 0.01);
    CHECK(std::fabs(p.heading) < deg2rad(0.1));
    CHECK(sim.collisions() == 0);
  }
}

TEST_CASE("opposite wheel speeds turn in place at 2 v / axle", "[epuck][motion]") {
  const auto geo = arena();
  for (Dynamics dyn : {Dynamics::Physics, Dynamics::Kinematic}) {
    EpuckSim sim(geo, options(Variant::Epuck3, dyn), 1, {100, 100, 0});
    const EpuckModel& m = sim.options().model;
    const double t = 0.032 * 60;
    const Pose p = drive(sim, {-200, 200}, t);
    const double rate = 2 * wheel_cm_per_s(m, 200) / m.axle_length;
    CHECK(p.heading == Approx(wrap_angle(rate * t)).margin(dyn == Dynamics::Physics ? 0.005 : 1e-9));
    CHECK(std::hypot(p.x - 100, p.y - 100) < 0.05);
  }
}

TEST_CASE("a speed pair follows the differential-drive arc", "[epuck][motion]") {
  const auto geo = arena();
  for (Dynamics dyn : {Dynamics::Physics, Dynamics::Kinematic}) {
    const Pose start{60, 80, 0.5};
    EpuckSim sim(geo, options(Variant::Epuck4, dyn), 1, start);
    const EpuckModel& m = sim.options().model;
    const WheelSpeeds w{150, 300};
    const double t = m.control_dt * 60;
    const Pose p = drive(sim, w, t);
    const Pose ideal = integrate_arc(start, wheel_cm_per_s(m, w.left), wheel_cm_per_s(m, w.right), m.axle_length, t);
    CHECK(std::hypot(p.x - ideal.x, p.y - ideal.y) < (dyn == Dynamics::Physics ? 0.1 : 1e-9));
    CHECK(wrap_angle(p.heading - ideal.heading) == Approx(0).margin(dyn == Dynamics::Physics ? 0.003 : 1e-9));
    // The Action interface moves the robot the same way.
    EpuckSim via_action(geo, options(Variant::Epuck4, dyn), 1, start);
    for (int k = 0; k < 60; ++k) via_action.step(wheels_to_action(m, w), false);
    CHECK(via_action.true_pose().x == Approx(p.x).margin(1e-9));
    CHECK(via_action.last_applied().turn_deg == Approx(wheels_to_action(m, w).turn_deg));
  }
}

TEST_CASE("slip noise makes each run different around the ideal path", "[epuck][motion]") {
  const auto geo = arena();
  const int runs = 12;
  double sum = 0, sum2 = 0;
  for (int r = 0; r < runs; ++r) {
    EpuckSim sim(geo, options(Variant::Epuck2, Dynamics::Physics, 0.05), 100 + r, {40, 100, 0});
    const Pose p = drive(sim, {300, 300}, 0.032 * 100);
    sum += p.x;
    sum2 += p.x * p.x;
    CHECK(sim.applied_wheels().left != 300.0);  // the applied speed carries the noise
  }
  const double mean = sum / runs, sd = std::sqrt(sum2 / runs - mean * mean);
  const double ideal = 40 + wheel_cm_per_s(epuck_model(Variant::Epuck2), 300) * 3.2;
  // Independent 5 % draws on each of 100 steps: the distance's std is about 0.05 * 12 cm / 10.
  CHECK(mean == Approx(ideal).epsilon(0.01));
  CHECK(sd > 0.01);
  CHECK(sd < 0.3);
  // Same seed, same run.
  EpuckSim a(geo, options(Variant::Epuck2, Dynamics::Physics, 0.05), 5, {40, 100, 0});
  EpuckSim b(geo, options(Variant::Epuck2, Dynamics::Physics, 0.05), 5, {40, 100, 0});
  CHECK(drive(a, {300, 250}, 1.0).x == drive(b, {300, 250}, 1.0).x);
}

TEST_CASE("the robot never passes through a wall at full speed", "[epuck][motion]") {
  const auto geo = arena();
  for (Dynamics dyn : {Dynamics::Physics, Dynamics::Kinematic}) {
    for (double heading_deg : {0.0, 20.0, 45.0, 80.0, 135.0, -100.0}) {
      EpuckSim sim(geo, options(Variant::Epuck4, dyn), 1, {100, 100, deg2rad(heading_deg)});
      const double r = sim.body_radius();
      const double slack = dyn == Dynamics::Physics ? 0.5 : 0.0;  // ODE corrects contact penetration over a few steps
      bool inside = true;
      for (int k = 0; k < 400; ++k) {
        // Full speed with a slight curve, so the robot slides along walls and into corners.
        sim.step_wheels({1000, 980});
        const Pose p = sim.true_pose();
        inside = inside && p.x > r - slack && p.x < 200 - r + slack && p.y > r - slack && p.y < 200 - r + slack;
        // Never closer to the block [140, 160] x [20, 60] than its radius.
        const double dx = std::max({140 - p.x, 0.0, p.x - 160}), dy = std::max({20 - p.y, 0.0, p.y - 60});
        inside = inside && std::hypot(dx, dy) > r - slack;
      }
      INFO("heading " << heading_deg << " physics " << (dyn == Dynamics::Physics));
      CHECK(inside);
      CHECK(sim.collisions() > 0);
    }
  }
}

TEST_CASE("collisions are reported in the step outcome and the observation", "[epuck][motion]") {
  const auto geo = arena();
  for (Dynamics dyn : {Dynamics::Physics, Dynamics::Kinematic}) {
    EpuckSim sim(geo, options(Variant::Epuck2, dyn), 1, {190, 100, 0});  // 6.5 cm from the wall x = 200
    bool hit = false;
    for (int k = 0; k < 100 && !hit; ++k) hit = sim.step_wheels({500, 500}).collided;
    CHECK(hit);
    CHECK(sim.sense().collided);
    sim.step_wheels({-500, -500});
    sim.step_wheels({-500, -500});
    CHECK_FALSE(sim.sense().collided);
  }
}

TEST_CASE("holding, teleporting and resetting", "[epuck][motion]") {
  const auto geo = arena();
  EpuckSim sim(geo, options(Variant::Epuck2, Dynamics::Physics), 1, {50, 50, 0});
  sim.step({0.0, 1.0}, true);  // held: the command is ignored
  CHECK(sim.true_pose().x == Approx(50).margin(1e-6));
  CHECK(sim.last_applied().speed == 0.0);
  sim.teleport({120, 150, 1.0});
  CHECK(sim.true_pose().x == 120);
  CHECK(sim.true_pose().heading == 1.0);
  sim.step_wheels({200, 200});
  CHECK(sim.true_pose().x > 120);  // moves from the new pose, at rest
  CHECK_THROWS_AS(sim.teleport({2, 50, 0}), rcnav::InvalidArgument);     // overlaps the wall
  CHECK_THROWS_AS(sim.teleport({150, 62, 0}), rcnav::InvalidArgument);   // on the block's edge
  CHECK_THROWS_AS(sim.teleport({250, 40, 0}), rcnav::InvalidArgument);   // outside the map
  CHECK(sim.steps() == 2);
  sim.reset(9, {60, 60, 0});
  CHECK(sim.steps() == 0);
  CHECK(sim.true_pose().x == 60);
}

}  // namespace rcnav_test_sims_epuck_motion
