#pragma once
// The parts of chapter 5's experiments (ch5.hrc.E4, ch5.hrc.E5, ch5.hrc.noprev): the world and
// robot, the supervised recordings of both training stages, the HRC graph of Tables 5.1/5.2,
// the list of test routes, closed-loop route runs (batched) and how a route is judged.
// rcnav's choices where the thesis is silent are listed in docs/ch5.md.
#include <cstdint>
#include <span>
#include <vector>

#include "rcnav/engine/reservoir_graph.hpp"
#include "rcnav/experiments/config.hpp"
#include "rcnav/sims/epuck/sim.hpp"
#include "rcnav/sims/epuck/worlds.hpp"
#include "rcnav/sims/recording.hpp"

namespace rcnav::experiments::ch5 {

// World, robot and the label sets: `areas` are the map's room labels in order (E4: rooms 1-3
// and the corridor 4), `goals` the world's goal_rooms (E4: 1, 2, 3; E5: 1, 3, 7, 9).
struct HrcWorld {
  sims::epuck::EpuckWorld world;
  sims::epuck::EpuckOptions robot;
  std::vector<int> areas, goals;
  Index external_inputs() const { return 8 + static_cast<Index>(goals.size()); }
};
// Config keys: world.map, robot.variant, robot.dynamics, robot.slip_noise.
HrcWorld load_hrc_world(const Config& config);

// The graph's external input of one step: the 8 distance readings, then the goal as one column
// per goal room (+1 for the goal, -1 for the others).
void encode_external(const HrcWorld& w, std::span<const double> distance, double goal, double* u);

// A continuous recording driven by the route supervisor (new goal on every arrival), with the
// graph's external inputs (T x external_inputs), the localisation targets (T x 2 areas: +-1
// one-hot current room, then previous room; a step with no previous room yet is all -1), the
// wheel targets (T x 2, commanded steps/s over the robot's wheel limit) and the labels.
struct SupervisedData {
  sims::Recording recording;
  MatrixXd external, rooms, wheels;
  std::vector<int> current, previous;  // per step (current: label 0 filled by the last room)
  std::int64_t routes = 0;              // goals given (1 + arrivals)
};
SupervisedData record_supervised(const HrcWorld& w, std::uint64_t seed, std::int64_t steps);

struct HrcOptions {
  int loc_rate = 10, nav_rate = 5;  // d_t of Tables 5.1/5.2
  engine::InputSampling loc_sampling = engine::InputSampling::Mean;
  engine::InputSampling nav_sampling = engine::InputSampling::Mean;
  bool previous_room = true;  // false: ch5.hrc.noprev's navigation module without y_p
};
// Config keys: model.loc_rate, model.nav_rate, model.loc_sampling, model.nav_sampling
// ("mean" | "last").
HrcOptions hrc_options_from_config(const Config& config);

// The two-module HRC: "loc" (external sensors -> readouts "current", "previous", WTA) and "nav"
// ([sensors, y_c, y_p, goal] -> readout "wheels", identity); n_i checked against Tables 5.1/5.2.
engine::GraphSpec hrc_spec(const HrcWorld& w, engine::ReservoirSpec loc, engine::ReservoirSpec nav, const HrcOptions& o);

// One closed-loop test route.
struct RouteTask {
  int from = 0, to = 0;
  sims::Pose start;
  std::uint64_t seed = 0;  // the robot's noise streams
};
// `count` routes cycling over the ordered pairs of goal rooms (from, to), from != to, in
// order (1->2, 1->3, 2->1, ...); route i starts at the .nav.toml start pose of its room moved by
// U(-jitter_cm, jitter_cm) in x and y and U(-jitter_deg, jitter_deg) in heading, drawn from
// Rng(derive_seed(seed, {i})).
std::vector<RouteTask> route_tasks(const HrcWorld& w, int count, double jitter_cm, double jitter_deg,
                                   std::uint64_t seed);

struct RouteRunOptions {
  std::int64_t max_steps = 8000;    // a route not completed by then failed
  std::int64_t warmup_steps = 0;    // the robot is held still while the reservoirs run
  bool batched = true;              // false: each route alone (one column per GraphState)
};
// Runs every task with the trained graph in closed loop (one GraphState of tasks.size()
// columns when batched); a robot stops on entering its goal room. Recording r = task r.
std::vector<sims::Recording> run_routes(const engine::ReservoirGraph& g, const HrcWorld& w,
                                        std::span<const RouteTask> tasks, const RouteRunOptions& o);

// The verdict on one route recording (steps after the warm-up):
//   completed: the robot entered the goal room;
//   shortest:  completed, and the rooms it passed through (label 0 skipped, repeats merged)
//              are as many as on a shortest route (plan_route), so it never entered a room off
//              a shortest route nor turned back;
//   collision_steps: steps whose move touched a wall.
struct RouteOutcome {
  bool completed = false, shortest = false;
  std::int64_t steps = 0;  // to the goal (or until the run ended)
  std::int64_t collision_steps = 0;
  std::vector<int> rooms;  // the room sequence
};
RouteOutcome judge_route(const HrcWorld& w, const sims::Recording& rec, int from, int to, std::int64_t warmup_steps);

// Fig. 5.8(c): start in `from` with goal `via`; on entering `via` the goal becomes `from`;
// `delay` steps later the robot is moved to `kidnap` (pose); then it drives on, up to max_steps.
struct KidnapTask {
  int from = 1, via = 3;
  sims::Pose start, kidnap;
  std::int64_t delay = 30;
  std::uint64_t seed = 0;
};
struct KidnapOutcome {
  bool reached_via = false, recovered = false, direct = false;  // direct: shortest route after the kidnap
  std::int64_t steps_after = 0;                                 // from the kidnap to the goal
  sims::Recording before, after;
};
KidnapOutcome run_kidnap(const engine::ReservoirGraph& g, const HrcWorld& w, const KidnapTask& t,
                         const RouteRunOptions& o);

}  // namespace rcnav::experiments::ch5
