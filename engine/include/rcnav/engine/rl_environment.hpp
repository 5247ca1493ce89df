#pragma once
// The environment a reinforcement learner talks to: observation -> action -> reward, done.
//
// Kept in engine, free of any simulator type: a world (sims/) is wrapped as an Environment by
// the experiment that uses it, as controllers wrap models the other way round.
#include <cstdint>
#include <optional>

#include "rcnav/kernels/types.hpp"

namespace rcnav::engine {

// What the agent sees before it acts.
struct Observation {
  VectorXd sensors;  // sensor_count() values (Appendix A: 8 distance sensors scaled to [0, 1])
  VectorXd cues;     // cue_count() values (Appendix A: the stimulus, +-1.5 or 0)
  // Set when the environment takes this action whatever the agent chooses (Appendix A: only
  // slowly forward while the stimulus is shown). The learner then feeds this action to the
  // critic, draws no exploration for the step and keeps it as a training sample.
  std::optional<Index> forced_action;
};

// What one action led to.
struct Transition {
  double reward = 0.0;
  bool done = false;
  // Read when done: the reward per step assumed after the end, up to the Monte-Carlo horizon
  // (TailRule::Absorbing): 0 at a goal, the step reward (-1) after a failure, so that ending
  // an episode early by a collision cannot look better than reaching the goal late.
  double tail_reward = 0.0;
  // Read when done: how the episode ended, in the environment's own codes (goal left, goal
  // right, collision, ...); the learner only reports it.
  int outcome = 0;
};

class Environment {
 public:
  virtual ~Environment() = default;
  virtual Index sensor_count() const = 0;
  virtual Index cue_count() const = 0;
  // Starts an episode and writes its first observation. Every random draw of the episode
  // (start pose, cue, noise) must come from `seed`, so that an episode replays exactly.
  virtual void reset(std::uint64_t seed, Observation& first) = 0;
  // Applies action (an index into the critic's action list) and writes the next observation
  // (its content is unused after done).
  virtual Transition step(Index action, Observation& next) = 0;
};

}  // namespace rcnav::engine
