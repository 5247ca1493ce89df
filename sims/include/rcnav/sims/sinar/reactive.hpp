#pragma once
// Reactive teachers that replace the thesis's INASY controllers (REPRODUCTION.md 3.2: "the
// specific controller is not critical"): a Braitenberg-style sensory-motor rule over the
// distance and colour sensors, with noise on its output like a learned teacher's.
//
// Each step, with d_i the distance reading and a_i the angle of sensor i (+ = left):
//   open   = sum_i sin(a_i) d_i / sum_i |sin(a_i)|           > 0: more room on the left
//   front  = min d_i over the sensors within front_half_angle of straight ahead
//   near   = sum_i sin(a_i) max(0, 1 - d_i / near_range)^2
//   turn   = open_gain * open                                  follow corridors, keep centred
//          - near_gain * near                                  keep off walls and corners close by
//          + front_gain * side * max(0, 1 - front / front_range)^2   turn away from what is ahead
//          + wander + N(0, noise_deg)
// where side is the sign of `open` (a persistent random side when open is near 0, e.g. in a
// dead end) and wander is a slowly varying bias (Ornstein-Uhlenbeck, std wander_deg,
// correlation time wander_tau steps) that makes trajectories differ from loop to loop.
//   EE (explore):        yellow targets count as obstacles like blue ones: it avoids them.
//   TS (target seeking): yellow readings are ignored as obstacles; when a target is seen the
//                        open term is replaced by seek_gain * (angle of the nearest yellow
//                        reading), and only obstacles nearer than that target repel.
// Colour classes are read from the (noisy) colour codes; robots without colour sensors see
// no targets. The same rule with wander and TS mode is the explorer of chapters 4, 6, 7.
// After a collision (Observation::collided) it escapes: for escape_steps steps it turns at
// escape_turn_deg per step away from the nearest obstacles (toward `side` if unclear).
// With heavy sensor noise (Table 4.1: N(0, 60 d.u.)) the rule runs on readings smoothed by
// an exponential moving average over filter_steps steps (0 = raw readings); the robot's
// recorded readings stay raw.
#include <cstdint>
#include <vector>

#include "rcnav/kernels/random.hpp"
#include "rcnav/sims/controller.hpp"
#include "rcnav/sims/sensors.hpp"

namespace rcnav::sims::sinar {

struct ReactiveOptions {
  bool seek_targets = true;         // TS (true) or EE (false)
  double open_gain_deg = 12.0;
  double front_gain_deg = 15.0;
  double near_gain_deg = 20.0;
  double near_range = 0.1;          // normalised distance under which a wall repels
  double front_range = 0.25;        // normalised distance under which the way ahead counts as blocked
  double front_half_angle_deg = 25.0;
  double seek_gain = 0.6;           // degrees of turn per degree of target bearing
  double noise_deg = 3.0;           // std of the Gaussian noise on the turn command
  double wander_deg = 0.0;          // std of the slow turn bias (0 = none)
  double wander_tau = 300.0;        // its correlation time, steps
  double speed = 0.28;              // commanded speed (used by SINAR 2/3 robots only)
  double filter_steps = 0.0;        // time constant of the reading filter, steps (0 = none)
  int escape_steps = 10;            // steps of turning away after a collision
  double escape_turn_deg = 9.0;
  void validate() const;
};

ReactiveOptions ee_teacher();  // chapter 3 EE: explore, avoid obstacles and targets
ReactiveOptions ts_teacher();  // chapter 3 TS: seek targets, avoid obstacles
ReactiveOptions explorer();    // chapters 4, 6, 7: TS with wander, for S3-S7

// The terms of the rule at the last step, for controllers that build on it.
struct ReactiveTerms {
  double open = 0.0, near = 0.0, front = 1.0;
  int target = -1;        // sensor index of the target sought, -1 if none
  bool escaping = false;  // turning away after a collision
  double turn = 0.0;      // the command returned (degrees)
};

class ReactiveController final : public Controller {
 public:
  ReactiveController(const RaySensorArray& sensors, ReactiveOptions options);
  void reset(std::uint64_t seed) override;
  Action act(const Observation& obs) override;
  const ReactiveOptions& options() const noexcept { return options_; }
  const ReactiveTerms& last_terms() const noexcept { return terms_; }

 private:
  ReactiveOptions options_;
  std::vector<double> sin_, angle_deg_;
  std::vector<int> front_;
  double sin_sum_ = 0.0;
  Rng rng_{0};
  double wander_ = 0.0;
  double side_ = 1.0;
  std::vector<double> dist_, code_;  // filtered readings
  std::vector<std::uint8_t> yellow_;
  bool primed_ = false;
  ReactiveTerms terms_;
  int escape_left_ = 0;
  double escape_dir_ = 1.0;
};

}  // namespace rcnav::sims::sinar
