#pragma once
// A data-generating (teacher) controller of the SINAR experiments (chapters 4, 6, 7): a reactive explorer that
// avoids obstacles and is attracted by the visible (yellow) target, standing in for the
// thesis's "SINAR controller" (an INASY network trained by reinforcement learning, whose
// weights are not published; the thesis says any reactive controller would do, Sec. 4.4.3.1).
//
// It is a teacher, not a learner: it reads noise-free ray hits of the robot's own sensor fan
// (RaySensorArray::hit) so that its trajectories stay smooth even with the N(0, 60 d.u.)
// sensor noise of Table 4.1, while the recorded (and learned-from) readings stay noisy.
//
// Per step, with d_i the clean distance of sensor i at angle a_i and p_i = max(0, 1 - d_i / safe):
//   avoid  = avoid_gain * (sum_{a_i < 0} p_i w_i - sum_{a_i > 0} p_i w_i) + a front term that
//            turns towards the freer side; w_i = cos(a_i) favours frontal sensors
//   target = target_gain * bearing of the yellow hits (mean angle), faded by (1 - max p_i)
//   wander = AR(1) noise: w <- c w + sqrt(1 - c^2) * wander_std * N(0, 1)
//   turn   = clamp(avoid + target + wander, -max_turn, max_turn)
#include <cstdint>

#include "rcnav/kernels/random.hpp"
#include "rcnav/sims/controller.hpp"
#include "rcnav/sims/robot_sim.hpp"

namespace rcnav::sims::sinar {

struct ExplorerOptions {
  double safe_distance = 60.0;   // d.u.: obstacles nearer than this repel
  double avoid_gain_deg = 25.0;  // degrees of turn per unit of weighted proximity
  double target_gain = 0.5;      // fraction of the target bearing turned per step
  bool seek_targets = true;      // attracted by visible targets (S3-S7 all have some)
  double wander_std_deg = 3.0;   // std of the correlated random turn
  double wander_corr = 0.95;     // AR(1) coefficient of the random turn
  double max_turn_deg = 15.0;    // SINAR's limit
  void validate() const;         // InvalidArgument naming the field
};

class ExplorerController final : public sims::Controller {
 public:
  // `robot` is read (its clean ray hits) at every act(); it must outlive the controller.
  ExplorerController(const sims::RobotSim& robot, ExplorerOptions options);
  void reset(std::uint64_t seed) override;
  sims::Action act(const sims::Observation& obs) override;

 private:
  const sims::RobotSim* robot_;
  ExplorerOptions o_;
  Rng rng_{1};
  double wander_ = 0.0;
  double last_turn_ = 0.0;
};

}  // namespace rcnav::sims::sinar
