#include "rcnav/sims/epuck/braitenberg.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>

#include "rcnav/kernels/error.hpp"
#include "rcnav/sims/epuck/wall_follower.hpp"

namespace rcnav::sims::epuck {

void Braitenberg::validate(int sensors) const {
  if (static_cast<int>(to_left.size()) != sensors || static_cast<int>(to_right.size()) != sensors)
    throw InvalidArgument(fmt::format("Braitenberg vehicle has {} and {} sensor weights for a robot with {} sensors",
                                      to_left.size(), to_right.size(), sensors));
  for (double w : to_left)
    if (!std::isfinite(w)) throw InvalidArgument(fmt::format("Braitenberg weight must be finite, got {}", w));
  for (double w : to_right)
    if (!std::isfinite(w)) throw InvalidArgument(fmt::format("Braitenberg weight must be finite, got {}", w));
  if (!std::isfinite(bias_left) || !std::isfinite(bias_right))
    throw InvalidArgument(fmt::format("Braitenberg biases must be finite, got {} and {}", bias_left, bias_right));
}

Braitenberg mirror(const Braitenberg& b, const EpuckModel& model) {
  const std::size_t n = model.sensors.size();
  b.validate(static_cast<int>(n));
  Braitenberg m;
  m.bias_left = b.bias_right;
  m.bias_right = b.bias_left;
  m.to_left.assign(n, 0.0);
  m.to_right.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto j = static_cast<std::size_t>(sensor_near(model, -rad2deg(model.sensors[i].angle)));
    m.to_left[j] = b.to_right[i];
    m.to_right[j] = b.to_left[i];
  }
  return m;
}

Braitenberg braitenberg_from_motion(const EpuckModel& model, double v0, double omega0, std::span<const double> v_gain,
                                    std::span<const double> omega_gain) {
  const std::size_t n = model.sensors.size();
  if (v_gain.size() != n || omega_gain.size() != n)
    throw InvalidArgument(fmt::format("Braitenberg gains: {} and {} values for {} sensors", v_gain.size(), omega_gain.size(), n));
  const auto wheels = [&](double v, double omega) { return wheels_for(model, v, omega); };
  Braitenberg b;
  const WheelSpeeds w0 = wheels(v0, omega0);
  b.bias_left = w0.left;
  b.bias_right = w0.right;
  for (std::size_t i = 0; i < n; ++i) {
    const WheelSpeeds w = wheels(v_gain[i], omega_gain[i]);
    b.to_left.push_back(w.left);
    b.to_right.push_back(w.right);
  }
  return b;
}

Braitenberg left_attractor(const EpuckModel& model, const AttractorGains& g) {
  // Designed in (v, omega) terms for the sensors at -18, -45, -90, -142, 142, 90, 45, 18 deg:
  // a left bias (omega0) balanced by repulsion from the left side; a wall ahead or close on
  // the front-left turns it right and slows it down.
  std::vector<double> v_gain(model.sensors.size(), 0.0), omega_gain(model.sensors.size(), 0.0);
  const auto at = [&](double deg) { return static_cast<std::size_t>(sensor_near(model, deg)); };
  omega_gain[at(90)] = -g.left90;
  omega_gain[at(45)] = -g.left45;
  omega_gain[at(18)] = -g.front;
  omega_gain[at(-18)] = -g.front;
  omega_gain[at(-45)] = g.right45;
  omega_gain[at(-90)] = g.right90;
  v_gain[at(18)] = -g.front_slow;
  v_gain[at(-18)] = -g.front_slow;
  return braitenberg_from_motion(model, g.v0, g.omega0, v_gain, omega_gain);
}

Braitenberg right_attractor(const EpuckModel& model, const AttractorGains& gains) {
  return mirror(left_attractor(model, gains), model);
}

WheelSpeeds braitenberg_wheels(const Braitenberg& b, std::span<const double> distance) noexcept {
  WheelSpeeds w{b.bias_left, b.bias_right};
  for (std::size_t i = 0; i < distance.size() && i < b.to_left.size(); ++i) {
    const double p = 1.0 - distance[i];
    w.left += b.to_left[i] * p;
    w.right += b.to_right[i] * p;
  }
  return w;
}

BraitenbergController::BraitenbergController(const EpuckModel& model, Braitenberg vehicle)
    : model_(model), vehicle_(std::move(vehicle)) {
  model_.validate();
  vehicle_.validate(static_cast<int>(model_.sensors.size()));
}

Action BraitenbergController::act(const Observation& obs) {
  return wheels_to_action(model_, limit_wheels(model_, braitenberg_wheels(vehicle_, obs.distance)));
}

}  // namespace rcnav::sims::epuck
