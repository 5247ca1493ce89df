#include "rcnav/sims/sinar/tmaze.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "rcnav/kernels/error.hpp"
#include "rcnav/sims/rollout.hpp"

namespace rcnav::sims::sinar {

std::string_view side_name(Side s) noexcept { return s == Side::Left ? "left" : "right"; }

TmazeLayout TmazeLayout::from_map(const MapSpec& map) {
  const auto region = [&](const char* name) {
    const RegionSpec* r = map.find_region(name);
    if (!r) throw InvalidArgument(fmt::format("map '{}' is not a T-maze: it has no [[region]] named '{}'", map.name, name));
    return r->shape.bounds();
  };
  TmazeLayout l;
  const Box corridor = region("corridor");
  l.corridor_left = corridor.lo.x;
  l.corridor_right = corridor.hi.x;
  l.junction_y = region("junction").lo.y;
  l.left_arm = region("left_arm");
  l.right_arm = region("right_arm");
  return l;
}

bool tmaze_success(const TmazeLayout& layout, Side side, Vec2 p) noexcept {
  return side == Side::Left ? p.x < layout.corridor_left : p.x > layout.corridor_right;
}

void TmazeDriverOptions::validate() const {
  const auto require = [](bool ok, const char* field, double v, const char* rule) {
    if (!ok) throw InvalidArgument(fmt::format("T-maze driver option {} must be {}, got {}", field, rule, v));
  };
  require(corridor_speed >= 0, "corridor_speed", corridor_speed, ">= 0");
  require(turn_speed >= 0, "turn_speed", turn_speed, ">= 0");
  require(turn_rate_deg > 0, "turn_rate_deg", turn_rate_deg, "> 0");
  require(heading_gain > 0 && heading_gain <= 1, "heading_gain", heading_gain, "in (0, 1]");
  require(centring_length > 0, "centring_length", centring_length, "> 0");
  require(arm_tolerance_deg > 0, "arm_tolerance_deg", arm_tolerance_deg, "> 0");
}

TmazeDriver::TmazeDriver(TmazeLayout layout, Side side, TmazeDriverOptions options)
    : layout_(layout), side_(side), options_(options) {
  options_.validate();
}

void TmazeDriver::reset(std::uint64_t) { phase_ = Phase::Corridor; }

Action TmazeDriver::act(const Observation& obs) {
  const Pose& p = obs.pose;
  const double arm_heading = side_ == Side::Left ? std::numbers::pi : 0.0;
  if (phase_ == Phase::Corridor && p.y >= layout_.junction_y) phase_ = Phase::Turning;
  if (phase_ == Phase::Turning && std::abs(wrap_angle(p.heading - arm_heading)) <= deg2rad(options_.arm_tolerance_deg))
    phase_ = Phase::Arm;

  // Heading that follows the centre line of the current corridor.
  const auto steer = [&](double along, double offset) {
    const double desired = along - std::atan(offset / options_.centring_length);
    return rad2deg(options_.heading_gain * wrap_angle(desired - p.heading));
  };
  switch (phase_) {
    case Phase::Corridor:
      // Offset measured to the right of the direction of travel (north): x - centre.
      return {steer(0.5 * std::numbers::pi, -(p.x - layout_.corridor_centre())), options_.corridor_speed};
    case Phase::Turning:
      return {side_ == Side::Left ? options_.turn_rate_deg : -options_.turn_rate_deg, options_.turn_speed};
    case Phase::Arm: {
      const Box& arm = side_ == Side::Left ? layout_.left_arm : layout_.right_arm;
      const double centre_y = 0.5 * (arm.lo.y + arm.hi.y);
      // Leaning toward the arm's centre line: left of travel is +y when going east.
      const double offset = side_ == Side::Left ? -(p.y - centre_y) : (p.y - centre_y);
      return {steer(arm_heading, offset), options_.corridor_speed};
    }
  }
  return {};
}

void TmazeEpisodeOptions::validate() const {
  if (!(start_jitter >= 0)) throw InvalidArgument(fmt::format("T-maze start_jitter must be >= 0, got {}", start_jitter));
  if (!(heading_jitter_deg >= 0))
    throw InvalidArgument(fmt::format("T-maze heading_jitter_deg must be >= 0, got {}", heading_jitter_deg));
  if (warmup < 0) throw InvalidArgument(fmt::format("T-maze warmup must be >= 0, got {}", warmup));
}

Pose tmaze_start(const MapSpec& map, const TmazeEpisodeOptions& o, Rng& rng) {
  o.validate();
  Pose p = map.start;
  p.x += rng.uniform(-o.start_jitter, o.start_jitter);
  p.y += rng.uniform(-o.start_jitter, o.start_jitter);
  p.heading += deg2rad(rng.uniform(-o.heading_jitter_deg, o.heading_jitter_deg));
  return p;
}

Script tmaze_script(Side side, const TmazeEpisodeOptions& o) {
  o.validate();
  Script s;
  s.show_object(0, side == Side::Left ? "sign_left" : "sign_right");
  s.hide_object(0, side == Side::Left ? "sign_right" : "sign_left");
  if (o.warmup > 0) s.hold(0, o.warmup);
  return s;
}

TmazeRun run_tmaze_episode(RobotSim& sim, Controller& controller, Side side, std::uint64_t seed, int max_steps,
                           bool stop_at_goal, const TmazeEpisodeOptions& options) {
  if (max_steps < 0) throw InvalidArgument(fmt::format("T-maze max_steps must be >= 0, got {}", max_steps));
  const MapSpec& map = sim.world().spec();
  const TmazeLayout layout = TmazeLayout::from_map(map);
  Rng rng(derive_seed(seed, {4}));
  sim.reset(seed, tmaze_start(map, options, rng));
  controller.reset(derive_seed(seed, {5}));
  RolloutOptions ro;
  ro.steps = options.warmup + max_steps;
  if (stop_at_goal)
    ro.stop = [&](const RobotSim& s, const Observation&) { return tmaze_success(layout, side, s.pose().position()); };
  TmazeRun run;
  run.recording = run_rollout(sim, controller, ro, tmaze_script(side, options));
  run.steps = static_cast<int>(run.recording.size()) - options.warmup;
  run.success = tmaze_success(layout, side, sim.pose().position());
  return run;
}

}  // namespace rcnav::sims::sinar
