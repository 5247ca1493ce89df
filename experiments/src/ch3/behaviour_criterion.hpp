#pragma once
// "Correct behaviour" of a RECNA test run (Table 3.3, last column). The thesis counts the runs
// "which have resulted in correctly performing the selected behaviors for all three events of
// behavior switching" without saying how a behaviour was judged; rcnav's criterion, applied
// to each period that follows a switch (the still hold excluded):
//   TS selected: at least ts_min_captures target captures,
//   EE selected: at most ee_max_captures captures (EE avoids targets),
//   both:        at most max_collisions collisions.
// A run is correct when every post-switch period is.
#include <cstdint>
#include <vector>

#include "rcnav/sims/recording.hpp"

namespace rcnav::experiments::ch3 {

struct BehaviourCriterion {
  int ts_min_captures = 2;
  int ee_max_captures = 0;
  int max_collisions = 5;
  void validate() const;  // InvalidArgument naming the field
};

// When the selector changes during a test: switches at switch_every, 2 switch_every, ...
// below `steps`; each followed by `hold_steps` still steps.
struct SwitchSchedule {
  std::int64_t steps = 20000;
  std::int64_t switch_every = 5000;
  int hold_steps = 15;
  int first_behaviour = 0;  // 0 = EE, 1 = TS
  void validate() const;
  std::vector<std::int64_t> switch_steps() const;
  int behaviour_at(std::int64_t step) const;  // selector value in force at `step`
};

struct PeriodVerdict {
  std::int64_t begin = 0, end = 0;  // steps [begin, end) judged (after the hold)
  int behaviour = 0;
  int captures = 0, collisions = 0;
  bool correct = false;
};

// Verdicts of the periods after each switch, in order.
std::vector<PeriodVerdict> judge_periods(const sims::Recording& rec, const SwitchSchedule& schedule,
                                         const BehaviourCriterion& criterion);
bool all_correct(const std::vector<PeriodVerdict>& periods);

}  // namespace rcnav::experiments::ch3
