#pragma once
// The real e-puck's data-collection controller (thesis 4.2.1.3, B.2.3; E3): wall following
// that switches between the left and the right wall with probability tau per second
// (tau = 0.03 in the thesis), so that the robot reverses its direction of travel, may circle
// inside a room (an ellipse-like arc) until it meets a wall on its new side, and stays in a
// room for a random time.
//
// rcnav's control law (the thesis gives no gains), on the normalised IR readings turned back
// into distances d_i (cm) with the robot's IR model; s = +1 when following the left wall:
//   wall  w = min(d(+-90 deg), d(+-45 deg) * cos 45)  on the followed side
//   front f = min(d(-18), d(+18)) * cos 18
//   f < front_stop:           turn in place away from the wall side
//   d(+-45) < front_stop, or the last step collided (a wall's end caught between two
//   sensors' beams): turn in place away from the nearer +-45 degree reading
//   wall seen (w < max_range): omega = s * (gain * (w - set_distance) - align_gain * (d90 - d45 * cos 45))
//   no wall seen:             arc toward the side, omega = s * speed / search_radius
// with the forward speed reduced near obstacles ahead. Sensors are found by their angles
// (the e-puck layout of model.hpp). Switching draws from the controller's own Rng: the
// probability per step is 1 - (1 - tau)^dt.
#include <cstdint>

#include "rcnav/kernels/random.hpp"
#include "rcnav/sims/controller.hpp"
#include "rcnav/sims/epuck/model.hpp"

namespace rcnav::sims::epuck {

struct WallFollowerOptions {
  double tau = 0.03;            // probability of switching sides per second
  double speed = 4.0;           // cm/s
  double set_distance = 6.0;    // cm from the side sensors to the followed wall
  double gain = 0.12;           // rad/s per cm of distance error
  double align_gain = 0.08;     // rad/s per cm of the 90/45-degree disagreement
  double max_turn_rate = 1.2;   // rad/s
  double front_stop = 5.0;      // cm: turn in place when an obstacle is this close ahead
  double front_slow = 12.0;     // cm: slow down from here
  double search_radius = 18.0;  // cm: arc radius while no wall is seen on the followed side
  bool start_left = false;      // side followed first
  void validate() const;
};

class WallFollower final : public Controller {
 public:
  WallFollower(const EpuckModel& model, WallFollowerOptions options = {});
  void reset(std::uint64_t seed) override;
  Action act(const Observation& obs) override;

  bool following_left() const noexcept { return left_; }
  std::int64_t switches() const noexcept { return switches_; }

 private:
  double distance(const Observation& obs, int sensor) const noexcept;  // cm, +inf when saturated

  EpuckModel model_;
  WallFollowerOptions options_;
  int side_[2][2];  // [left=1/right=0][90, 45 degrees] sensor indices
  int front_[2];    // the +-18 degree sensors
  double switch_probability_ = 0.0;
  Rng rng_{0};
  bool left_ = false;
  std::int64_t switches_ = 0;
};

// Index of the sensor of `model` whose angle is nearest to `degrees`.
int sensor_near(const EpuckModel& model, double degrees) noexcept;

}  // namespace rcnav::sims::epuck
