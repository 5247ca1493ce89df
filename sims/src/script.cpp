#include "rcnav/sims/script.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "rcnav/kernels/error.hpp"
#include "rcnav/sims/robot_sim.hpp"

namespace rcnav::sims {

Script& Script::add(ScriptAction a) {
  if (a.step < 0) throw InvalidArgument(fmt::format("script action at step {}: steps must be >= 0", a.step));
  // Keep the list sorted by step, stable for equal steps.
  const auto pos = std::upper_bound(actions_.begin(), actions_.end(), a.step,
                                    [](std::int64_t s, const ScriptAction& x) { return s < x.step; });
  actions_.insert(pos, std::move(a));
  return *this;
}

Script& Script::teleport(std::int64_t step, const Pose& pose) {
  ScriptAction a;
  a.step = step;
  a.kind = ScriptAction::Kind::Teleport;
  a.pose = pose;
  return add(std::move(a));
}

Script& Script::hold(std::int64_t step, int steps) {
  if (steps < 0) throw InvalidArgument(fmt::format("script hold at step {}: steps must be >= 0, got {}", step, steps));
  ScriptAction a;
  a.step = step;
  a.kind = ScriptAction::Kind::Hold;
  a.steps = steps;
  return add(std::move(a));
}

Script& Script::set_behaviour(std::int64_t step, double value) {
  ScriptAction a;
  a.step = step;
  a.kind = ScriptAction::Kind::SetBehaviour;
  a.value = value;
  return add(std::move(a));
}

Script& Script::show_object(std::int64_t step, std::string name) {
  ScriptAction a;
  a.step = step;
  a.kind = ScriptAction::Kind::ShowObject;
  a.name = std::move(name);
  return add(std::move(a));
}

Script& Script::hide_object(std::int64_t step, std::string name) {
  ScriptAction a;
  a.step = step;
  a.kind = ScriptAction::Kind::HideObject;
  a.name = std::move(name);
  return add(std::move(a));
}

bool ScriptCursor::apply(std::int64_t step, RobotSim& sim) {
  if (script_) {
    const auto& acts = script_->actions();
    // Actions scheduled before `step` (a run that started late) are applied now, in order.
    while (next_ < acts.size() && acts[next_].step <= step) {
      const ScriptAction& a = acts[next_++];
      switch (a.kind) {
        case ScriptAction::Kind::Teleport: sim.teleport(a.pose); break;
        case ScriptAction::Kind::Hold: hold_until_ = std::max(hold_until_, a.step + a.steps); break;
        case ScriptAction::Kind::SetBehaviour: sim.set_behaviour(a.value); break;
        case ScriptAction::Kind::ShowObject: sim.world().set_object_visible(a.name, true); break;
        case ScriptAction::Kind::HideObject: sim.world().set_object_visible(a.name, false); break;
      }
    }
  }
  return step < hold_until_;
}

}  // namespace rcnav::sims
