#pragma once
// One robot in one copy of a world: the robot-independent interface that rollouts, scripts
// and recordings work with. SINAR (sinar/robot.hpp) implements it with kinematics; the
// e-puck on ODE physics implements the same interface.
#include <cstdint>

#include "rcnav/sims/controller.hpp"
#include "rcnav/sims/sensors.hpp"
#include "rcnav/sims/world.hpp"

namespace rcnav::sims {

// What happened during one step.
struct StepOutcome {
  bool collided = false;  // the move was blocked (the robot stepped back and turned)
  int captured = -1;      // index of the target captured, -1 if none
};

class RobotSim {
 public:
  virtual ~RobotSim() = default;

  // Starts a new run: the world back to its initial state (seeded by `seed`), the robot at
  // `start`, counters cleared. InvalidArgument if the robot would overlap an obstacle.
  virtual void reset(std::uint64_t seed, const Pose& start) = 0;

  // Reads the sensors at the current state (drawing sensor noise) and returns the
  // observation; its spans stay valid until the next call.
  virtual const Observation& sense() = 0;
  // Applies `action` (the robot stays still when `hold`), handles collisions and captures,
  // and advances the world's dynamic objects by one step.
  virtual StepOutcome step(const Action& action, bool hold) = 0;
  // Puts the robot at `pose` (kidnapping); InvalidArgument if it would overlap an obstacle.
  virtual void teleport(const Pose& pose) = 0;

  virtual Pose pose() const = 0;
  virtual const World& world() const = 0;
  virtual World& world() = 0;
  virtual const RaySensorArray& sensors() const = 0;
  virtual bool has_colour() const = 0;
  virtual double body_radius() const = 0;
  // Steps taken since the last reset.
  virtual std::int64_t steps() const = 0;
  // The command last applied to the motors, after limits and actuator noise.
  virtual Action last_applied() const = 0;

  // Behaviour-selection input reported in every Observation (chapter 3).
  void set_behaviour(double value) noexcept { behaviour_ = value; }
  double behaviour() const noexcept { return behaviour_; }

 protected:
  double behaviour_ = 0.0;
};

}  // namespace rcnav::sims
