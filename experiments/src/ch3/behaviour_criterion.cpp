#include "behaviour_criterion.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "rcnav/kernels/error.hpp"

namespace rcnav::experiments::ch3 {

void BehaviourCriterion::validate() const {
  if (ts_min_captures < 0) throw InvalidArgument(fmt::format("criterion.ts_min_captures: {} must be >= 0", ts_min_captures));
  if (ee_max_captures < 0) throw InvalidArgument(fmt::format("criterion.ee_max_captures: {} must be >= 0", ee_max_captures));
  if (max_collisions < 0) throw InvalidArgument(fmt::format("criterion.max_collisions: {} must be >= 0", max_collisions));
}

void SwitchSchedule::validate() const {
  if (steps < 1) throw InvalidArgument(fmt::format("test.steps: {} must be >= 1", steps));
  if (switch_every < 1) throw InvalidArgument(fmt::format("test.switch_every: {} must be >= 1", switch_every));
  if (hold_steps < 0 || hold_steps >= switch_every)
    throw InvalidArgument(fmt::format("test.hold_steps: {} must be in [0, test.switch_every)", hold_steps));
  if (first_behaviour != 0 && first_behaviour != 1)
    throw InvalidArgument(fmt::format("test.first_behaviour: {} must be 0 (EE) or 1 (TS)", first_behaviour));
}

std::vector<std::int64_t> SwitchSchedule::switch_steps() const {
  std::vector<std::int64_t> s;
  for (std::int64_t t = switch_every; t < steps; t += switch_every) s.push_back(t);
  return s;
}

int SwitchSchedule::behaviour_at(std::int64_t step) const {
  const std::int64_t k = step / switch_every;
  return static_cast<int>((first_behaviour + k) % 2);
}

std::vector<PeriodVerdict> judge_periods(const sims::Recording& rec, const SwitchSchedule& schedule,
                                         const BehaviourCriterion& criterion) {
  std::vector<PeriodVerdict> out;
  const auto T = static_cast<std::int64_t>(rec.size());
  for (std::int64_t s : schedule.switch_steps()) {
    PeriodVerdict v;
    v.begin = std::min(T, s + schedule.hold_steps);
    v.end = std::min(T, s + schedule.switch_every);
    v.behaviour = schedule.behaviour_at(s);
    for (std::int64_t t = v.begin; t < v.end; ++t) {
      v.captures += rec.capture()[static_cast<std::size_t>(t)] > 0 ? 1 : 0;
      v.collisions += rec.collision()[static_cast<std::size_t>(t)] ? 1 : 0;
    }
    const bool captures_ok =
        v.behaviour == 1 ? v.captures >= criterion.ts_min_captures : v.captures <= criterion.ee_max_captures;
    v.correct = v.end > v.begin && captures_ok && v.collisions <= criterion.max_collisions;
    out.push_back(v);
  }
  return out;
}

bool all_correct(const std::vector<PeriodVerdict>& periods) {
  return !periods.empty() && std::all_of(periods.begin(), periods.end(), [](const PeriodVerdict& p) { return p.correct; });
}

}  // namespace rcnav::experiments::ch3
