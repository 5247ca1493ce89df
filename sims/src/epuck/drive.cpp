#include "rcnav/sims/epuck/drive.hpp"

#include <algorithm>
#include <cmath>

namespace rcnav::sims::epuck {

double wheel_cm_per_s(const EpuckModel& model, double steps_per_s) noexcept { return steps_per_s * model.cm_per_step(); }

double wheel_steps_per_s(const EpuckModel& model, double cm_per_s) noexcept { return cm_per_s / model.cm_per_step(); }

Action wheels_to_action(const EpuckModel& model, WheelSpeeds wheels) noexcept {
  const double vl = wheel_cm_per_s(model, wheels.left), vr = wheel_cm_per_s(model, wheels.right);
  return {rad2deg((vr - vl) / model.axle_length * model.control_dt), 0.5 * (vl + vr) * model.control_dt};
}

WheelSpeeds action_to_wheels(const EpuckModel& model, const Action& action) noexcept {
  return wheels_for(model, action.speed / model.control_dt, deg2rad(action.turn_deg) / model.control_dt);
}

WheelSpeeds wheels_for(const EpuckModel& model, double v_cm_s, double omega_rad_s) noexcept {
  const double half = 0.5 * omega_rad_s * model.axle_length;
  return {wheel_steps_per_s(model, v_cm_s - half), wheel_steps_per_s(model, v_cm_s + half)};
}

WheelSpeeds limit_wheels(const EpuckModel& model, WheelSpeeds wheels) noexcept {
  const auto one = [&](double w) {
    if (!std::isfinite(w)) return 0.0;
    const double a = std::fabs(w);
    if (a > model.max_wheel_speed) return std::copysign(model.max_wheel_speed, w);
    if (a < model.min_wheel_speed) return a < 0.5 * model.min_wheel_speed ? 0.0 : std::copysign(model.min_wheel_speed, w);
    return w;
  };
  return {one(wheels.left), one(wheels.right)};
}

Pose integrate_arc(const Pose& p, double v_left, double v_right, double axle, double dt) noexcept {
  const double v = 0.5 * (v_left + v_right);
  const double dtheta = (v_right - v_left) / axle * dt;
  Pose out = p;
  if (std::fabs(dtheta) < 1e-9) {
    // Straight line (the arc formula loses precision as the radius grows); the midpoint
    // heading keeps the second-order term of the tiny turn.
    const double h = p.heading + 0.5 * dtheta;
    out.x += v * dt * std::cos(h);
    out.y += v * dt * std::sin(h);
  } else {
    const double radius = v * dt / dtheta;
    out.x += radius * (std::sin(p.heading + dtheta) - std::sin(p.heading));
    out.y -= radius * (std::cos(p.heading + dtheta) - std::cos(p.heading));
  }
  out.heading = wrap_angle(p.heading + dtheta);
  return out;
}

}  // namespace rcnav::sims::epuck
