#pragma once
// The RL arena of Appendix A (A.2.2, A.3; sims/worlds/appA_arena.toml) as an engine
// Environment: one RL timestep is one motor primitive (11 control steps of 64 ms = 704 ms).
//
//   observation  the 8 distance sensors at the primitive's start, the stimulus (+1.5 "go
//                left", -1.5 "go right") during the first stimulus_steps timesteps (2.1 s =
//                3 primitives), 0 after; during those steps the robot can only go slowly
//                forward (Observation::forced_action = forward);
//   actions      0 = left, 1 = forward, 2 = right (codes -1, 0, +1 of A.3.1);
//   reward       -1 per step, 0 for the step that reaches the goal via the cued side;
//   end          goal box reached via the cued side (success), goal box via the other side
//                (failure, docs/appA.md), a collision, or max_steps timesteps.
// The side of a trajectory is the circumvention region ("left" / "right", the map's west and
// east) the robot's centre was in last before it entered the goal box. Goal and collision are
// checked after every control step, so a primitive is cut short when the episode ends.
//
// Every random draw of an episode (cue, start pose, slip, sensor noise) comes from the seed
// given to reset(); the simulator is built once and reset per episode.
#include <cstdint>
#include <optional>
#include <vector>

#include "rcnav/engine/rl_environment.hpp"
#include "rcnav/sims/epuck/sim.hpp"
#include "rcnav/sims/epuck/worlds.hpp"

namespace rcnav::experiments::appa {

// How an episode ended (Transition::outcome).
enum Outcome : int {
  kRunning = 0,
  kGoalLeft = 1,    // goal via the left region, cued left
  kGoalRight = 2,   // goal via the right region, cued right
  kWrongSide = 3,   // goal box via the side the stimulus did not cue
  kCollision = 4,
  kTimeout = 5,
};
const char* outcome_name(int outcome) noexcept;

enum class Cue { Left, Right };

struct ArenaOptions {
  sims::epuck::EpuckOptions robot;   // the caller sets the model (turretA) and dynamics
  double stimulus = 1.5;             // |stimulus input| (A.3.1)
  Index stimulus_steps = 3;          // 2.1 s of 704 ms primitives
  Index max_steps = 60;              // timesteps per episode, stimulus steps included
  int hold_steps = 11;               // control steps per primitive (704 ms at 64 ms)
  double heading_deg = -90.0;        // South
  double heading_noise_deg = 1.2;    // + U[0, 1.2] degrees
  // Throws InvalidArgument naming the field.
  void validate() const;
};

class ArenaEnvironment final : public engine::Environment {
 public:
  // world: load_epuck_world("appA_arena") or a map with regions start, goal, left, right.
  ArenaEnvironment(sims::epuck::EpuckWorld world, ArenaOptions options);

  Index sensor_count() const override { return 8; }
  Index cue_count() const override { return 1; }
  void reset(std::uint64_t seed, engine::Observation& first) override;
  engine::Transition step(Index action, engine::Observation& next) override;

  // Fixes the cue of the following episodes (evaluation with balanced cues); nullopt: drawn
  // from the episode seed with probability 1/2 each.
  void set_cue(std::optional<Cue> cue) { fixed_cue_ = cue; }
  Cue cue() const noexcept { return cue_; }
  // True pose after each primitive of the running episode, the start pose first.
  const std::vector<sims::Pose>& path() const noexcept { return path_; }
  const sims::epuck::EpuckWorld& world() const noexcept { return world_; }

 private:
  void observe(engine::Observation& obs);

  sims::epuck::EpuckWorld world_;
  ArenaOptions options_;
  sims::epuck::EpuckSim sim_;
  const sims::RegionSpec *goal_, *left_, *right_;
  std::optional<Cue> fixed_cue_;
  Cue cue_ = Cue::Left;
  int side_ = 0;  // last circumvention region visited: -1 left, +1 right, 0 none yet
  Index steps_ = 0;
  std::vector<sims::Pose> path_;
};

}  // namespace rcnav::experiments::appa
