#pragma once
// Braitenberg vehicles: wheel speeds that are a linear (affine) function of the sensor
// readings (thesis 5.3.2). With p_i = 1 - reading_i the proximity seen by sensor i (0 =
// nothing within range, 1 = touching),
//   left wheel  = bias_left  + sum_i to_left[i]  * p_i      (steps/s)
//   right wheel = bias_right + sum_i to_right[i] * p_i
// then the model's wheel limits apply.
//
// The Left attractor "avoids obstacles more intensely at the left side than at the right
// side": its left-side sensors push it away strongly while a bias curves it to the left, so
// that it keeps obstacles on its left at a distance and is drawn into openings on its left:
// in a room it circulates clockwise and leaves by the first door clockwise from where it
// came in. The Right attractor is its mirror image (counter-clockwise). The coefficients are
// rcnav's (the thesis gives none), found by a search over the 18 routes of E4 and E5 with the
// e-puck 3 (range [5, 80] cm, +-300 steps/s); docs/epuck.md gives the search and its results.
#include <span>
#include <vector>

#include "rcnav/sims/controller.hpp"
#include "rcnav/sims/epuck/drive.hpp"
#include "rcnav/sims/epuck/model.hpp"

namespace rcnav::sims::epuck {

struct Braitenberg {
  double bias_left = 0.0, bias_right = 0.0;  // steps/s
  std::vector<double> to_left, to_right;     // steps/s per unit proximity, one per sensor
  void validate(int sensors) const;
};

// The same vehicle with left and right exchanged (sensor i becomes the sensor at -angle_i).
Braitenberg mirror(const Braitenberg& b, const EpuckModel& model);
// Parameters of the Left attractor in (v, omega) terms (cm/s and rad/s per unit proximity of
// the sensor at the named angle; the Right attractor mirrors them):
//   v     = v0 - front_slow * (p(+18) + p(-18))
//   omega = omega0 - left90 * p(+90) - left45 * p(+45) - front * (p(+18) + p(-18))
//           + right45 * p(-45) + right90 * p(-90)
struct AttractorGains {
  double v0 = 3.5;
  double omega0 = 0.24;
  double left90 = 0.22;
  double left45 = 0.28;
  double front = 0.085;
  double right45 = 0.0;
  double right90 = 0.16;
  double front_slow = 1.75;
};
Braitenberg left_attractor(const EpuckModel& model, const AttractorGains& gains = {});
Braitenberg right_attractor(const EpuckModel& model, const AttractorGains& gains = {});

// The vehicle whose forward speed (cm/s) and turn rate (rad/s, + = left) are
//   v = v0 + sum_i v_gain[i] * p_i,   omega = omega0 + sum_i omega_gain[i] * p_i
// (the same affine map, written in the terms the attractors are designed in).
Braitenberg braitenberg_from_motion(const EpuckModel& model, double v0, double omega0, std::span<const double> v_gain,
                                    std::span<const double> omega_gain);

// Wheel speeds of vehicle b for the readings `distance` (before the model's limits).
WheelSpeeds braitenberg_wheels(const Braitenberg& b, std::span<const double> distance) noexcept;

class BraitenbergController final : public Controller {
 public:
  BraitenbergController(const EpuckModel& model, Braitenberg vehicle);
  Action act(const Observation& obs) override;

 private:
  EpuckModel model_;
  Braitenberg vehicle_;
};

}  // namespace rcnav::sims::epuck
