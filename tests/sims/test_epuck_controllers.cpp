// e-puck controllers: the waypoint follower (E1, E2), the switching wall follower (E3), the
// route supervisor over Braitenberg attractors (E4, E5) and the Appendix A motor primitives.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>

#include "rcnav/kernels/error.hpp"
#include "rcnav/sims/epuck/braitenberg.hpp"
#include "rcnav/sims/epuck/primitives.hpp"
#include "rcnav/sims/epuck/route_supervisor.hpp"
#include "rcnav/sims/epuck/sim.hpp"
#include "rcnav/sims/epuck/wall_follower.hpp"
#include "rcnav/sims/epuck/waypoint.hpp"
#include "rcnav/sims/epuck/worlds.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_sims_epuck_controllers {

using namespace rcnav::sims;
using namespace rcnav::sims::epuck;

namespace {

EpuckWorld world(const char* name) {
  setenv("RCNAV_WORLDS_DIR", RCNAV_SOURCE_DIR "/sims/worlds", 1);
  return load_epuck_world(name);
}

EpuckOptions options(Variant v, Dynamics dyn, bool noisy) {
  EpuckOptions o;
  o.model = epuck_model(v);
  o.dynamics = dyn;
  o.slip_noise = noisy ? 0.03 : 0.0;
  o.sensor_noise = noisy;
  return o;
}

}  // namespace

TEST_CASE("the waypoint follower runs E1 and turns back at the middle half of the time", "[epuck][controllers]") {
  const EpuckWorld w = world("E1");
  EpuckSim sim(w.geometry, options(Variant::Epuck1, Dynamics::Kinematic, true), 3);
  WaypointFollower c(sim.options().model, w.nav.paths);
  c.reset(5);
  int last_target = 0, before = 0, at_mid = 0, turned_back = 0;
  double fast = 0, slow = 0;
  int n_fast = 0, n_slow = 0;
  for (int t = 0; t < 200000; ++t) {
    const Observation& obs = sim.sense();
    const Action a = c.act(obs);
    if (c.target_label() != last_target) {
      // Each new target is a neighbour of the waypoint just reached.
      if (c.previous_label() != 0) {
        const PathNode& reached = w.nav.paths.nodes[static_cast<std::size_t>(w.nav.paths.index(c.previous_label()))];
        const int target = w.nav.paths.index(c.target_label());
        CHECK(std::find(reached.next.begin(), reached.next.end(), target) != reached.next.end());
      }
      if (c.previous_label() == 5) {
        ++at_mid;
        turned_back += c.target_label() == before;
      }
      before = c.previous_label();
      last_target = c.target_label();
    }
    sim.step(a, false);
    // Speed near the middle (3 cm/s) and into the corners (0.63 cm/s), as commanded.
    const double v = a.speed / sim.options().model.control_dt;
    if (c.target_label() == 6 && c.previous_label() == 5) fast += v, ++n_fast;
    if (c.target_label() == 7 && c.previous_label() == 6) slow += v, ++n_slow;
  }
  CHECK(sim.collisions() == 0);
  REQUIRE(at_mid >= 30);
  // Binomial(at_mid, 1/2): within 4 standard deviations.
  CHECK(std::fabs(turned_back - 0.5 * at_mid) < 4 * std::sqrt(0.25 * at_mid));
  CHECK(fast / n_fast == Approx(3.0).epsilon(0.15));
  CHECK(slow / n_slow == Approx(0.63).epsilon(0.25));
}

TEST_CASE("the waypoint follower visits all 30 points of E2 on ODE physics", "[epuck][controllers]") {
  const EpuckWorld w = world("E2");
  EpuckSim sim(w.geometry, options(Variant::Epuck2, Dynamics::Physics, true), 4);
  WaypointFollower c(sim.options().model, w.nav.paths);
  c.reset(8);
  std::set<int> locations, rooms;
  for (int t = 0; t < 80000 && locations.size() < 30; ++t) {  // about 9 laps of the ring
    sim.step(c.act(sim.sense()), false);
    locations.insert(w.geometry->location_at(sim.true_pose().position()));
    rooms.insert(w.geometry->room_at(sim.true_pose().position()));
  }
  CHECK(locations.size() == 30);
  CHECK(rooms == std::set<int>{1, 2, 3, 4});
  CHECK(sim.collisions() == 0);
}

TEST_CASE("the wall follower keeps a wall in range and switches sides at rate tau", "[epuck][controllers]") {
  const EpuckWorld w = world("E3");
  for (double tau : {0.0, 0.03}) {
    EpuckSim sim(w.geometry, options(Variant::Real, Dynamics::Physics, true), 6);
    WallFollowerOptions wo;
    wo.tau = tau;
    WallFollower c(sim.options().model, wo);
    c.reset(2);
    const int steps = 12000;  // 40 minutes
    int wall_seen = 0;
    std::set<int> rooms;
    for (int t = 0; t < steps; ++t) {
      const Observation& obs = sim.sense();
      bool any = false;
      for (double d : obs.distance) any = any || d < 1.0;
      wall_seen += any;
      sim.step(c.act(obs), false);
      rooms.insert(w.geometry->room_at(sim.true_pose().position()));
    }
    INFO("tau " << tau);
    CHECK(wall_seen > 0.95 * steps);
    CHECK(sim.collisions() < 0.1 * steps);
    const double p = 1 - std::pow(1 - tau, 0.2);
    CHECK(std::fabs(c.switches() - p * steps) <= 4 * std::sqrt(p * steps) + 1e-9);
    if (tau > 0) CHECK(rooms == std::set<int>{1, 2, 3, 4});
  }
}

TEST_CASE("the route supervisor reaches the goal room on every route of E4 and E5", "[epuck][controllers]") {
  for (const char* name : {"E4", "E5"}) {
    const EpuckWorld w = world(name);
    for (int from : w.nav.goal_rooms)
      for (int to : w.nav.goal_rooms) {
        if (from == to) continue;
        EpuckSim sim(w.geometry, options(Variant::Epuck3, Dynamics::Physics, false), 1, w.nav.start(from)->pose);
        RouteOptions ro;
        ro.goal = to;
        RouteSupervisor sup(sim.options().model, w.geometry, w.nav, ro);
        sup.reset(1);
        std::vector<int> visited{from};
        bool reached = false;
        for (int t = 0; t < 15000 && !reached; ++t) {
          sim.step(sup.act(sim.sense()), false);
          const int room = w.geometry->room_at(sim.true_pose().position());
          if (room > 0 && room != visited.back()) visited.push_back(room);
          reached = room == to;
        }
        INFO(name << " route " << from << " -> " << to);
        CHECK(reached);
        // The supervisor's labels: current room, and the room visited before it.
        sup.act(sim.sense());
        CHECK(sup.current_room() == to);
        CHECK(sup.previous_room() == visited[visited.size() - 2]);
        // Consecutive rooms are joined by doors.
        for (std::size_t i = 0; i + 1 < visited.size(); ++i) CHECK(w.nav.door(visited[i], visited[i + 1]) != nullptr);
      }
  }
}

TEST_CASE("goal changes and kidnapping: back to room 1 from room 2 (Fig. 5.8(c))", "[epuck][controllers]") {
  const EpuckWorld w = world("E4");
  EpuckSim sim(w.geometry, options(Variant::Epuck3, Dynamics::Physics, true), 2, w.nav.start(1)->pose);
  int reported = 0;
  RouteOptions ro;
  ro.goal_sink = [&](int g) { reported = g; };
  RouteSupervisor sup(sim.options().model, w.geometry, w.nav, ro);
  sup.reset(4);
  sim.set_behaviour(3);  // goal: room 3
  int t = 0;
  for (; t < 15000 && sup.current_room() != 3; ++t) sim.step(sup.act(sim.sense()), false);
  REQUIRE(sup.current_room() == 3);
  sim.set_behaviour(1);  // the goal changes back to room 1 ...
  for (int k = 0; k < 20; ++k) sim.step(sup.act(sim.sense()), false);
  CHECK(sup.goal() == 1);
  sim.teleport(w.nav.start(2)->pose);  // ... and the robot is kidnapped to room 2
  for (t = 0; t < 15000 && w.geometry->room_at(sim.true_pose().position()) != 1; ++t) sim.step(sup.act(sim.sense()), false);
  CHECK(w.geometry->room_at(sim.true_pose().position()) == 1);
  CHECK(reported == 0);  // goals came from the behaviour input, none was drawn
}

TEST_CASE("with next_goal_on_arrival the supervisor keeps going from goal to goal", "[epuck][controllers]") {
  const EpuckWorld w = world("E5");
  EpuckSim sim(w.geometry, options(Variant::Epuck3, Dynamics::Kinematic, true), 3, w.nav.start(1)->pose);
  RouteOptions ro;
  ro.goal = 9;
  ro.next_goal_on_arrival = true;
  std::vector<int> goals;
  ro.goal_sink = [&](int g) {
    goals.push_back(g);
    sim.set_behaviour(g);
  };
  RouteSupervisor sup(sim.options().model, w.geometry, w.nav, ro);
  sup.reset(9);
  for (int t = 0; t < 30000; ++t) sim.step(sup.act(sim.sense()), false);
  CHECK(sup.arrivals() >= 4);
  for (std::size_t i = 0; i < goals.size(); ++i) {
    CHECK((goals[i] == 1 || goals[i] == 3 || goals[i] == 7 || goals[i] == 9));
    if (i > 0) CHECK(goals[i] != goals[i - 1]);
  }
}

TEST_CASE("Braitenberg attractors are affine in the readings and mirror images", "[epuck][controllers]") {
  const EpuckModel m = epuck_model(Variant::Epuck3);
  const Braitenberg left = left_attractor(m), right = right_attractor(m);
  std::vector<double> d(8, 1.0);
  // Nothing seen: the biases, curving left (Left) and right (Right) by the same amount.
  WheelSpeeds wl = braitenberg_wheels(left, d), wr = braitenberg_wheels(right, d);
  CHECK(wl.left == Approx(left.bias_left));
  CHECK(wl.left < wl.right);
  CHECK(wr.left == Approx(wl.right));
  CHECK(wr.right == Approx(wl.left));
  // A wall close on the left pushes the Left attractor to the right more than a wall on the
  // right pushes it to the left.
  std::vector<double> on_left(8, 1.0), on_right(8, 1.0);
  on_left[5] = on_left[6] = 0.1;   // +90, +45 degrees
  on_right[2] = on_right[1] = 0.1;  // -90, -45 degrees
  const WheelSpeeds a = braitenberg_wheels(left, on_left), b = braitenberg_wheels(left, on_right);
  CHECK((a.left - a.right) - (wl.left - wl.right) > (wl.left - wl.right) - (b.left - b.right));
  // Affine: the response to the sum of two proximity patterns is the sum of the responses.
  std::vector<double> both(8, 1.0);
  for (int i = 0; i < 8; ++i) both[i] = on_left[i] + on_right[i] - 1.0;
  const WheelSpeeds c = braitenberg_wheels(left, both);
  CHECK(c.left == Approx(a.left + b.left - wl.left));
  Braitenberg bad = left;
  bad.to_left.pop_back();
  CHECK_THROWS_AS(BraitenbergController(m, bad), rcnav::InvalidArgument);
}

TEST_CASE("the motor primitives of Appendix A move as their wheel speeds say", "[epuck][controllers]") {
  const EpuckWorld w = world("appA_arena");
  const EpuckModel m = epuck_model(Variant::TurretA);
  const double duration = 11 * m.control_dt;  // 704 ms
  for (Primitive p : {Primitive::Forward, Primitive::Left, Primitive::Right}) {
    EpuckSim sim(w.geometry, options(Variant::TurretA, Dynamics::Physics, false), 1, {50, 100, deg2rad(-90)});
    PrimitiveController c(m, [&](const Observation&, std::int64_t) { return p; });
    c.reset(0);
    for (int k = 0; k < 11; ++k) sim.step(c.act(sim.sense()), false);
    const WheelSpeeds ws = primitive_wheels(p);
    const Pose ideal = integrate_arc({50, 100, deg2rad(-90)}, wheel_cm_per_s(m, ws.left), wheel_cm_per_s(m, ws.right), m.axle_length, duration);
    INFO(primitive_name(p));
    CHECK(std::hypot(sim.true_pose().x - ideal.x, sim.true_pose().y - ideal.y) < 0.1);
    CHECK(wrap_angle(sim.true_pose().heading - ideal.heading) == Approx(0).margin(0.01));
    CHECK(c.decisions() == 1);
  }
  // Forward covers 500 steps/s * 0.704 s: 4.42 cm with 2 cm wheels; left turns by 23.9 degrees.
  CHECK(wheel_cm_per_s(m, 500) * duration == Approx(4.423).epsilon(1e-3));
  CHECK(rad2deg(wheel_cm_per_s(m, 250) / m.axle_length * duration) == Approx(23.9).epsilon(2e-3));
  // Slip makes repeated primitives differ (Fig. A.4).
  std::set<double> ends;
  for (int seed = 0; seed < 5; ++seed) {
    EpuckSim sim(w.geometry, options(Variant::TurretA, Dynamics::Physics, true), 10 + seed, {50, 100, deg2rad(-90)});
    for (int k = 0; k < 11; ++k) sim.step_wheels(primitive_wheels(Primitive::Left));
    ends.insert(sim.true_pose().x);
  }
  CHECK(ends.size() == 5);
  CHECK(primitive_from_code(-1) == Primitive::Left);
  CHECK(primitive_from_code(0) == Primitive::Forward);
  CHECK(primitive_from_code(1) == Primitive::Right);
  CHECK_THROWS_AS(primitive_from_code(2), rcnav::InvalidArgument);
  for (int a : {-1, 0, 1}) CHECK(primitive_code(primitive_from_code(a)) == a);
}

TEST_CASE("start poses of the arena are drawn in the start box heading south", "[epuck][controllers]") {
  const EpuckWorld w = world("appA_arena");
  rcnav::Rng rng(1);
  const Box box = w.map().find_region("start")->shape.bounds();
  double lo = 1e9, hi = -1e9;
  for (int k = 0; k < 500; ++k) {
    const Pose p = sample_start(w.map(), "start", -90, 1.2, rng);
    CHECK(box.contains(p.position()));
    lo = std::min(lo, rad2deg(p.heading));
    hi = std::max(hi, rad2deg(p.heading));
  }
  CHECK(lo >= -90.0);
  CHECK(hi <= -88.8);
  CHECK(hi - lo > 1.0);
  CHECK_THROWS_AS(sample_start(w.map(), "nowhere", -90, 1.2, rng), rcnav::InvalidArgument);
}

}  // namespace rcnav_test_sims_epuck_controllers
