#include "rcnav/sims/sinar/reactive.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "rcnav/kernels/error.hpp"

namespace rcnav::sims::sinar {

void ReactiveOptions::validate() const {
  const auto require = [](bool ok, const char* field, double v, const char* rule) {
    if (!ok) throw InvalidArgument(fmt::format("reactive controller option {} must be {}, got {}", field, rule, v));
  };
  require(std::isfinite(open_gain_deg), "open_gain_deg", open_gain_deg, "finite");
  require(std::isfinite(front_gain_deg), "front_gain_deg", front_gain_deg, "finite");
  require(std::isfinite(near_gain_deg), "near_gain_deg", near_gain_deg, "finite");
  require(near_range > 0 && near_range <= 1, "near_range", near_range, "in (0, 1]");
  require(front_range > 0 && front_range <= 1, "front_range", front_range, "in (0, 1]");
  require(front_half_angle_deg >= 0 && front_half_angle_deg <= 90, "front_half_angle_deg", front_half_angle_deg, "in [0, 90]");
  require(std::isfinite(seek_gain), "seek_gain", seek_gain, "finite");
  require(noise_deg >= 0 && std::isfinite(noise_deg), "noise_deg", noise_deg, ">= 0");
  require(wander_deg >= 0 && std::isfinite(wander_deg), "wander_deg", wander_deg, ">= 0");
  require(wander_tau >= 1 && std::isfinite(wander_tau), "wander_tau", wander_tau, ">= 1");
  require(speed >= 0 && std::isfinite(speed), "speed", speed, ">= 0");
  require(filter_steps >= 0 && std::isfinite(filter_steps), "filter_steps", filter_steps, ">= 0");
  require(escape_steps >= 0, "escape_steps", escape_steps, ">= 0");
  require(escape_turn_deg >= 0 && std::isfinite(escape_turn_deg), "escape_turn_deg", escape_turn_deg, ">= 0");
}

ReactiveOptions ee_teacher() {
  ReactiveOptions o;
  o.seek_targets = false;
  return o;
}

ReactiveOptions ts_teacher() { return ReactiveOptions{}; }

ReactiveOptions explorer() {
  ReactiveOptions o;
  o.wander_deg = 0.5;
  o.noise_deg = 1.5;
  o.filter_steps = 10.0;
  return o;
}

ReactiveController::ReactiveController(const RaySensorArray& sensors, ReactiveOptions options) : options_(options) {
  options_.validate();
  for (int i = 0; i < sensors.size(); ++i) {
    const double a = sensors.sensors()[static_cast<std::size_t>(i)].angle;
    sin_.push_back(std::sin(a));
    angle_deg_.push_back(rad2deg(a));
    sin_sum_ += std::abs(std::sin(a));
    if (std::abs(rad2deg(a)) <= options_.front_half_angle_deg + 1e-9) front_.push_back(i);
  }
}

void ReactiveController::reset(std::uint64_t seed) {
  rng_ = Rng(seed);
  wander_ = 0.0;
  side_ = rng_.sign();
  primed_ = false;
  escape_left_ = 0;
}

Action ReactiveController::act(const Observation& obs) {
  const std::size_t n = obs.distance.size();
  if (n != sin_.size())
    throw InvalidArgument(fmt::format("reactive controller built for {} sensors got {} readings", sin_.size(), n));
  const bool colours = obs.colour.size() == n;
  // Readings the rule uses: raw, or smoothed (exponential moving average).
  if (options_.filter_steps > 0) {
    const double a = primed_ ? 1.0 / (1.0 + options_.filter_steps) : 1.0;
    dist_.resize(n);
    code_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      dist_[i] += a * (obs.distance[i] - dist_[i]);
      if (colours) code_[i] += a * (obs.colour[i] - code_[i]);
    }
    primed_ = true;
  } else {
    dist_.assign(obs.distance.begin(), obs.distance.end());
    if (colours) code_.assign(obs.colour.begin(), obs.colour.end());
  }
  const std::vector<double>& dist = dist_;
  // Yellow readings, classified once (codes within 1/6 of yellow's 2/3).
  yellow_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    yellow_[i] = colours && dist[i] < 1.0 && std::abs(code_[i] - colour_code(Colour::Yellow)) < 1.0 / 6.0;
  const auto yellow = [&](std::size_t i) { return yellow_[i] != 0; };
  // The nearest target seen, if seeking.
  int target = -1;
  if (options_.seek_targets)
    for (std::size_t i = 0; i < n; ++i)
      if (yellow(i) && (target < 0 || dist[i] < dist[static_cast<std::size_t>(target)])) target = static_cast<int>(i);
  const double target_d = target >= 0 ? dist[static_cast<std::size_t>(target)] : 1.0;
  // Obstacle readings: a seeker ignores targets, and anything beyond the target it heads for.
  const auto obstacle = [&](std::size_t i) {
    const double d = dist[i];
    if (options_.seek_targets && yellow(i)) return 1.0;
    if (target >= 0 && d > target_d) return 1.0;
    return d;
  };
  double open = 0.0, near = 0.0, front = 1.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = obstacle(i);
    open += sin_[i] * d;
    const double w = std::max(0.0, 1.0 - d / options_.near_range);
    near += sin_[i] * w * w;
  }
  for (int i : front_) front = std::min(front, obstacle(static_cast<std::size_t>(i)));
  if (sin_sum_ > 0) open /= sin_sum_;
  // Keep the side chosen for a dead end until the way is clearly more open on the other side.
  if (std::abs(open) > 0.05) side_ = open > 0 ? 1.0 : -1.0;

  const double block = std::max(0.0, 1.0 - front / options_.front_range);
  double turn = target >= 0 ? options_.seek_gain * angle_deg_[static_cast<std::size_t>(target)] : options_.open_gain_deg * open;
  turn += -options_.near_gain_deg * near + options_.front_gain_deg * side_ * block * block;
  if (obs.collided && options_.escape_steps > 0) {
    escape_left_ = options_.escape_steps;
    escape_dir_ = std::abs(near) > 1e-3 ? (near > 0 ? -1.0 : 1.0) : side_;
  }
  terms_.escaping = escape_left_ > 0;
  if (escape_left_ > 0) {
    --escape_left_;
    turn = escape_dir_ * options_.escape_turn_deg;
  }
  if (options_.wander_deg > 0) {
    // Ornstein-Uhlenbeck with stationary std wander_deg.
    const double a = std::exp(-1.0 / options_.wander_tau);
    wander_ = a * wander_ + options_.wander_deg * std::sqrt(1.0 - a * a) * rng_.normal();
    turn += wander_;
  }
  if (options_.noise_deg > 0) turn += options_.noise_deg * rng_.normal();
  terms_.open = open;
  terms_.near = near;
  terms_.front = front;
  terms_.target = target;
  terms_.turn = turn;
  return {turn, options_.speed};
}

}  // namespace rcnav::sims::sinar
