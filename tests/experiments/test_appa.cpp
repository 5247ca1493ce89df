// Appendix A experiments (appA.rl, appA.rl.nomem): the arena as an engine Environment (stimulus
// and forced steps, collisions, goal via the cued and the wrong side, time-out), goal rates on
// hand-made episode lists, a tiny end-to-end run of each experiment with the right rows, claims
// and figures, results independent of the thread count, and clear errors for bad configs.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include "appa/arena_environment.hpp"
#include "appa/goal_rates.hpp"
#include "appa/rl_setup.hpp"
#include "experiment_runs.hpp"
#include "rcnav/experiments/configs.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/threading.hpp"
#include "rcnav/sims/epuck/model.hpp"
#include "rcnav/sims/epuck/worlds.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_experiments_appa {

using namespace rcnav::experiments;
using namespace rcnav::experiments::appa;
namespace fs = std::filesystem;
using rcnav::Index;
using rcnav::engine::EpisodeRecord;
using rcnav::test::row_named;

namespace {

ArenaOptions kinematic_options() {
  ArenaOptions o;
  o.robot.model = rcnav::sims::epuck::epuck_model(rcnav::sims::epuck::Variant::TurretA);
  o.robot.dynamics = rcnav::sims::epuck::Dynamics::Kinematic;
  o.robot.slip_noise = 0.0;
  return o;
}

// Steers along waypoints with the three primitives, from the true pose (a scripted driver for
// the test, not a learner): left when the bearing error exceeds 12 degrees to the left, right
// for the mirror case, forward otherwise.
Index steer(const rcnav::sims::Pose& p, double tx, double ty) {
  double e = std::atan2(ty - p.y, tx - p.x) - p.heading;
  while (e > std::numbers::pi) e -= 2 * std::numbers::pi;
  while (e < -std::numbers::pi) e += 2 * std::numbers::pi;
  const double lim = 12.0 * std::numbers::pi / 180.0;
  return e > lim ? 0 : (e < -lim ? 2 : 1);
}

struct Episode {
  std::vector<rcnav::engine::Transition> steps;
  std::vector<rcnav::engine::Observation> seen;
};

// One episode driven through `waypoints` (x, y pairs, in order; each passed within 6 cm).
Episode drive(ArenaEnvironment& env, std::uint64_t seed, std::vector<std::pair<double, double>> waypoints) {
  Episode ep;
  rcnav::engine::Observation obs, next;
  env.reset(seed, obs);
  std::size_t w = 0;
  for (int s = 0; s < 200; ++s) {
    ep.seen.push_back(obs);
    const auto& p = env.path().back();
    while (w + 1 < waypoints.size() && std::hypot(p.x - waypoints[w].first, p.y - waypoints[w].second) < 6.0) ++w;
    const auto tr = env.step(steer(p, waypoints[w].first, waypoints[w].second), next);
    ep.steps.push_back(tr);
    if (tr.done) break;
    obs = next;
  }
  return ep;
}

const std::vector<std::string> kTiny = {
    "reservoir.size=30", "protocol.reservoirs=2", "learning.epsilon_ends=[100, 200, 300, 400, 500, 600, 700, 800]",
    "learning.refit_every=100", "learning.window=400", "scoring.bin=100", "scoring.final_episodes=4",
    "scoring.trajectories=3"};

RunSummary run_tiny(const std::string& id, std::vector<std::string> extra = {}) {
  auto o = kTiny;
  o.insert(o.end(), extra.begin(), extra.end());
  return rcnav::test::run_with(id, o, rcnav::test::fresh_dir("appa", id));
}

EpisodeRecord episode(Index first, Index length, int outcome) {
  EpisodeRecord e;
  e.first_timestep = first;
  e.length = length;
  e.outcome = outcome;
  return e;
}

}  // namespace

TEST_CASE("goal rates count an episode in the slot of its last step, scaled to the bin", "[appa]") {
  // Last steps at 9, 10, 24, 39 and 40.
  const std::vector<EpisodeRecord> e = {episode(0, 10, kGoalLeft), episode(10, 1, kGoalRight), episode(11, 14, kGoalLeft),
                                        episode(25, 15, kCollision), episode(40, 1, kGoalLeft)};
  CHECK(goal_rate(e, kGoalLeft, 0, 10, 10) == Approx(1.0));
  CHECK(goal_rate(e, kGoalLeft, 10, 20, 10) == Approx(0.0));
  CHECK(goal_rate(e, kGoalLeft, 0, 41, 41) == Approx(3.0));
  CHECK(goal_rate(e, kGoalLeft, 0, 40, 20) == Approx(1.0));  // 2 goals in 40 steps, per 20
  CHECK(goal_rate(e, kGoalRight, 0, 41, 10) == Approx(10.0 / 41.0));
  const auto bins = goals_per_bin(e, kGoalLeft, 45, 20);
  REQUIRE(bins.size() == 3);
  CHECK(bins[0] == Approx(1.0));
  CHECK(bins[1] == Approx(1.0));
  CHECK(bins[2] == Approx(4.0));  // one goal in the last 5 steps, scaled to 20
  CHECK_THROWS_AS(goal_rate(e, kGoalLeft, 5, 5, 10), rcnav::InvalidArgument);
  CHECK_THROWS_AS(goal_rate(e, kGoalLeft, 0, 5, 0), rcnav::InvalidArgument);
}

TEST_CASE("the arena shows the stimulus while forcing slow forward steps, then ends on a collision", "[appa]") {
  ArenaEnvironment env(rcnav::sims::epuck::load_epuck_world("appA_arena"), kinematic_options());
  CHECK(env.sensor_count() == 8);
  CHECK(env.cue_count() == 1);
  for (const Cue cue : {Cue::Left, Cue::Right}) {
    env.set_cue(cue);
    // Straight on (forward) from the start box runs into the block 30 cm below.
    Episode ep = drive(env, 5, {{50.0, -100.0}});
    REQUIRE(ep.steps.back().done);
    CHECK(ep.steps.back().outcome == kCollision);
    CHECK(ep.steps.back().tail_reward == -1.0);
    for (const auto& tr : ep.steps) CHECK(tr.reward == -1.0);
    REQUIRE(ep.seen.size() > 4);
    for (std::size_t s = 0; s < ep.seen.size(); ++s) {
      const double shown = s < 3 ? (cue == Cue::Left ? 1.5 : -1.5) : 0.0;
      CHECK(ep.seen[s].cues[0] == shown);
      CHECK(ep.seen[s].forced_action.has_value() == (s < 3));
      for (Index i = 0; i < 8; ++i) CHECK((ep.seen[s].sensors[i] >= 0.0 && ep.seen[s].sensors[i] <= 1.0));
    }
    // 3 slow steps (~2.2 cm each) and forward ones of 4.4 cm over the ~25 cm to the block.
    CHECK(ep.steps.size() >= 6);
    CHECK(ep.steps.size() <= 9);
  }
}

TEST_CASE("the arena's goal ends an episode: reward 0 via the cued side, a failure via the other", "[appa]") {
  ArenaEnvironment env(rcnav::sims::epuck::load_epuck_world("appA_arena"), kinematic_options());
  // The map's east side ("right") and then the goal box.
  const std::vector<std::pair<double, double>> east = {{83, 85}, {83, 45}, {50, 20}};
  const std::vector<std::pair<double, double>> west = {{17, 85}, {17, 45}, {50, 20}};
  env.set_cue(Cue::Right);
  Episode ok = drive(env, 3, east);
  REQUIRE(ok.steps.back().done);
  CHECK(ok.steps.back().outcome == kGoalRight);
  CHECK(ok.steps.back().reward == 0.0);
  CHECK(ok.steps.back().tail_reward == 0.0);
  CHECK(ok.steps.size() < 60);
  env.set_cue(Cue::Left);
  Episode wrong = drive(env, 3, east);
  CHECK(wrong.steps.back().outcome == kWrongSide);
  CHECK(wrong.steps.back().reward == -1.0);
  CHECK(wrong.steps.back().tail_reward == -1.0);
  CHECK(wrong.steps.size() == ok.steps.size());  // the cue does not move the robot
  Episode left = drive(env, 3, west);
  CHECK(left.steps.back().outcome == kGoalLeft);
  // Turning on the spot (always left after the stimulus) times out at 60 timesteps.
  ArenaOptions o = kinematic_options();
  ArenaEnvironment spin(rcnav::sims::epuck::load_epuck_world("appA_arena"), o);
  rcnav::engine::Observation obs;
  spin.reset(1, obs);
  rcnav::engine::Transition tr;
  int n = 0;
  while (!tr.done) tr = spin.step(0, obs), ++n;
  // A left primitive is an arc (250/500 steps/s): about a 12 cm circle that stays in the box.
  CHECK(tr.outcome == kTimeout);
  CHECK(n == 60);
  CHECK(spin.path().size() == 61);
}

TEST_CASE("arena episodes repeat exactly from their seed and draw both cues", "[appa]") {
  ArenaOptions o = kinematic_options();
  o.robot.slip_noise = 0.03;
  ArenaEnvironment a(rcnav::sims::epuck::load_epuck_world("appA_arena"), o);
  ArenaEnvironment b(rcnav::sims::epuck::load_epuck_world("appA_arena"), o);
  int left = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const auto ea = drive(a, seed, {{83, 85}, {83, 45}, {50, 20}});
    const auto eb = drive(b, seed, {{83, 85}, {83, 45}, {50, 20}});
    REQUIRE(ea.steps.size() == eb.steps.size());
    CHECK(a.path().back().x == b.path().back().x);
    CHECK(a.cue() == b.cue());
    left += a.cue() == Cue::Left;
  }
  CHECK(left > 3);
  CHECK(left < 17);
  o.max_steps = 3;  // not more than the stimulus steps
  CHECK_THROWS_WITH(ArenaEnvironment(rcnav::sims::epuck::load_epuck_world("appA_arena"), o),
                    Catch::Contains("arena.max_steps"));
}

TEST_CASE("appA.rl runs end to end: goal rates, the cued-goal share, PCA, figures", "[appa]") {
  const auto s = run_tiny("appA.rl");
  CHECK(row_named(s, "goals per 100 timesteps via the left, first interval").n == 2);
  CHECK(row_named(s, "goals per 100 timesteps via the right, last interval").n == 2);
  const auto& share = row_named(s, "final policy: episodes ending at the cued goal");
  CHECK(share.n == 2);
  CHECK((share.rcnav_mean >= 0.0 && share.rcnav_mean <= 100.0));
  REQUIRE(s.result.claims.size() == 3);
  CHECK(s.result.claims[0].text == "both goal rates increase as exploration decreases");
  CHECK(s.result.claims[1].text == "the final policy follows the stimulus");
  for (const auto& f : s.result.figures) CHECK(fs::file_size(s.out_dir / f.file) > 200);
  CHECK(s.result.figures.size() >= 4);
  const auto& d = s.result.details();
  CHECK(d["critic_memory"] == "reservoir");
  CHECK(d["timesteps_per_run"].get<int>() == 800);
  CHECK(d["timing"]["timesteps"].get<int>() == 1600);
  for (const auto& run : d["runs"]) {
    int finals = 0;
    for (const auto& [k, v] : run["final_outcomes"].items()) finals += v.get<int>();
    CHECK(finals == 4);
    CHECK(run["refits"].get<int>() == 8);
  }
}

TEST_CASE("appA.rl.nomem runs end to end with Wrr = 0 and its own claims", "[appa]") {
  const auto s = run_tiny("appA.rl.nomem");
  CHECK(s.result.details()["critic_memory"] == "no_recurrence");
  REQUIRE(s.result.claims.size() == 2);
  CHECK(s.result.claims[0].text == "without memory the task is not learned");
  CHECK(s.result.claims[1].text == "without memory the robot prefers one side");
  CHECK(row_named(s, "final policy, cue left").n == 2);
  const auto f = run_tiny("appA.rl.nomem", {"critic.memory=\"feedforward\""});
  CHECK(f.result.details()["critic_memory"] == "feedforward");
}

TEST_CASE("appA.rl results do not depend on the thread count", "[appa]") {
  rcnav::set_thread_count(1);
  const auto one = run_tiny("appA.rl");
  rcnav::set_thread_count(2);
  const auto two = run_tiny("appA.rl");
  rcnav::set_thread_count(0);
  REQUIRE(one.result.rows.size() == two.result.rows.size());
  for (std::size_t k = 0; k < one.result.rows.size(); ++k) {
    INFO(one.result.rows[k].metric);
    const double a = one.result.rows[k].rcnav_mean, b = two.result.rows[k].rcnav_mean;
    CHECK(((std::isnan(a) && std::isnan(b)) || a == b));
  }
  CHECK(one.result.details()["runs"] == two.result.details()["runs"]);
  CHECK(one.result.details()["left_last"] == two.result.details()["left_last"]);
}

TEST_CASE("appA configs fail with the key named", "[appa]") {
  REQUIRE_THROWS_WITH(run_tiny("appA.rl", {"critic.memory=\"goldfish\""}), Catch::Contains("critic.memory"));
  REQUIRE_THROWS_WITH(run_tiny("appA.rl", {"learning.tail=\"sideways\""}), Catch::Contains("learning.tail"));
  REQUIRE_THROWS_WITH(run_tiny("appA.rl", {"arena.max_steps=2"}), Catch::Contains("arena.max_steps"));
  REQUIRE_THROWS_WITH(run_tiny("appA.rl", {"robot.variant=\"epuck9\""}), Catch::Contains("robot.variant"));
  REQUIRE_THROWS_WITH(run_tiny("appA.rl", {"learning.epsilon=[0.9, 1.5, 0.6, 0.5, 0.4, 0.3, 0.1, 0.01]"}),
                      Catch::Contains("learning.epsilon"));
  REQUIRE_THROWS_WITH(run_tiny("appA.rl", {"learning.epsilon_ends=[100, 50, 300, 400, 500, 600, 700, 800]"}),
                      Catch::Contains("learning.epsilon_ends"));
}

}  // namespace rcnav_test_experiments_appa
