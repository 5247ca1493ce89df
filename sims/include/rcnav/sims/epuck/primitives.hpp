#pragma once
// The motor primitives of Appendix A (A.2.2): forward (500/500 steps/s), left (250/500) and
// right (500/250), each held for 11 control steps (704 ms with the 64 ms step of the
// epuck4/turretA models), plus the slow forward motion of the 2.1 s stimulus period, whose
// speed the thesis does not give (rcnav: 250/250 steps/s). Each execution differs because of
// slip (EpuckOptions::slip_noise), as in Fig. A.4.
#include <cstdint>
#include <functional>
#include <string_view>

#include "rcnav/kernels/random.hpp"
#include "rcnav/sims/controller.hpp"
#include "rcnav/sims/epuck/drive.hpp"
#include "rcnav/sims/map.hpp"

namespace rcnav::sims::epuck {

enum class Primitive { Left, Forward, Right, SlowForward };

WheelSpeeds primitive_wheels(Primitive p) noexcept;
std::string_view primitive_name(Primitive p) noexcept;
// The RL action code of A.3.1, a in {-1, 0, 1}: -1 = left, 0 = forward, +1 = right (the
// thesis leaves the mapping open). InvalidArgument for any other code.
Primitive primitive_from_code(int a);
int primitive_code(Primitive p);  // inverse; SlowForward -> 0

// Holds each chosen primitive for `hold_steps` control steps. `choose` is called at the
// first step and then every hold_steps steps with the observation of that step and the
// index of the decision (0, 1, ...); an RL agent plugs in here.
class PrimitiveController final : public Controller {
 public:
  using Chooser = std::function<Primitive(const Observation&, std::int64_t decision)>;
  PrimitiveController(const EpuckModel& model, Chooser choose, int hold_steps = 11);
  void reset(std::uint64_t seed) override;
  Action act(const Observation& obs) override;

  Primitive current() const noexcept { return current_; }
  std::int64_t decisions() const noexcept { return decisions_; }

 private:
  EpuckModel model_;
  Chooser choose_;
  int hold_steps_;
  int left_in_hold_ = 0;
  Primitive current_ = Primitive::Forward;
  std::int64_t decisions_ = 0;
};

// A start pose drawn uniformly in the bounding box of the map's [[region]] `region`, heading
// heading_deg plus a uniform angle in [0, heading_noise_deg] (Appendix A: the "start" region,
// South = -90 degrees, noise 1.2 degrees). InvalidArgument for an unknown region.
Pose sample_start(const MapSpec& map, std::string_view region, double heading_deg, double heading_noise_deg, Rng& rng);

}  // namespace rcnav::sims::epuck
