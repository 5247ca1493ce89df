#pragma once
// Differential-drive kinematics of the e-puck and the mapping between wheel speeds and the
// robot-independent Action of controller.hpp.
//
// An Action is one step's change of heading and distance; a differential-drive robot that
// holds wheel speeds (left, right) for one control step of dt seconds turns by
//   turn  = (v_right - v_left) / axle * dt        (radians, + = left)
// and travels the arc length
//   speed = (v_left + v_right) / 2 * dt           (cm),
// with v = steps/s * cm_per_step. wheels_to_action and action_to_wheels are exact inverses,
// so an ESN trained on wheel speeds and one trained on Actions see the same information.
#include "rcnav/sims/controller.hpp"
#include "rcnav/sims/epuck/model.hpp"
#include "rcnav/sims/geometry.hpp"

namespace rcnav::sims::epuck {

struct WheelSpeeds {
  double left = 0.0;   // steps/s, + = forward
  double right = 0.0;
};

Action wheels_to_action(const EpuckModel& model, WheelSpeeds wheels) noexcept;
WheelSpeeds action_to_wheels(const EpuckModel& model, const Action& action) noexcept;

// Applies the model's wheel limits: |w| clipped to max_wheel_speed, and a nonzero |w| under
// min_wheel_speed rounded to 0 or +-min_wheel_speed, whichever is nearer.
WheelSpeeds limit_wheels(const EpuckModel& model, WheelSpeeds wheels) noexcept;

// Linear wheel speeds in cm/s from steps/s and back.
double wheel_cm_per_s(const EpuckModel& model, double steps_per_s) noexcept;
double wheel_steps_per_s(const EpuckModel& model, double cm_per_s) noexcept;

// Wheel speeds (steps/s) that drive at v cm/s forward while turning at omega rad/s.
WheelSpeeds wheels_for(const EpuckModel& model, double v_cm_s, double omega_rad_s) noexcept;

// Ideal differential drive: the pose after holding linear wheel speeds (cm/s) for dt seconds
// (exact circular arc; a straight line when both are equal).
Pose integrate_arc(const Pose& pose, double v_left, double v_right, double axle, double dt) noexcept;

}  // namespace rcnav::sims::epuck
