// Closed-loop runs: scripts (teleport, hold, behaviour), batched runs equal single runs,
// determinism across thread counts, and the recording's files.
#include <catch2/catch.hpp>

#include <tbb/global_control.h>

#include <filesystem>
#include <fstream>
#include <memory>

#include "rcnav/kernels/npy.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/sims/map.hpp"
#include "rcnav/sims/rollout.hpp"
#include "rcnav/sims/sinar/reactive.hpp"
#include "rcnav/sims/sinar/robot.hpp"
#include "temp_paths.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_sims_rollout {

using namespace rcnav::sims;
using namespace rcnav::sims::sinar;

namespace {

std::shared_ptr<const WorldGeometry> s1() { return std::make_shared<const WorldGeometry>(load_world("S1")); }

std::vector<Recording> batch_run(int threads, int R, int steps) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  auto g = s1();
  std::vector<std::unique_ptr<SinarSim>> sims;
  std::vector<RobotSim*> ptrs;
  std::vector<std::uint64_t> seeds;
  for (int r = 0; r < R; ++r) {
    sims.push_back(std::make_unique<SinarSim>(g, sinar1(), rcnav::derive_seed(77, {static_cast<std::uint64_t>(r)})));
    ptrs.push_back(sims.back().get());
    seeds.push_back(rcnav::derive_seed(78, {static_cast<std::uint64_t>(r)}));
  }
  ControllerBatch teachers(static_cast<std::size_t>(R), [&] { return std::make_unique<ReactiveController>(ptrs[0]->sensors(), ts_teacher()); });
  teachers.reset(seeds);
  RolloutOptions ro;
  ro.steps = steps;
  return run_batch(ptrs, teachers, ro);
}

}  // namespace

TEST_CASE("batched runs are identical for any thread count and equal single runs", "[sims][rollout]") {
  const int R = 8, steps = 1500;
  const auto one = batch_run(1, R, steps);
  const auto two = batch_run(2, R, steps);
  const auto many = batch_run(8, R, steps);
  for (int r = 0; r < R; ++r) {
    REQUIRE(one[r].pose() == two[r].pose());
    REQUIRE(one[r].pose() == many[r].pose());
    REQUIRE(one[r].distance() == many[r].distance());
    REQUIRE(one[r].colour() == many[r].colour());
    REQUIRE(one[r].action() == many[r].action());
  }
  REQUIRE(one[0].pose() != one[1].pose());  // different seeds, different runs
  // Robot 3 run alone gives the same trajectory.
  auto g = s1();
  SinarSim sim(g, sinar1(), rcnav::derive_seed(77, {3}));
  ReactiveController c(sim.sensors(), ts_teacher());
  c.reset(rcnav::derive_seed(78, {3}));
  RolloutOptions ro;
  ro.steps = steps;
  const Recording alone = run_rollout(sim, c, ro);
  REQUIRE(alone.pose() == one[3].pose());
  REQUIRE(alone.distance() == one[3].distance());
}

TEST_CASE("scripts teleport, hold and switch the behaviour input", "[sims][rollout]") {
  auto g = s1();
  SinarSim sim(g, sinar1(), 5);
  std::vector<double> seen_behaviour;
  FunctionController straight([&](const Observation& o) {
    seen_behaviour.push_back(o.behaviour);
    return Action{0, 0};
  });
  Script script;
  script.set_behaviour(10, 1.0).hold(10, 15).teleport(30, {30, 85, std::numbers::pi / 2});
  RolloutOptions ro;
  ro.steps = 40;
  const Recording rec = run_rollout(sim, straight, ro, script);
  REQUIRE(rec.size() == 40);
  REQUIRE(seen_behaviour[9] == 0.0);
  REQUIRE(seen_behaviour[10] == 1.0);
  REQUIRE(rec.behaviour()[39] == 1.0);
  for (int t = 0; t < 40; ++t) REQUIRE(rec.held()[t] == (t >= 10 && t < 25 ? 1 : 0));
  // Held steps do not move the robot; the others move 0.28 d.u.
  REQUIRE(rec.pose_at(11).x == rec.pose_at(10).x);
  REQUIRE(rec.pose_at(26).x - rec.pose_at(25).x == Approx(0.28));
  REQUIRE(rec.pose_at(30).x == 30);
  REQUIRE(rec.pose_at(30).y == 85);
  // Teleporting into a wall is refused.
  Script bad;
  bad.teleport(2, {1, 1, 0});
  SinarSim other(g, sinar1(), 5);
  REQUIRE_THROWS_WITH(run_rollout(other, straight, ro, bad), Catch::Matchers::Contains("overlaps"));
}

TEST_CASE("a stop condition ends a run, and in a batch the others go on", "[sims][rollout]") {
  auto g = s1();
  SinarSim a(g, sinar1(), 1), b(g, sinar1(), 2);
  std::vector<RobotSim*> ptrs{&a, &b};
  ControllerBatch c(2, [&] { return std::make_unique<FunctionController>([](const Observation&) { return Action{}; }); });
  RolloutOptions ro;
  ro.steps = 50;
  ro.stop = [&](const RobotSim& s, const Observation& o) { return &s == &a && o.step >= 9; };
  const auto recs = run_batch(ptrs, c, ro);
  REQUIRE(recs[0].size() == 10);
  REQUIRE(recs[1].size() == 50);
}

TEST_CASE("recordings export as .npy and CSV", "[sims][rollout]") {
  auto g = s1();
  SinarSim sim(g, sinar1(), 5);
  ReactiveController c(sim.sensors(), ee_teacher());
  c.reset(1);
  RolloutOptions ro;
  ro.steps = 25;
  const Recording rec = run_rollout(sim, c, ro);
  const auto dir = rcnav::test::unique_temp_path("sims_recording");
  rec.save_npy(dir);
  const auto dist = rcnav::npy::load(dir / "distance.npy");
  REQUIRE(dist.shape == std::vector<std::size_t>{25, 17});
  REQUIRE(dist.data == rec.distance());
  const auto pose = rcnav::npy::load(dir / "pose.npy");
  REQUIRE(pose.shape == std::vector<std::size_t>{25, 3});
  REQUIRE(pose.data == rec.pose());
  for (const char* f : {"colour", "action", "applied", "location", "room", "event", "collision", "capture", "behaviour", "held"})
    REQUIRE(std::filesystem::exists(dir / (std::string(f) + ".npy")));
  REQUIRE(rcnav::npy::load(dir / "held.npy").shape == std::vector<std::size_t>{25});
  rec.save_csv(dir / "run.csv");
  std::ifstream in(dir / "run.csv");
  std::string header, line;
  std::getline(in, header);
  REQUIRE(header.rfind("step,x,y,heading,d0,", 0) == 0);
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  REQUIRE(rows == 25);
  // Concatenation (EE stage + TS stage).
  Recording both = rec;
  both.append(rec);
  REQUIRE(both.size() == 50);
  REQUIRE(both.pose_at(25).x == rec.pose_at(0).x);
  std::filesystem::remove_all(dir);
}

}  // namespace rcnav_test_sims_rollout
