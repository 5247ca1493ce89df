#pragma once
// Closed-loop runs: a controller drives a robot for a number of steps, following a script,
// and every step is recorded. Batched runs advance R independent robot-world copies in
// lockstep, so that one BatchController call computes the R actions of a step (one batched
// reservoir step), while the R worlds are sensed and stepped in parallel with TBB.
//
// One step t of a run:
//   1. scripted actions for step t (teleport, hold, behaviour, objects);
//   2. sense -> Observation; labels of the current pose (location, room, event);
//   3. the controller chooses an Action (it is still called while the robot is held, so a
//      reservoir keeps running during a warm-up; the action is then ignored);
//   4. the robot moves (collisions, captures) and the world advances; the row is recorded.
// Determinism: each copy draws only from its own streams, so results are identical for any
// number of threads. The caller resets controllers and simulations before a run.
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "rcnav/sims/controller.hpp"
#include "rcnav/sims/recording.hpp"
#include "rcnav/sims/robot_sim.hpp"
#include "rcnav/sims/script.hpp"

namespace rcnav::sims {

struct RolloutOptions {
  std::int64_t steps = 1000;
  bool record = true;
  // Checked after each recorded step; returning true ends this robot's run (e.g. T-maze
  // goal reached). In a batch, a finished robot is no longer moved or recorded; it still
  // appears in the observations passed to the controller, marked `held`.
  std::function<bool(const RobotSim&, const Observation&)> stop;
  void validate() const;  // steps >= 0
};

// Runs one robot. The returned recording is empty when options.record is false.
Recording run_rollout(RobotSim& sim, Controller& controller, const RolloutOptions& options, const Script& script = {});

// Runs R robots in lockstep (R = sims.size()); scripts is empty or has R entries.
// recordings[r] is robot r's run.
std::vector<Recording> run_batch(std::span<RobotSim* const> sims, BatchController& controller, const RolloutOptions& options,
                                 std::span<const Script> scripts = {});

}  // namespace rcnav::sims
