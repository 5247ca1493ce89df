#include "rcnav/sims/epuck/wall_follower.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "rcnav/kernels/error.hpp"
#include "rcnav/sims/epuck/drive.hpp"

namespace rcnav::sims::epuck {

void WallFollowerOptions::validate() const {
  const auto check = [](bool ok, const char* f, double v, const char* rule) {
    if (!ok) throw InvalidArgument(fmt::format("wall follower option {} must be {}, got {}", f, rule, v));
  };
  check(tau >= 0 && tau <= 1, "tau", tau, "in [0, 1]");
  check(speed > 0 && std::isfinite(speed), "speed", speed, "> 0");
  check(set_distance >= 0 && std::isfinite(set_distance), "set_distance", set_distance, ">= 0");
  check(gain >= 0 && std::isfinite(gain), "gain", gain, ">= 0");
  check(align_gain >= 0 && std::isfinite(align_gain), "align_gain", align_gain, ">= 0");
  check(max_turn_rate > 0 && std::isfinite(max_turn_rate), "max_turn_rate", max_turn_rate, "> 0");
  check(front_stop >= 0 && std::isfinite(front_stop), "front_stop", front_stop, ">= 0");
  check(front_slow > front_stop && std::isfinite(front_slow), "front_slow", front_slow, "> front_stop");
  check(search_radius > 0 && std::isfinite(search_radius), "search_radius", search_radius, "> 0");
}

int sensor_near(const EpuckModel& model, double degrees) noexcept {
  int best = 0;
  double best_e = 1e300;
  for (std::size_t i = 0; i < model.sensors.size(); ++i) {
    const double e = std::fabs(wrap_angle(model.sensors[i].angle - deg2rad(degrees)));
    if (e < best_e) {
      best_e = e;
      best = static_cast<int>(i);
    }
  }
  return best;
}

WallFollower::WallFollower(const EpuckModel& model, WallFollowerOptions options) : model_(model), options_(options) {
  model_.validate();
  options_.validate();
  side_[1][0] = sensor_near(model_, 90);
  side_[1][1] = sensor_near(model_, 45);
  side_[0][0] = sensor_near(model_, -90);
  side_[0][1] = sensor_near(model_, -45);
  front_[0] = sensor_near(model_, -18);
  front_[1] = sensor_near(model_, 18);
  switch_probability_ = 1.0 - std::pow(1.0 - options_.tau, model_.control_dt);
}

void WallFollower::reset(std::uint64_t seed) {
  rng_ = Rng(seed);
  left_ = options_.start_left;
  switches_ = 0;
}

double WallFollower::distance(const Observation& obs, int sensor) const noexcept {
  const double r = obs.distance[static_cast<std::size_t>(sensor)];
  if (r >= 1.0) return std::numeric_limits<double>::infinity();
  return model_.ir.min_range + r * (model_.ir.max_range - model_.ir.min_range);
}

Action WallFollower::act(const Observation& obs) {
  if (switch_probability_ > 0 && rng_.uniform() < switch_probability_) {
    left_ = !left_;
    ++switches_;
  }
  const WallFollowerOptions& o = options_;
  const double s = left_ ? 1.0 : -1.0;
  const double c45 = std::cos(deg2rad(45.0));
  const double d90 = distance(obs, side_[left_][0]), d45 = distance(obs, side_[left_][1]);
  const double wall = std::min(d90, d45 * c45);
  const double front = std::min(distance(obs, front_[0]), distance(obs, front_[1])) * std::cos(deg2rad(18.0));
  // Something within front_stop at +-45 degrees (a door jamb, a corner): turn in place away
  // from it. A round body turning about its centre never pushes into what it touches.
  const double fl = distance(obs, side_[1][1]), fr = distance(obs, side_[0][1]);
  double v = o.speed, omega;
  if (front < o.front_stop) {
    v = 0.0;
    omega = -s * o.max_turn_rate;
  } else if (std::min(fl, fr) < o.front_stop || obs.collided) {
    v = 0.0;
    omega = fl < fr ? -o.max_turn_rate : o.max_turn_rate;
  } else {
    if (std::isfinite(wall)) {
      const double align = std::isfinite(d90) && std::isfinite(d45) ? d90 - d45 * c45 : 0.0;
      omega = s * (o.gain * (wall - o.set_distance) - o.align_gain * align);
    } else {
      omega = s * o.speed / o.search_radius;
    }
    if (front < o.front_slow) {
      v *= (front - o.front_stop) / (o.front_slow - o.front_stop);
      omega -= s * o.max_turn_rate * (1.0 - (front - o.front_stop) / (o.front_slow - o.front_stop));
    }
    omega = std::clamp(omega, -o.max_turn_rate, o.max_turn_rate);
  }
  return wheels_to_action(model_, limit_wheels(model_, wheels_for(model_, v, omega)));
}

}  // namespace rcnav::sims::epuck
