#include "rcnav/sims/epuck/primitives.hpp"

#include <fmt/format.h>

#include "rcnav/kernels/error.hpp"

namespace rcnav::sims::epuck {

WheelSpeeds primitive_wheels(Primitive p) noexcept {
  switch (p) {
    case Primitive::Left: return {250, 500};
    case Primitive::Forward: return {500, 500};
    case Primitive::Right: return {500, 250};
    case Primitive::SlowForward: return {250, 250};
  }
  return {};
}

std::string_view primitive_name(Primitive p) noexcept {
  switch (p) {
    case Primitive::Left: return "left";
    case Primitive::Forward: return "forward";
    case Primitive::Right: return "right";
    case Primitive::SlowForward: return "slow forward";
  }
  return "forward";
}

Primitive primitive_from_code(int a) {
  switch (a) {
    case -1: return Primitive::Left;
    case 0: return Primitive::Forward;
    case 1: return Primitive::Right;
    default: throw InvalidArgument(fmt::format("motor primitive code must be -1, 0 or 1, got {}", a));
  }
}

int primitive_code(Primitive p) {
  return p == Primitive::Left ? -1 : p == Primitive::Right ? 1 : 0;
}

PrimitiveController::PrimitiveController(const EpuckModel& model, Chooser choose, int hold_steps)
    : model_(model), choose_(std::move(choose)), hold_steps_(hold_steps) {
  if (!choose_) throw InvalidArgument("PrimitiveController: the chooser is empty");
  if (hold_steps < 1) throw InvalidArgument(fmt::format("PrimitiveController hold_steps must be >= 1, got {}", hold_steps));
}

void PrimitiveController::reset(std::uint64_t) {
  left_in_hold_ = 0;
  current_ = Primitive::Forward;
  decisions_ = 0;
}

Action PrimitiveController::act(const Observation& obs) {
  if (left_in_hold_ == 0) {
    current_ = choose_(obs, decisions_++);
    left_in_hold_ = hold_steps_;
  }
  --left_in_hold_;
  return wheels_to_action(model_, primitive_wheels(current_));
}

Pose sample_start(const MapSpec& map, std::string_view region, double heading_deg, double heading_noise_deg, Rng& rng) {
  const RegionSpec* r = map.find_region(region);
  if (!r) throw InvalidArgument(fmt::format("map '{}' has no [[region]] named '{}'", map.name, region));
  if (!(heading_noise_deg >= 0)) throw InvalidArgument(fmt::format("heading noise must be >= 0 degrees, got {}", heading_noise_deg));
  const Box b = r->shape.bounds();
  const double x = rng.uniform(b.lo.x, b.hi.x), y = rng.uniform(b.lo.y, b.hi.y);
  return {x, y, wrap_angle(deg2rad(heading_deg + rng.uniform(0.0, heading_noise_deg)))};
}

}  // namespace rcnav::sims::epuck
