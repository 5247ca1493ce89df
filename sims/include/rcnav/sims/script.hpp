#pragma once
// Scripted interventions during a run, applied at the start of a given step (before the
// robot senses): kidnapping (teleport, chapters 4 and 5), switching the behaviour input
// (chapter 3), holding the robot still for k steps (behaviour switches, T-maze warm-up),
// showing or hiding a named map object (the T-maze sign).
#include <cstdint>
#include <string>
#include <vector>

#include "rcnav/sims/geometry.hpp"

namespace rcnav::sims {

class RobotSim;

struct ScriptAction {
  enum class Kind { Teleport, Hold, SetBehaviour, ShowObject, HideObject };
  std::int64_t step = 0;
  Kind kind = Kind::Hold;
  Pose pose;          // Teleport
  int steps = 0;      // Hold: the robot stays still for steps [step, step + steps)
  double value = 0;   // SetBehaviour
  std::string name;   // ShowObject / HideObject
};

class Script {
 public:
  Script& teleport(std::int64_t step, const Pose& pose);
  Script& hold(std::int64_t step, int steps);
  Script& set_behaviour(std::int64_t step, double value);
  Script& show_object(std::int64_t step, std::string name);
  Script& hide_object(std::int64_t step, std::string name);

  // Actions in step order (insertion order within a step).
  const std::vector<ScriptAction>& actions() const noexcept { return actions_; }
  bool empty() const noexcept { return actions_.empty(); }

 private:
  Script& add(ScriptAction a);
  std::vector<ScriptAction> actions_;
};

// Walks a Script alongside a run.
class ScriptCursor {
 public:
  explicit ScriptCursor(const Script* script) : script_(script) {}
  // Applies every action scheduled for `step` to `sim`; returns whether the robot is held
  // during this step.
  bool apply(std::int64_t step, RobotSim& sim);

 private:
  const Script* script_;
  std::size_t next_ = 0;
  std::int64_t hold_until_ = -1;  // exclusive
};

}  // namespace rcnav::sims
