// e-puck rollouts through the shared rollout code: batches of ODE worlds stepped in
// parallel give the same trajectories whatever the thread count, scripts (kidnapping, goal
// changes) apply, and recordings export to .npy with the e-puck's extra columns.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <vector>

#include "rcnav/kernels/npy.hpp"
#include "rcnav/kernels/threading.hpp"
#include "rcnav/sims/epuck/export.hpp"
#include "rcnav/sims/epuck/route_supervisor.hpp"
#include "rcnav/sims/epuck/sim.hpp"
#include "rcnav/sims/epuck/wall_follower.hpp"
#include "rcnav/sims/epuck/worlds.hpp"
#include "rcnav/sims/rollout.hpp"
#include "temp_paths.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_sims_epuck_rollout {

using namespace rcnav::sims;
using namespace rcnav::sims::epuck;

namespace {

EpuckWorld world(const char* name) {
  setenv("RCNAV_WORLDS_DIR", RCNAV_SOURCE_DIR "/sims/worlds", 1);
  return load_epuck_world(name);
}

// R noisy real-e-puck wall followers in E3, run as one batch on `threads` threads.
std::vector<Recording> batch(int threads, int robots, std::int64_t steps) {
  rcnav::set_thread_count(threads);
  const EpuckWorld w = world("E3");
  EpuckOptions o;
  o.model = epuck_model(Variant::Real);
  std::vector<std::unique_ptr<EpuckSim>> sims;
  std::vector<RobotSim*> ptrs;
  std::vector<std::uint64_t> seeds;
  for (int r = 0; r < robots; ++r) {
    sims.push_back(std::make_unique<EpuckSim>(w.geometry, o, rcnav::derive_seed(77, {static_cast<std::uint64_t>(r)})));
    ptrs.push_back(sims.back().get());
    seeds.push_back(rcnav::derive_seed(78, {static_cast<std::uint64_t>(r)}));
  }
  ControllerBatch controllers(static_cast<std::size_t>(robots), [&] { return std::make_unique<WallFollower>(o.model); });
  controllers.reset(seeds);
  RolloutOptions ro;
  ro.steps = steps;
  auto out = run_batch(ptrs, controllers, ro);
  rcnav::set_thread_count(0);
  return out;
}

}  // namespace

TEST_CASE("batched ODE rollouts are identical on 1 and 2 threads", "[epuck][rollout]") {
  const auto one = batch(1, 6, 300);
  const auto two = batch(2, 6, 300);
  REQUIRE(one.size() == 6);
  for (std::size_t r = 0; r < one.size(); ++r) {
    CHECK(one[r].size() == 300);
    CHECK(one[r].pose() == two[r].pose());
    CHECK(one[r].distance() == two[r].distance());
    CHECK(one[r].applied() == two[r].applied());
    CHECK(one[r].room() == two[r].room());
  }
  // Different seeds give different runs.
  CHECK(one[0].pose() != one[1].pose());
}

TEST_CASE("a run does not depend on other worlds stepped in the same thread", "[epuck][rollout]") {
  const EpuckWorld w = world("E5");
  EpuckOptions o;
  o.model = epuck_model(Variant::Epuck3);
  const auto run = [&](bool interleave) {
    EpuckSim a(w.geometry, o, 5, w.nav.start(1)->pose), b(w.geometry, o, 6, w.nav.start(9)->pose);
    RouteOptions ra, rb;
    ra.goal = 9;
    rb.goal = 1;
    RouteSupervisor sa(o.model, w.geometry, w.nav, ra), sb(o.model, w.geometry, w.nav, rb);
    sa.reset(1);
    sb.reset(2);
    for (int t = 0; t < 400; ++t) {
      a.step(sa.act(a.sense()), false);
      if (interleave) b.step(sb.act(b.sense()), false);
    }
    return a.true_pose();
  };
  const Pose alone = run(false), shared = run(true);
  CHECK(alone.x == shared.x);
  CHECK(alone.y == shared.y);
  CHECK(alone.heading == shared.heading);
}

TEST_CASE("scripts kidnap the robot and change the goal during a rollout", "[epuck][rollout]") {
  const EpuckWorld w = world("E4");
  EpuckOptions o;
  o.model = epuck_model(Variant::Epuck3);
  EpuckSim sim(w.geometry, o, 1, w.nav.start(1)->pose);
  RouteSupervisor sup(o.model, w.geometry, w.nav);
  sup.reset(1);
  Script script;
  script.set_behaviour(0, 3).set_behaviour(300, 2).teleport(300, w.nav.start(3)->pose).hold(300, 5);
  RolloutOptions ro;
  ro.steps = 6000;
  ro.stop = [&](const RobotSim& s, const Observation&) { return s.steps() > 300 && w.geometry->room_at(s.pose().position()) == 2; };
  const Recording rec = run_rollout(sim, sup, ro, script);
  REQUIRE(rec.size() > 301);
  CHECK(rec.behaviour()[0] == 3);
  CHECK(rec.behaviour()[300] == 2);
  CHECK(rec.pose_at(300).x == w.nav.start(3)->pose.x);  // teleported before sensing at step 300
  CHECK(rec.held()[302] == 1);
  CHECK(w.geometry->room_at(sim.true_pose().position()) == 2);  // the stop test runs after the last move
  CHECK(rec.size() < 6000);  // it reached room 2 from room 3
}

TEST_CASE("recordings export wheel speeds and previous rooms", "[epuck][rollout]") {
  CHECK(previous_rooms({1, 1, 0, 4, 4, 1, 0, 1, 3}) == std::vector<int>{0, 0, 0, 1, 1, 4, 4, 4, 1});
  CHECK(previous_rooms({}).empty());

  const EpuckWorld w = world("E3");
  EpuckOptions o;
  o.model = epuck_model(Variant::Real);
  EpuckSim sim(w.geometry, o, 3);
  WallFollower c(o.model);
  c.reset(3);
  RolloutOptions ro;
  ro.steps = 50;
  const Recording rec = run_rollout(sim, c, ro);
  const auto wheels = wheel_columns(rec, o.model, false);
  CHECK(wheels[2 * 49] == Approx(sim.applied_wheels().left));
  CHECK(wheels[2 * 49 + 1] == Approx(sim.applied_wheels().right));

  const auto dir = rcnav::test::unique_temp_path("epuck_export");
  rec.save_npy(dir);
  save_epuck_npy(rec, o.model, dir);
  const auto a = rcnav::npy::load(dir / "wheels.npy");
  CHECK(a.shape == std::vector<std::size_t>{50, 2});
  const auto p = rcnav::npy::load(dir / "previous_room.npy");
  CHECK(p.shape == std::vector<std::size_t>{50});
  const auto d = rcnav::npy::load(dir / "distance.npy");
  CHECK(d.shape == std::vector<std::size_t>{50, 8});
  for (double x : d.data) CHECK((x >= 0 && x <= 1));
  std::filesystem::remove_all(dir);
}

}  // namespace rcnav_test_sims_epuck_rollout
