#include "rcnav/sims/epuck/waypoint.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "rcnav/kernels/error.hpp"
#include "rcnav/sims/epuck/drive.hpp"

namespace rcnav::sims::epuck {

void WaypointOptions::validate() const {
  const auto positive = [](double v, const char* f) {
    if (!(v > 0 && std::isfinite(v))) throw InvalidArgument(fmt::format("waypoint option {} must be > 0, got {}", f, v));
  };
  positive(speed, "speed");
  positive(reach, "reach");
  positive(turn_gain, "turn_gain");
  positive(max_turn_rate, "max_turn_rate");
  if (!(turn_in_place_deg > 0 && turn_in_place_deg <= 180))
    throw InvalidArgument(fmt::format("waypoint option turn_in_place_deg must be in (0, 180], got {}", turn_in_place_deg));
}

WaypointFollower::WaypointFollower(const EpuckModel& model, PathGraph paths, WaypointOptions options)
    : model_(model), paths_(std::move(paths)), options_(options) {
  options_.validate();
  if (paths_.empty()) throw InvalidArgument("WaypointFollower: the path graph is empty (the world has no [paths])");
}

void WaypointFollower::reset(std::uint64_t seed) {
  rng_ = Rng(seed);
  target_ = previous_ = -1;
  reached_ = 0;
}

int WaypointFollower::target_label() const noexcept {
  return target_ < 0 ? 0 : paths_.nodes[static_cast<std::size_t>(target_)].label;
}

int WaypointFollower::previous_label() const noexcept {
  return previous_ < 0 ? 0 : paths_.nodes[static_cast<std::size_t>(previous_)].label;
}

int WaypointFollower::choose_next(int at, int from) {
  const PathNode& n = paths_.nodes[static_cast<std::size_t>(at)];
  // Options: every neighbour at a `reverse` node or when starting, else all but the one we
  // came from; a dead end leaves only the way back.
  int options[16];
  int count = 0;
  for (int j : n.next)
    if ((n.reverse || j != from) && count < 16) options[count++] = j;
  if (count == 0) return n.next.front();
  return options[rng_.below(static_cast<std::uint64_t>(count))];
}

Action WaypointFollower::act(const Observation& obs) {
  const Vec2 p = obs.pose.position();
  if (target_ < 0) target_ = paths_.nearest(p);
  for (int guard = 0; guard < 4 && norm(paths_.nodes[static_cast<std::size_t>(target_)].at - p) < options_.reach; ++guard) {
    const int next = choose_next(target_, previous_);
    previous_ = target_;
    target_ = next;
    ++reached_;
  }
  const PathNode& goal = paths_.nodes[static_cast<std::size_t>(target_)];
  const Vec2 to = goal.at - p;
  const double e = wrap_angle(std::atan2(to.y, to.x) - obs.pose.heading);
  const double speed = goal.speed > 0 ? goal.speed : options_.speed;
  const double omega = std::clamp(options_.turn_gain * e, -options_.max_turn_rate, options_.max_turn_rate);
  const double v = std::fabs(e) > deg2rad(options_.turn_in_place_deg) ? 0.0 : speed * std::cos(e);
  return wheels_to_action(model_, wheels_for(model_, v, omega));
}

}  // namespace rcnav::sims::epuck
