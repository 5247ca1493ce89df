// The e-puck worlds E1-E5 and the Appendix A arena: the facts the thesis states, their
// navigation data, and clear errors for malformed files.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <set>
#include <utility>

#include "rcnav/kernels/error.hpp"
#include "rcnav/sims/epuck/route_supervisor.hpp"
#include "rcnav/sims/epuck/sim.hpp"
#include "rcnav/sims/epuck/worlds.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_sims_epuck_worlds {

using namespace rcnav::sims;
using namespace rcnav::sims::epuck;
using Catch::Contains;

namespace {

EpuckWorld world(const char* name) {
  setenv("RCNAV_WORLDS_DIR", RCNAV_SOURCE_DIR "/sims/worlds", 1);
  return load_epuck_world(name);
}

// Every waypoint and start pose leaves room for the robot.
void check_room_for(const EpuckWorld& w, Variant v) {
  EpuckOptions o;
  o.model = epuck_model(v);
  o.dynamics = Dynamics::Kinematic;
  for (const auto& n : w.nav.paths.nodes) CHECK_NOTHROW(EpuckSim(w.geometry, o, 1, {n.at.x, n.at.y, 0}));
  for (const auto& s : w.nav.starts) CHECK_NOTHROW(EpuckSim(w.geometry, o, 1, s.pose));
  CHECK_NOTHROW(EpuckSim(w.geometry, o, 1));
}

}  // namespace

TEST_CASE("E1: a corridor with a decision point in the middle and four events", "[epuck][worlds]") {
  const EpuckWorld w = world("E1");
  CHECK(w.map().unit == LengthUnit::Centimetre);
  CHECK(w.map().events.size() == 4);
  const PathGraph& g = w.nav.paths;
  REQUIRE(g.nodes.size() == 9);
  int reverse = 0;
  for (const auto& n : g.nodes) reverse += n.reverse;
  CHECK(reverse == 1);
  const PathNode& mid = g.nodes[static_cast<std::size_t>(g.index(5))];
  CHECK(mid.reverse);
  CHECK(mid.at.x == w.map().width / 2);  // the decision point is in the middle
  // Events 2 and 3 are mirror images about the middle.
  const Box e2 = w.map().events[1].shape.bounds(), e3 = w.map().events[2].shape.bounds();
  CHECK(e2.lo.x - mid.at.x == mid.at.x - e3.hi.x);
  check_room_for(w, Variant::Epuck1);
  // What the 5 cm sensors see (noise off): along the base both walls are in range, and the
  // inner wall's bump marks the middle, on the left heading east (ps5, +90 degrees).
  EpuckOptions o;
  o.model = epuck_model(Variant::Epuck1);
  o.model.ir.noise_std = o.model.ir.noise_rel = 0.0;
  o.dynamics = Dynamics::Kinematic;
  const PathNode& before = g.nodes[static_cast<std::size_t>(g.index(4))];
  EpuckSim at_base(w.geometry, o, 1, {(before.at.x + mid.at.x) / 2, mid.at.y, 0});
  const auto base = at_base.sense().distance;
  CHECK(base[2] < 1.0);  // ps2, -90 degrees: the outer wall
  CHECK(base[5] < 1.0);  // ps5, +90 degrees: the inner wall
  const double inner_wall = base[5];
  EpuckSim at_mid(w.geometry, o, 1, {mid.at.x, mid.at.y, 0});
  CHECK(at_mid.sense().distance[5] < inner_wall - 0.1);
}

TEST_CASE("E2: four rooms and 30 labelled points joined by paths", "[epuck][worlds]") {
  const EpuckWorld w = world("E2");
  CHECK(w.map().rooms.size() == 4);
  CHECK(w.map().locations.size() == 30);
  const PathGraph& g = w.nav.paths;
  CHECK(g.nodes.size() == 30);
  // Every point can be reached from every other (the robot visits the whole world).
  std::set<int> seen{0};
  std::vector<int> stack{0};
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    for (int j : g.nodes[static_cast<std::size_t>(i)].next)
      if (seen.insert(j).second) stack.push_back(j);
  }
  CHECK(seen.size() == 30);
  // One way round: no path is usable both ways, and every point offers one or two ways on.
  for (const auto& n : g.nodes) {
    CHECK((n.next.size() == 1 || n.next.size() == 2));
    for (int j : n.next) {
      const auto& back = g.nodes[static_cast<std::size_t>(j)].next;
      CHECK(std::find(back.begin(), back.end(), g.index(n.label)) == back.end());
    }
  }
  // Room 3 holds a branching point (a loop the robot may stay in).
  bool branch_in_3 = false;
  for (const auto& n : g.nodes) branch_in_3 = branch_in_3 || (w.geometry->room_at(n.at) == 3 && n.next.size() == 2);
  CHECK(branch_in_3);
  // No two rooms have the same size (equal rooms look alike to a robot going round the ring).
  std::set<std::pair<double, double>> sizes;
  for (const auto& r : w.map().rooms) {
    const Box b = r.shape.bounds();
    const double a = b.hi.x - b.lo.x, c = b.hi.y - b.lo.y;
    sizes.insert({std::min(a, c), std::max(a, c)});
  }
  CHECK(sizes.size() == 4);
  check_room_for(w, Variant::Epuck2);
}

TEST_CASE("E3: 120 x 90 cm, three rooms and a corridor, 34 locations", "[epuck][worlds]") {
  const EpuckWorld w = world("E3");
  CHECK(w.map().width == 120);
  CHECK(w.map().height == 90);
  CHECK(w.map().rooms.size() == 4);
  CHECK(w.map().locations.size() == 34);
  // Rooms 1 and 3 at the two ends, room 2 between them.
  const auto cx = [&](int label) {
    for (const auto& r : w.map().rooms)
      if (r.label == label) return 0.5 * (r.shape.bounds().lo.x + r.shape.bounds().hi.x);
    return -1.0;
  };
  CHECK(cx(1) < cx(2));
  CHECK(cx(2) < cx(3));
  CHECK(w.nav.doors.size() == 3);
  check_room_for(w, Variant::Real);
}

TEST_CASE("E4 and E5: rooms, doors and routes", "[epuck][worlds]") {
  const EpuckWorld e4 = world("E4");
  CHECK(e4.map().width == 165);
  CHECK(e4.map().height == 150);
  CHECK(e4.map().rooms.size() == 4);  // 3 goal rooms + the corridor
  CHECK(e4.nav.goal_rooms == std::vector<int>{1, 2, 3});
  CHECK(plan_route(e4.nav, 1, 3) == std::vector<int>{1, 4, 3});
  check_room_for(e4, Variant::Epuck3);

  const EpuckWorld e5 = world("E5");
  CHECK(e5.map().width == 300);
  CHECK(e5.map().height == 300);
  CHECK(e5.map().rooms.size() == 9);
  CHECK(e5.nav.doors.size() == 10);
  CHECK(e5.nav.door(4, 7) == nullptr);
  CHECK(e5.nav.door(5, 6) == nullptr);
  CHECK(e5.nav.goal_rooms == std::vector<int>{1, 3, 7, 9});
  // The routes of Fig. 5.9, and every goal pair connected by a shortest route.
  CHECK(plan_route(e5.nav, 1, 7) == std::vector<int>{1, 2, 5, 8, 7});
  CHECK(plan_route(e5.nav, 7, 1) == std::vector<int>{7, 8, 5, 4, 1});
  CHECK(plan_route(e5.nav, 3, 9) == std::vector<int>{3, 6, 9});
  for (int a : e5.nav.goal_rooms)
    for (int b : e5.nav.goal_rooms)
      if (a != b) {
        const auto r = plan_route(e5.nav, a, b);
        NavSpec bare = e5.nav;
        bare.routes.clear();  // breadth-first search alone
        CHECK(r.size() == plan_route(bare, a, b).size());
      }
  // Without the listed routes, ties go to the smallest room numbers.
  NavSpec bare = e5.nav;
  bare.routes.clear();
  CHECK(plan_route(bare, 7, 1) == std::vector<int>{7, 8, 5, 2, 1});
  CHECK(plan_route(bare, 5, 5) == std::vector<int>{5});
  check_room_for(e5, Variant::Epuck3);
}

TEST_CASE("attractor choice follows the clockwise order of a room's doors", "[epuck][worlds]") {
  const EpuckWorld e5 = world("E5");
  // Room 2 (doors west to 1, east to 3, south to 5), entered from room 1 (west door):
  // clockwise from west comes north, then east: the Left attractor leaves by the door to 3,
  // the Right one (counter-clockwise: south) by the door to 5.
  const Vec2 west = e5.nav.door(1, 2)->at;
  CHECK(attractor_for(e5.map(), e5.nav, 2, west, 3) == Attractor::Left);
  CHECK(attractor_for(e5.map(), e5.nav, 2, west, 5) == Attractor::Right);
  // Room 5 entered from the north (room 2): clockwise east (no door), south (8): Left;
  // counter-clockwise west (4): Right.
  const Vec2 north = e5.nav.door(2, 5)->at;
  CHECK(attractor_for(e5.map(), e5.nav, 5, north, 8) == Attractor::Left);
  CHECK(attractor_for(e5.map(), e5.nav, 5, north, 4) == Attractor::Right);
  CHECK_THROWS_AS(attractor_for(e5.map(), e5.nav, 5, north, 6), rcnav::InvalidArgument);
}

TEST_CASE("Appendix A arena: an obstacle between the start box and the goal", "[epuck][worlds]") {
  const EpuckWorld w = world("appA_arena");
  for (const char* r : {"start", "goal", "left", "right"}) CHECK(w.map().find_region(r) != nullptr);
  const Vec2 s = [&] { const Box b = w.map().find_region("start")->shape.bounds(); return 0.5 * (b.lo + b.hi); }();
  const Vec2 g = [&] { const Box b = w.map().find_region("goal")->shape.bounds(); return 0.5 * (b.lo + b.hi); }();
  CHECK(s.y > g.y);  // start in the upper part
  World world_state(w.geometry, 1);
  CHECK(world_state.blocked(s, g, 0.1));  // the straight way is blocked
  CHECK(w.map().find_region("left")->shape.bounds().hi.x < w.map().find_region("right")->shape.bounds().lo.x);
  check_room_for(w, Variant::TurretA);
}

TEST_CASE("malformed navigation files give clear errors", "[epuck][worlds]") {
  const EpuckWorld e5 = world("E5");
  const MapSpec& m = e5.map();
  CHECK_THROWS_WITH(parse_nav("[paths]\nedges = [[1, 2]]\n", m, "bad.toml"), Contains("bad.toml:2") && Contains("[[location]]"));
  CHECK_THROWS_WITH(parse_nav("colour = 3\n", m, "bad.toml"), Contains("unknown key 'colour'"));
  CHECK_THROWS_WITH(parse_nav("[[door]]\nrooms = [1, 12]\nat = [0, 0]\n", m, "bad.toml"), Contains("room 12"));
  CHECK_THROWS_WITH(parse_nav("[[door]]\nrooms = [1, 2]\nat = [0, 0]\n[[route]]\nrooms = [1, 2, 9]\n", m, "bad.toml"),
                    Contains("no [[door]] joins rooms 2 and 9"));
  CHECK_THROWS_WITH(parse_nav("[[start]]\nroom = 1\nat = [250, 250]\n", m, "bad.toml"), Contains("outside room 1"));
  CHECK_THROWS_WITH(parse_nav("[[door]]\nrooms = [1, 2]\n", m, "bad.toml"), Contains("missing key 'at'"));
  CHECK_THROWS_WITH(parse_nav("goal_rooms = [1,\n", m, "bad.toml"), Contains("malformed TOML"));
  const EpuckWorld e1 = world("E1");
  CHECK_THROWS_WITH(parse_nav("[paths]\noneway = [[1, 2]]\n", e1.map(), "bad.toml"), Contains("label 2 has no way out"));
  CHECK_THROWS_WITH(parse_nav("[paths]\nedges = [[1, 2]]\nspeed = [[1, -1]]\n", e1.map(), "bad.toml"), Contains("must be > 0"));
  CHECK_THROWS_AS(load_nav("/nonexistent/E9.nav.toml", m), rcnav::IoError);
}

TEST_CASE("the e-puck rejects worlds it cannot simulate", "[epuck][worlds]") {
  EpuckOptions o;
  const auto du = std::make_shared<const WorldGeometry>(parse_map("[map]\nname = \"d\"\nsize = [100, 100]\n[[wall]]\nrect = [0, 0, 100, 100]\n[start]\nat = [50, 50]\n"));
  CHECK_THROWS_WITH(EpuckSim(du, o, 1), Contains("centimetres"));
  const auto blink = std::make_shared<const WorldGeometry>(parse_map(
      "[map]\nname = \"b\"\nunit = \"cm\"\nsize = [100, 100]\n[[wall]]\nrect = [0, 0, 100, 100]\n[start]\nat = [50, 50]\n"
      "[[blinker]]\nrect = [10, 10, 20, 20]\n"));
  CHECK_THROWS_WITH(EpuckSim(blink, o, 1), Contains("Kinematic"));
  o.dynamics = Dynamics::Kinematic;
  CHECK_NOTHROW(EpuckSim(blink, o, 1));
  o.sensing = Sensing::OdeRays;
  CHECK_THROWS_WITH(EpuckSim(blink, o, 1), Contains("sensing"));
  o = EpuckOptions{};
  o.slip_noise = -0.1;
  CHECK_THROWS_WITH(EpuckSim(blink, o, 1), Contains("slip_noise"));
  o = EpuckOptions{};
  o.physics.physics_dt = 0;
  CHECK_THROWS_WITH(o.validate(), Contains("physics_dt"));
  const EpuckWorld e5 = world("E5");
  CHECK_THROWS_WITH(EpuckSim(e5.geometry, EpuckOptions{}, 1, {1, 1, 0}), Contains("overlaps"));
}

}  // namespace rcnav_test_sims_epuck_worlds
