#pragma once
// The closed loop between a robot and whatever drives it: teachers, scripted drivers, or a
// trained echo state network (plugged in by experiments/, which this layer never includes).
//
// Each step the simulator senses, hands the Observation to the controller, and applies the
// returned Action. A BatchController drives R robots at once, so that an ESN can advance R
// reservoirs with one batched step.
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "rcnav/sims/geometry.hpp"

namespace rcnav::sims {

struct Observation {
  std::span<const double> distance;  // normalised distance readings in [0, 1] (sensors.hpp)
  std::span<const double> colour;    // colour codes in [0, 1] (colour.hpp); empty if the robot has none
  // Ground truth, for teachers, scripted drivers and recording. A learner (an ESN) must
  // not read it: it is not a sensor of the robot.
  Pose pose;
  std::int64_t step = 0;    // steps since the start of the run
  double behaviour = 0.0;   // behaviour-selection input (chapter 3: 0 = EE, 1 = TS), set by scripts
  bool collided = false;    // the previous step ended in a collision
  bool captured = false;    // the previous step captured a target
  bool held = false;        // the robot is held still this step: its action will be ignored
};

// Motor command of one step, robot-independent: a change of heading and a distance to travel.
// SINAR uses both directly (Table B.1); a differential-drive robot maps them to its wheels.
struct Action {
  double turn_deg = 0.0;  // direction adjustment, degrees; + = counter-clockwise (left)
  double speed = 0.0;     // distance per step in map units; ignored by constant-speed robots
};

class Controller {
 public:
  virtual ~Controller() = default;
  // Called at the start of every run; a controller draws all its randomness from `seed`.
  virtual void reset(std::uint64_t seed) { (void)seed; }
  virtual Action act(const Observation& obs) = 0;
};

class BatchController {
 public:
  virtual ~BatchController() = default;
  // seeds[r] is the seed of robot r's run.
  virtual void reset(std::span<const std::uint64_t> seeds) { (void)seeds; }
  // actions[r] = the command for the robot that observed obs[r]; both spans have R entries.
  virtual void act(std::span<const Observation> obs, std::span<Action> actions) = 0;
};

// A Controller from a function (stateless drivers, tests).
class FunctionController final : public Controller {
 public:
  explicit FunctionController(std::function<Action(const Observation&)> f) : f_(std::move(f)) {}
  Action act(const Observation& obs) override { return f_(obs); }

 private:
  std::function<Action(const Observation&)> f_;
};

// R independent Controllers seen as one BatchController (teachers in batched rollouts).
class ControllerBatch final : public BatchController {
 public:
  explicit ControllerBatch(std::vector<std::unique_ptr<Controller>> controllers);
  // R copies made by `make` (called R times, in order).
  ControllerBatch(std::size_t batch, const std::function<std::unique_ptr<Controller>()>& make);
  void reset(std::span<const std::uint64_t> seeds) override;
  void act(std::span<const Observation> obs, std::span<Action> actions) override;
  std::size_t size() const noexcept { return controllers_.size(); }
  Controller& operator[](std::size_t r) { return *controllers_[r]; }

 private:
  std::vector<std::unique_ptr<Controller>> controllers_;
};

}  // namespace rcnav::sims
