// The thesis worlds and their data generators: every fact the thesis states about a world
// is checked on the shipped map, and the teachers produce the behaviour it describes.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <set>

#include "rcnav/sims/map.hpp"
#include "rcnav/sims/rollout.hpp"
#include "rcnav/sims/sinar/navigator.hpp"
#include "rcnav/sims/sinar/reactive.hpp"
#include "rcnav/sims/sinar/robot.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_sims_worlds {

using namespace rcnav::sims;
using namespace rcnav::sims::sinar;

namespace {

std::shared_ptr<const WorldGeometry> world(const char* name) { return std::make_shared<const WorldGeometry>(load_world(name)); }

// Net number of turns of the robot around the map centre.
double loops(const Recording& rec, Vec2 centre) {
  double wind = 0.0, prev = 0.0;
  for (std::size_t t = 0; t < rec.size(); ++t) {
    const Pose p = rec.pose_at(t);
    const double a = std::atan2(p.y - centre.y, p.x - centre.x);
    if (t) wind += wrap_angle(a - prev);
    prev = a;
  }
  return wind / (2 * std::numbers::pi);
}

Recording teach(const char* name, const ReactiveOptions& teacher, std::int64_t steps, std::uint64_t seed) {
  SinarSim sim(world(name), sinar1(), seed);
  ReactiveController c(sim.sensors(), teacher);
  c.reset(seed + 1);
  RolloutOptions ro;
  ro.steps = steps;
  return run_rollout(sim, c, ro);
}

Recording navigate(const char* name, std::int64_t steps, std::uint64_t seed) {
  SinarSim sim(world(name), sinar_ch4(), seed);
  NavigatorController c(sim.world(), sim.body_radius(), sim.sensors());
  c.reset(seed + 1);
  RolloutOptions ro;
  ro.steps = steps;
  return run_rollout(sim, c, ro);
}

int distinct(const std::vector<int>& v) { return static_cast<int>(std::set<int>(v.begin(), v.end()).size()); }

}  // namespace

TEST_CASE("S1: EE loops and ignores targets, TS keeps capturing them", "[sims][worlds]") {
  // Thesis: about 24 loops in 45,000 steps (22,500 EE + 22,500 TS).
  const Recording ee = teach("S1", ee_teacher(), 22500, 1);
  const Recording ts = teach("S1", ts_teacher(), 22500, 2);
  const Vec2 centre{110, 85};
  const double total = std::abs(loops(ee, centre)) + std::abs(loops(ts, centre));
  REQUIRE(total > 18);
  REQUIRE(total < 30);
  REQUIRE(ee.captures() == 0);
  REQUIRE(ts.captures() >= 15);
  REQUIRE(ee.collisions() <= 5);
  REQUIRE(ts.collisions() <= 5);
  // At least one target is always visible, and captures alternate between the two.
  int last = 0;
  for (int c : ts.capture())
    if (c) {
      REQUIRE(c != last);
      last = c;
    }
}

TEST_CASE("S2: larger than S1, targets lower-left and upper-right, the teachers generalise", "[sims][worlds]") {
  const MapSpec s1 = load_world("S1"), s2 = load_world("S2");
  REQUIRE(s2.width * s2.height > 2 * s1.width * s1.height);
  REQUIRE(s2.targets.size() == 2);
  const Vec2 a = s2.targets[0].shape.bounds().centre(), b = s2.targets[1].shape.bounds().centre();
  REQUIRE(a.x < s2.width / 4);
  REQUIRE(a.y < s2.height / 4);
  REQUIRE(b.x > 3 * s2.width / 4);
  REQUIRE(b.y > 3 * s2.height / 4);
  const Recording ee = teach("S2", ee_teacher(), 20000, 3);
  const Recording ts = teach("S2", ts_teacher(), 20000, 4);
  REQUIRE(ee.captures() == 0);
  REQUIRE(ts.captures() >= 4);
  REQUIRE(std::abs(loops(ee, {200, 150})) >= 2);  // explores: goes round
}

TEST_CASE("S3: a blinker in the middle, targets at both ends, four events", "[sims][worlds]") {
  const MapSpec m = load_world("S3");
  REQUIRE(m.blinkers.size() == 1);
  REQUIRE(m.blinkers[0].shape.bounds().centre().x == Approx(m.width / 2));
  REQUIRE(m.events.size() == 4);
  // Events 2 and 3 are mirror images about the middle.
  const Box e2 = m.events[1].shape.bounds(), e3 = m.events[2].shape.bounds();
  REQUIRE(e2.lo.x - m.width / 2 == Approx(m.width / 2 - e3.hi.x));
  // The middle is marked by a recess in the north wall above the blinker (30 d.u. deep,
  // symmetric about the middle), beyond sensor range of both bends; elsewhere the wall is
  // 40 d.u. north of the corridor's centre line.
  const WorldGeometry g(m);
  const auto north_wall = [&](double x) {
    int wall = -1;
    return g.walls().cast({x, 60}, {0, 1}, 300, &wall);
  };
  REQUIRE(north_wall(m.width / 2 - 20) == Approx(70));
  REQUIRE(north_wall(m.width / 2 + 20) == Approx(70));
  REQUIRE(north_wall(m.width / 2 - 100) == Approx(40));
  REQUIRE(north_wall(m.width / 2 + 100) == Approx(40));
  const Recording rec = navigate("S3", 60000, 5);
  REQUIRE(rec.captures() >= 6);  // shuttles between the ends
  std::set<int> events(rec.event().begin(), rec.event().end());
  REQUIRE(events == std::set<int>{0, 1, 2, 3, 4});
  // Each event lasts its duration: 200 steps.
  int run = 0;
  for (std::size_t t = 1; t < rec.size(); ++t) {
    if (rec.event()[t] == 2) ++run;
    if (rec.event()[t] != 2 && rec.event()[t - 1] == 2) {
      REQUIRE(run == 200);
      run = 0;
    }
  }
}

TEST_CASE("S4: the front sensors cannot see the end of the long corridor", "[sims][worlds]") {
  auto g = world("S4");
  REQUIRE(g->spec().targets.size() == 3);
  REQUIRE(g->spec().target_policy == TargetPolicy::OneRandom);
  auto o = sinar_ch4();
  o.noise = {0, 0};
  SinarSim sim(g, o, 1, {300, 300, std::numbers::pi / 2});  // mid-stem heading north
  REQUIRE(sim.sense().distance[8] == 1.0);  // straight ahead: saturated
  for (int k = 0; k < 17; ++k) {
    // No sensor reaches the end of the corridor (the cross bar starts at y = 700).
    Vec2 origin, dir;
    sim.sensors().ray(sim.pose(), k, &origin, &dir);
    const RayHit h = sim.world().cast(origin, dir, 300);
    if (h.kind != HitKind::Nothing) REQUIRE((origin + h.distance * dir).y < 700);
  }
  const Recording rec = navigate("S4", 40000, 6);
  REQUIRE(rec.captures() >= 6);
  REQUIRE(distinct(rec.location()) == 14);
  REQUIRE(rec.collisions() <= 20);
}

TEST_CASE("S5: one complex room, blinking objects at locations 8 and 30 that close its passages", "[sims][worlds]") {
  auto g = world("S5");
  const MapSpec& m = g->spec();
  REQUIRE(m.blinkers.size() == 2);
  REQUIRE(g->location_at(m.blinkers[0].shape.bounds().centre()) == 8);
  REQUIRE(g->location_at(m.blinkers[1].shape.bounds().centre()) == 30);
  REQUIRE(m.locations.size() >= 30);
  REQUIRE(m.rooms.size() == 3);
  const Recording rec = navigate("S5", 40000, 7);
  REQUIRE(distinct(rec.room()) == 3);
  REQUIRE(rec.captures() >= 5);
}

TEST_CASE("S6: 800 x 600, 64 locations, the kidnapping paths exist", "[sims][worlds]") {
  auto g = world("S6");
  const MapSpec& m = g->spec();
  REQUIRE(m.width == 800);
  REQUIRE(m.height == 600);
  REQUIRE(m.locations.size() == 64);
  // Path lengths between location centres along free space (the navigator's field to a
  // target placed at the destination centre is not available, so use straight-line walls:
  // neighbours are 75 or 100 apart with no wall between them).
  const auto at = [&](int label) { return m.locations[static_cast<std::size_t>(g->location_index(label))].at; };
  const auto open_between = [&](int a, int b) {
    const Vec2 p = at(a), q = at(b);
    int idx = -1;
    const double t = g->walls().cast(p, (1.0 / norm(q - p)) * (q - p), norm(q - p), &idx);
    return idx < 0 && std::isinf(t) && norm(q - p) <= 100.0 + 1e-9;
  };
  REQUIRE(open_between(20, 17));
  REQUIRE(open_between(17, 16));
  for (int l = 46; l < 50; ++l) REQUIRE(open_between(l, l + 1));
  REQUIRE(norm(at(34) - at(20)) > 300);
  REQUIRE(norm(at(41) - at(46)) > 300);
  // 40..64 form one connected region of neighbouring cells.
  std::set<int> region{40};
  for (bool grew = true; grew;) {
    grew = false;
    for (int l = 41; l <= 64; ++l)
      if (!region.count(l))
        for (int r : region)
          if (open_between(l, r)) {
            region.insert(l);
            grew = true;
            break;
          }
  }
  REQUIRE(region.size() == 25);
  // The explorer covers the maze.
  const Recording rec = navigate("S6", 60000, 8);
  REQUIRE(distinct(rec.location()) >= 56);
  REQUIRE(rec.collisions() <= 300);
}

TEST_CASE("S6mov: eleven slowly moving obstacles", "[sims][worlds]") {
  const MapSpec m = load_world("S6mov");
  REQUIRE(m.movers.size() == 11);
  for (const auto& v : m.movers) REQUIRE(v.speed < sinar_ch4().constant_speed);
  REQUIRE(m.locations.size() == 64);
}

TEST_CASE("S7: four-fold symmetric layout, 29 locations, 27->26 looks like 22->24, no room a copy of another",
          "[sims][worlds]") {
  auto g = world("S7");
  const MapSpec& m = g->spec();
  REQUIRE(m.locations.size() == 29);
  const Vec2 c{m.width / 2, m.height / 2};
  const auto rot = [&](Vec2 p, int k) {
    for (int i = 0; i < k; ++i) p = {c.x - (p.y - c.y), c.y + (p.x - c.x)};
    return p;
  };
  const auto at = [&](int label) { return m.locations[static_cast<std::size_t>(g->location_index(label))].at; };
  // Some quarter turn maps 22 onto 27 and 24 onto 26.
  int k = 1;
  while (k < 4 && norm(rot(at(22), k) - at(27)) > 1e-6) ++k;
  REQUIRE(k < 4);
  REQUIRE(norm(rot(at(24), k) - at(26)) < 1e-6);
  // The robot's noise-free view along the two walks is identical.
  auto o = sinar_ch4();
  o.noise = {0, 0};
  const Vec2 a = at(22), b = at(24);
  const double heading = std::atan2(b.y - a.y, b.x - a.x);
  SinarSim one(g, o, 1), two(g, o, 1);
  for (double s = 0; s <= 1.0; s += 0.125) {
    const Vec2 p = a + s * (b - a);
    one.teleport({p.x, p.y, heading});
    const Vec2 q = rot(p, k);
    two.teleport({q.x, q.y, heading + k * std::numbers::pi / 2});
    const std::vector<double> d1(one.sense().distance.begin(), one.sense().distance.end());
    const std::vector<double> d2(two.sense().distance.begin(), two.sense().distance.end());
    for (std::size_t i = 0; i < d1.size(); ++i) REQUIRE(d1[i] == Approx(d2[i]).margin(1e-9));
  }
  // Yet no quarter turn maps the walls onto themselves: some wall corner has no counterpart
  // (an exactly symmetric map could never be told apart by any sensor stream).
  std::vector<Vec2> corners;
  for (const auto& w : m.walls)
    for (const auto& p : w.shape.points) corners.push_back(p);
  for (int turn = 1; turn < 4; ++turn) {
    int unmatched = 0;
    for (const Vec2& p : corners) {
      bool found = false;
      for (const Vec2& q : corners) found = found || norm(rot(p, turn) - q) < 1e-6;
      unmatched += found ? 0 : 1;
    }
    REQUIRE(unmatched > 0);
  }
}

}  // namespace rcnav_test_sims_worlds
