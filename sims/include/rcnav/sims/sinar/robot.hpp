#pragma once
// The SINAR robot (thesis 3.2.1, Appendix B.1, Tables 3.1, 4.1, B.1): a circular robot with
// N sensor positions spread uniformly over its front from -90 to +90 degrees, each holding a
// distance sensor (range 300 d.u.) and a colour sensor; it turns by at most 15 degrees per
// step and moves either at a constant 0.28 d.u. per step (SINAR 1) or at a commanded speed
// in [0, 17] d.u. per step (SINAR 2 and 3).
//
// Sensor noise levels quoted by the thesis, as std in normalised units (range 300 d.u.):
//   0.01 = N(0, 3 d.u.)  Tables 3.1/B.1, SINAR 1 (the text's "N(0, 0.01)")
//   0.05 = N(0, 15 d.u.) T-maze training, SINAR 2/3 ("5 %"); tests use 0.01 or 0.05
//   0.03 = N(0, 9 d.u.)  chapter 6 map-training figure
//   0.2  = N(0, 60 d.u.) Table 4.1 (chapter 4, and chapters 6/7 reusing its data)
// All are std readings of N(0, s) (REPRODUCTION.md 0.3); the noise is a per-run parameter.
#include <cstdint>
#include <memory>
#include <vector>

#include "rcnav/kernels/random.hpp"
#include "rcnav/sims/robot_sim.hpp"

namespace rcnav::sims::sinar {

enum class SpeedMode {
  Constant,  // SINAR 1: the speed command is ignored, the robot always moves constant_speed
  Actuated,  // SINAR 2/3: speed is an actuator limited to [0, max_speed]
};

struct RobotOptions {
  int sensors = 17;               // sensor positions (17, 3 or 7), -90..+90 degrees
  double range = 300.0;           // distance-sensor range (d.u.), readings saturate beyond it
  double radius = 10.0;           // body radius (d.u.) [UNSPECIFIED in the thesis; rcnav's choice]
  bool colour_sensors = true;     // one colour sensor per position
  SensorNoise noise{0.01, 0.01};  // normalised std on distance and colour readings
  double max_turn_deg = 15.0;     // |direction adjustment| per step
  SpeedMode speed_mode = SpeedMode::Constant;
  double constant_speed = 0.28;   // d.u. per step (SINAR 1, Table 3.1)
  double max_speed = 17.0;        // d.u. per step (SINAR 2/3)
  double turn_noise_deg = 0.0;    // actuator noise std on turning, degrees (T-maze: 2)
  double speed_noise = 0.0;       // actuator noise std on speed, d.u. (T-maze: 0.5)
  // A blocked move (thesis ch. 3 footnote 6: "a step back and a small change on the direction
  // of movement"): the robot backs off by `step_back` along its new heading (if free) and
  // turns by a random angle of magnitude in [collision_turn_deg / 2, collision_turn_deg].
  double step_back = 1.0;
  double collision_turn_deg = 10.0;
  void validate() const;  // InvalidArgument naming the field
};

// Table B.1 / 4.1 presets.
RobotOptions sinar1();     // 17 + 17 sensors, N(0, 3 d.u.), speed 0.28 (chapter 3 RECNA)
RobotOptions sinar2();     // 3 + 3 sensors, N(0, 15 d.u.), speed in [0, 17], T-maze actuator noise
RobotOptions sinar3();     // 7 + 7 sensors, otherwise as sinar2
// 17 sensors, distance noise N(0, 60 d.u.) (Table 4.1), speed 0.28 (chapters 4, 6, 7). Table
// 4.1 lists no colour sensors (those chapters use distances only): their noise stays at
// Table 3.1's 0.01, since 0.2 on codes 1/3 apart would make colours meaningless.
RobotOptions sinar_ch4();

class SinarSim final : public RobotSim {
 public:
  // The robot starts at the map's [start] pose. `seed` feeds three independent streams:
  // world (derive_seed(seed, {1})), sensor noise ({2}) and motor noise ({3}).
  SinarSim(std::shared_ptr<const WorldGeometry> geometry, RobotOptions options, std::uint64_t seed);
  SinarSim(std::shared_ptr<const WorldGeometry> geometry, RobotOptions options, std::uint64_t seed, const Pose& start);

  // New run: world back to its initial state, robot at `start`, counters cleared.
  // InvalidArgument if the robot would overlap a wall or lie outside the map.
  void reset(std::uint64_t seed, const Pose& start) override;
  void reset(std::uint64_t seed);  // at the map's [start] pose

  const Observation& sense() override;
  StepOutcome step(const Action& action, bool hold) override;
  void teleport(const Pose& pose) override;

  Pose pose() const override { return pose_; }
  const World& world() const override { return world_; }
  World& world() override { return world_; }
  const RaySensorArray& sensors() const override { return sensors_; }
  bool has_colour() const override { return options_.colour_sensors; }
  double body_radius() const override { return options_.radius; }
  std::int64_t steps() const override { return steps_; }
  Action last_applied() const override { return applied_; }

  const RobotOptions& options() const noexcept { return options_; }
  std::int64_t collisions() const noexcept { return collisions_; }
  std::int64_t captures() const noexcept { return captures_; }

 private:
  void check_free(const Pose& p, const char* what) const;

  RobotOptions options_;
  World world_;
  RaySensorArray sensors_;
  Rng sensor_rng_, motor_rng_;
  Pose pose_;
  Action applied_;
  std::vector<double> distance_, colour_;
  Observation obs_;
  std::int64_t steps_ = 0, collisions_ = 0, captures_ = 0;
  bool collided_ = false, captured_ = false;
};

}  // namespace rcnav::sims::sinar
