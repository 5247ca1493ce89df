#pragma once
// The delayed-response T-maze (thesis 3.3): the layout read from a T-maze map, the success
// rule, the rule driver that generates the training runs, and one-call episodes.
//
// Rule driver (thesis: "go from the initial position until the T-junction, then turn slowly
// to the left arm if the light sign was at the left side previously"). A scripted teacher
// with privileged knowledge of its pose and of the sign side:
//   corridor: speed corridor_speed, steering toward north and the corridor's centre line
//             (turn = heading_gain * (desired heading - heading), desired heading leaning
//             toward the centre by atan(offset / centring_length));
//   junction: once its centre enters the "junction" region it turns toward the sign's side
//             at turn_rate_deg per step, at turn_speed;
//   arm:      when its heading is within arm_tolerance_deg of the arm's direction, it drives
//             along the arm at corridor_speed, steering like in the corridor.
// Its speeds and turning rate were tuned with the maps so that runs last 26.3 (maze A) and
// 34.9 (maze B) steps on average, as in the thesis, with the thesis's actuator noise.
#include <cstdint>

#include "rcnav/kernels/random.hpp"
#include "rcnav/sims/controller.hpp"
#include "rcnav/sims/map.hpp"
#include "rcnav/sims/recording.hpp"
#include "rcnav/sims/robot_sim.hpp"
#include "rcnav/sims/script.hpp"

namespace rcnav::sims::sinar {

enum class Side { Left, Right };
std::string_view side_name(Side s) noexcept;

// Geometry the driver and the success rule need, from the map's regions "corridor",
// "junction", "left_arm" and "right_arm" (InvalidArgument naming the missing one).
struct TmazeLayout {
  double corridor_left = 0.0;   // x of the main corridor's left wall (success line for Left)
  double corridor_right = 0.0;  // x of its right wall (success line for Right)
  double junction_y = 0.0;      // y where the cross bar begins
  Box left_arm, right_arm;
  static TmazeLayout from_map(const MapSpec& map);
  double corridor_centre() const noexcept { return 0.5 * (corridor_left + corridor_right); }
};

// Thesis success rule: the final position lies in the inner part of the correct arm, i.e.
// past the main corridor's wall on that side (x < corridor_left for Left).
bool tmaze_success(const TmazeLayout& layout, Side side, Vec2 final_position) noexcept;

struct TmazeDriverOptions {
  double corridor_speed = 14.0;  // d.u. per step
  double turn_speed = 3.0;       // d.u. per step while turning at the junction
  double turn_rate_deg = 4.5;    // degrees per step while turning ("slowly")
  double heading_gain = 0.5;     // fraction of the heading error corrected per step
  double centring_length = 40.0; // d.u.: lean of the desired heading toward the centre line
  double arm_tolerance_deg = 10.0;
  void validate() const;
};

class TmazeDriver final : public Controller {
 public:
  TmazeDriver(TmazeLayout layout, Side side, TmazeDriverOptions options = {});
  void reset(std::uint64_t seed) override;
  Action act(const Observation& obs) override;

 private:
  enum class Phase { Corridor, Turning, Arm };
  TmazeLayout layout_;
  Side side_;
  TmazeDriverOptions options_;
  Phase phase_ = Phase::Corridor;
};

// How an episode starts (thesis 3.3.2).
struct TmazeEpisodeOptions {
  double start_jitter = 10.0;        // d.u.: uniform offset in [-j, j] added to x and to y
  double heading_jitter_deg = 15.0;  // uniform offset in [-j, j] added to the map's start heading
  int warmup = 20;                   // still steps at the start (reservoir warm-up)
  void validate() const;
};

// A random start pose drawn from `rng`, and the script of an episode: hold for the warm-up
// and show the sign of `side` ("sign_left" / "sign_right") from step 0.
Pose tmaze_start(const MapSpec& map, const TmazeEpisodeOptions& options, Rng& rng);
Script tmaze_script(Side side, const TmazeEpisodeOptions& options);

struct TmazeRun {
  Recording recording;  // warm-up steps included (marked held)
  bool success = false;
  int steps = 0;        // steps after the warm-up
};

// One episode: resets `sim` (seed, random start from derive_seed(seed, {4})), runs
// `controller` (reset with derive_seed(seed, {5})) for warmup + max_steps steps, or until
// the robot enters the correct arm when stop_at_goal (the rule driver's data runs).
TmazeRun run_tmaze_episode(RobotSim& sim, Controller& controller, Side side, std::uint64_t seed, int max_steps,
                           bool stop_at_goal, const TmazeEpisodeOptions& options = {});

}  // namespace rcnav::sims::sinar
