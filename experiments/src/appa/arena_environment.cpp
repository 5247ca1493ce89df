#include "appa/arena_environment.hpp"

#include <cmath>
#include <string>

#include <fmt/format.h>

#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/sims/epuck/primitives.hpp"

namespace rcnav::experiments::appa {
namespace {

const sims::RegionSpec* require_region(const sims::MapSpec& map, const char* name) {
  const auto* r = map.find_region(name);
  if (r == nullptr) throw InvalidArgument(fmt::format("arena map '{}' has no [[region]] named '{}'", map.name, name));
  return r;
}

// Seed paths under an episode's seed.
constexpr std::uint64_t kCueAndStart = 1, kRobot = 2;

}  // namespace

const char* outcome_name(int outcome) noexcept {
  switch (outcome) {
    case kGoalLeft: return "goal_left";
    case kGoalRight: return "goal_right";
    case kWrongSide: return "wrong_side";
    case kCollision: return "collision";
    case kTimeout: return "timeout";
    default: return "running";
  }
}

void ArenaOptions::validate() const {
  robot.validate();
  if (!(stimulus > 0.0) || !std::isfinite(stimulus))
    throw InvalidArgument(fmt::format("arena.stimulus: {} must be a finite value > 0", stimulus));
  if (stimulus_steps < 0) throw InvalidArgument(fmt::format("arena.stimulus_steps: {} must be >= 0", stimulus_steps));
  if (max_steps <= stimulus_steps)
    throw InvalidArgument(fmt::format("arena.max_steps: {} must exceed arena.stimulus_steps ({})", max_steps, stimulus_steps));
  if (hold_steps < 1) throw InvalidArgument(fmt::format("arena.hold_steps: {} must be >= 1", hold_steps));
  if (!(heading_noise_deg >= 0.0)) throw InvalidArgument(fmt::format("arena.heading_noise_deg: {} must be >= 0", heading_noise_deg));
  if (!std::isfinite(heading_deg)) throw InvalidArgument(fmt::format("arena.heading_deg: {} is not finite", heading_deg));
}

ArenaEnvironment::ArenaEnvironment(sims::epuck::EpuckWorld world, ArenaOptions options)
    : world_(std::move(world)),
      options_((options.validate(), std::move(options))),
      sim_(world_.geometry, options_.robot, 0, world_.map().start),
      goal_(require_region(world_.map(), "goal")),
      left_(require_region(world_.map(), "left")),
      right_(require_region(world_.map(), "right")) {
  require_region(world_.map(), "start");
  if (sim_.sensors().size() != 8)
    throw InvalidArgument(fmt::format("robot.variant: the arena needs 8 distance sensors, the model has {}", sim_.sensors().size()));
}

void ArenaEnvironment::observe(engine::Observation& obs) {
  const auto& o = sim_.sense();
  obs.sensors.resize(8);
  for (Index i = 0; i < 8; ++i) obs.sensors[i] = o.distance[static_cast<std::size_t>(i)];
  obs.cues.resize(1);
  const bool shown = steps_ < options_.stimulus_steps;
  obs.cues[0] = shown ? (cue_ == Cue::Left ? options_.stimulus : -options_.stimulus) : 0.0;
  obs.forced_action.reset();
  if (shown) obs.forced_action = 1;  // slowly forward
}

void ArenaEnvironment::reset(std::uint64_t seed, engine::Observation& first) {
  Rng rng(derive_seed(seed, {kCueAndStart}));
  const bool left = rng.uniform(0.0, 1.0) < 0.5;
  cue_ = fixed_cue_ ? *fixed_cue_ : (left ? Cue::Left : Cue::Right);
  const sims::Pose start =
      sims::epuck::sample_start(world_.map(), "start", options_.heading_deg, options_.heading_noise_deg, rng);
  sim_.reset(derive_seed(seed, {kRobot}), start);
  side_ = 0;
  steps_ = 0;
  path_.assign(1, sim_.true_pose());
  observe(first);
}

engine::Transition ArenaEnvironment::step(Index action, engine::Observation& next) {
  using sims::epuck::Primitive;
  if (action < 0 || action > 2) throw InvalidArgument(fmt::format("arena action: {} is not 0, 1 or 2", action));
  const bool stimulus_step = steps_ < options_.stimulus_steps;
  const Primitive p = stimulus_step ? Primitive::SlowForward : sims::epuck::primitive_from_code(static_cast<int>(action) - 1);
  const auto wheels = sims::epuck::primitive_wheels(p);
  engine::Transition tr;
  tr.reward = -1.0;
  tr.tail_reward = -1.0;
  for (int k = 0; k < options_.hold_steps && !tr.done; ++k) {
    const auto out = sim_.step_wheels(wheels);
    const sims::Vec2 at = sim_.true_pose().position();
    if (left_->shape.contains(at)) side_ = -1;
    else if (right_->shape.contains(at)) side_ = +1;
    if (out.collided) {
      tr.done = true;
      tr.outcome = kCollision;
    } else if (goal_->shape.contains(at)) {
      tr.done = true;
      const bool cued = (side_ == -1 && cue_ == Cue::Left) || (side_ == +1 && cue_ == Cue::Right);
      tr.outcome = cued ? (cue_ == Cue::Left ? kGoalLeft : kGoalRight) : kWrongSide;
      if (cued) tr.reward = tr.tail_reward = 0.0;
    }
  }
  ++steps_;
  path_.push_back(sim_.true_pose());
  if (!tr.done && steps_ >= options_.max_steps) {
    tr.done = true;
    tr.outcome = kTimeout;
  }
  if (!tr.done) observe(next);
  return tr;
}

}  // namespace rcnav::experiments::appa
