#pragma once
// The e-puck in a world: ODE rigid-body physics (default) or an ideal differential drive
// (kinematic mode), behind the robot-independent RobotSim interface, so that the rollouts,
// scripts, recordings and controllers of sims/ drive it like SINAR.
//
// Physics mode (one ODE world and collision spaces per EpuckSim): a chassis body with two
// motorised wheel hinges (velocity motors, bounded torque), two frictionless ball supports,
// wheel-floor contacts with Coulomb friction (so wheels slip when pushing or accelerating
// hard) and a collision circle of body_radius against the walls, which are vertical boxes
// 1 um thick on the map's wall segments. Sensors are ODE rays at sensor height against the
// static-wall space (dSpaceCollide2). The step is integrated with ODE's exact
// (Dantzig LCP) stepper dWorldStep in substeps of at most physics_dt: it is deterministic,
// whereas dWorldQuickStep shuffles constraints with ODE's global, thread-shared random seed.
//
// Kinematic mode: exact arc integration of the wheel speeds; a move whose swept circle would
// touch a wall counts as a collision and keeps only its part along the wall (the body slides,
// the wheels slip), or none when that too is blocked; the heading still turns. It shares
// the sensor model and noise code with the physics mode, casting rays with World::cast.
//
// Stochastic slip (both modes): each wheel's speed is multiplied by (1 + slip_noise * N(0,1)),
// drawn anew every control step, standing in for the floor irregularities and wheel slippage
// that make the thesis's motor primitives stochastic (A.2.2).
//
// Real e-puck stand-in (Variant::Real): 200 ms steps, staggered sensor reading in 4 pairs
// while moving, wheel limits +-[15, 385] steps/s, and pose() reporting an overhead-camera
// estimate with Gaussian noise. It is a simulation of that robot's quirks, not a real robot.
//
// Determinism: ODE is deterministic for the same sequence of calls; every random draw comes
// from this object's Rng streams: derive_seed(seed, {1}) world, {2} sensor noise, {3} slip,
// {4} camera. The same seed gives the same trajectory in any thread and with any number of
// threads (each thread that steps an EpuckSim gets ODE's per-thread data automatically, and
// each ODE world its own threading implementation: ODE's shared default is not thread-safe).
#include <cstdint>
#include <memory>
#include <vector>

#include "rcnav/kernels/random.hpp"
#include "rcnav/sims/epuck/drive.hpp"
#include "rcnav/sims/epuck/model.hpp"
#include "rcnav/sims/robot_sim.hpp"

namespace rcnav::sims::epuck {

namespace detail {
class OdeScene;  // ODE world, bodies and collision spaces of one robot (src/epuck/ode_scene.hpp)
}

enum class Dynamics { Physics, Kinematic };
enum class Sensing {
  Auto,       // ODE rays in physics mode, World::cast in kinematic mode
  OdeRays,    // physics mode only
  WorldCast,  // the exact 2D ray cast of world.hpp (sees every visible thing of the World)
};

struct PhysicsOptions {
  double physics_dt = 0.032;     // s, longest ODE substep (docs/epuck.md: 32 ms is accurate with dWorldStep)
  double wheel_friction = 1.0;   // Coulomb mu of rubber tyres on the floor
  double wall_friction = 0.1;    // mu between the body and the walls
  double motor_torque = 0.02;    // N m, torque limit of each wheel's velocity motor
  double contact_erp = 0.2;      // contact error reduction (fraction of penetration fixed per step)
  double contact_cfm = 1e-5;     // contact softness (constraint force mixing)
  double wall_height = 25.0;     // cm
  void validate() const;
};

struct EpuckOptions {
  EpuckModel model = epuck_model(Variant::Epuck2);
  Dynamics dynamics = Dynamics::Physics;
  Sensing sensing = Sensing::Auto;
  PhysicsOptions physics;
  double slip_noise = 0.03;   // relative std of each wheel's speed per control step (0 = none)
  bool sensor_noise = true;   // false: noise-free readings whatever the model's IR noise
  void validate() const;
};

// A robot for one rollout. Not copyable; movable. Construction and reset throw
// InvalidArgument for a map that is not in centimetres, a start pose that overlaps a wall,
// or (physics mode) a map with blinkers, movers or targets, which it does not simulate.
class EpuckSim final : public RobotSim {
 public:
  // Starts at the map's [start] pose.
  EpuckSim(std::shared_ptr<const WorldGeometry> geometry, EpuckOptions options, std::uint64_t seed);
  EpuckSim(std::shared_ptr<const WorldGeometry> geometry, EpuckOptions options, std::uint64_t seed, const Pose& start);
  ~EpuckSim() override;
  EpuckSim(EpuckSim&&) noexcept;
  EpuckSim& operator=(EpuckSim&&) noexcept;
  EpuckSim(const EpuckSim&) = delete;
  EpuckSim& operator=(const EpuckSim&) = delete;

  // New run: world back to its initial state, robot at rest at `start`, counters cleared.
  void reset(std::uint64_t seed, const Pose& start) override;
  void reset(std::uint64_t seed);

  // RobotSim. The Action is converted with action_to_wheels (drive.hpp); hold = wheels 0.
  const Observation& sense() override;
  StepOutcome step(const Action& action, bool hold) override;
  void teleport(const Pose& pose) override;
  Pose pose() const override;  // camera estimate for the real stand-in, else the true pose
  const World& world() const override { return world_; }
  World& world() override { return world_; }
  const RaySensorArray& sensors() const override { return sensor_array_; }
  bool has_colour() const override { return false; }
  double body_radius() const override { return options_.model.body_radius; }
  std::int64_t steps() const override { return steps_; }
  Action last_applied() const override { return wheels_to_action(options_.model, applied_); }

  // Drives one step with wheel speeds (steps/s) instead of an Action.
  StepOutcome step_wheels(WheelSpeeds wheels, bool hold = false);
  // Wheel speeds that moved the robot in the last step (after limits and slip noise).
  WheelSpeeds applied_wheels() const noexcept { return applied_; }
  Pose true_pose() const noexcept { return pose_; }
  // Noise-free distance (cm) from sensor i's mount point to the nearest wall along its ray
  // at the current pose, +infinity when nothing lies within max_range.
  double raw_distance(int i) const;
  const EpuckOptions& options() const noexcept { return options_; }
  std::int64_t collisions() const noexcept { return collisions_; }

 private:
  void check_free(const Pose& p, const char* what) const;
  void place(const Pose& p);
  void cast_all(const Pose& p, double* out_cm) const;
  void cast_group(const Pose& p, int group, double* out_cm) const;
  Pose camera(const Pose& p);
  bool use_ode_rays() const noexcept;

  EpuckOptions options_;
  World world_;
  RaySensorArray sensor_array_;
  std::unique_ptr<detail::OdeScene> scene_;  // physics mode only
  std::vector<RaySensor> rays_;              // ir.rays rays per sensor, sensor by sensor
  mutable std::vector<double> ray_raw_;      // their distances during a cast
  Rng sensor_rng_{0}, slip_rng_{0}, camera_rng_{0};
  Pose pose_, seen_pose_;
  WheelSpeeds applied_;
  std::vector<double> raw_, distance_;  // raw_: distances captured while moving (staggered reading)
  bool raw_valid_ = false;
  Observation obs_;
  std::int64_t steps_ = 0, collisions_ = 0;
  bool collided_ = false, captured_ = false;
};

}  // namespace rcnav::sims::epuck
