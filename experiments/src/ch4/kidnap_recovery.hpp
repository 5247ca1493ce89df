#pragma once
// ch4.kidnap.S6's recovery measure: after a kidnapping at step `from`, the first step from which
// the predicted location is correct for `confirm` consecutive steps, and the true and predicted
// locations the robot passes until then.
#include <vector>

namespace rcnav::experiments::ch4 {

struct Recovery {
  long steps = -1;                 // steps from the kidnap to the first confirmed correct prediction; -1 = never
  std::vector<int> passed;         // true locations in [from, end), run-length compressed
  std::vector<int> predicted;      // predicted locations meanwhile (run-length compressed)
  long end = 0;                    // step of recovery (or of the window end)
};

// Over steps [from, until) of the per-step true and predicted location labels.
Recovery recovery(const std::vector<int>& truth, const std::vector<int>& pred, long from, long until, long confirm);

// Locations passed before the prediction is correct: the location changes before the recovery
// step, 0 when the prediction is correct from the kidnap on (nothing passed).
long locations_passed(const Recovery& r);

}  // namespace rcnav::experiments::ch4
