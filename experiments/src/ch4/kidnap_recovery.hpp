#pragma once
// ch4.kidnap.S6's recovery measure: after a kidnapping at step `from`, the first step from which
// the predicted location is correct for `confirm` consecutive steps, and the true and predicted
// locations the robot passes until then.
#include <string>
#include <vector>

#include "rcnav/experiments/result.hpp"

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

// The detector's ordinary lapses, as a yardstick for a kidnap's recovery: from the first step of
// every error run (pred != truth after a correct step, or at step 0) that lies outside every
// kidnap episode [kidnaps[i], episode_ends[i]), the steps until the prediction is correct for
// `confirm` consecutive steps, measured up to the next kidnap (or the end of the run). A run that
// never confirms counts its whole window (a lower bound).
std::vector<double> ordinary_recovery_steps(const std::vector<int>& truth, const std::vector<int>& pred,
                                            const std::vector<long>& kidnaps, const std::vector<long>& episode_ends,
                                            long confirm);

// Quantile of the ordinary recovery steps a kidnap's recovery must not exceed.
inline constexpr double kOrdinaryQuantile = 0.95;
// Fewest ordinary error runs that make a yardstick.
inline constexpr std::size_t kMinOrdinaryRuns = 5;

// "the detector recovers after every kidnapping": every kidnap recovers (steps >= 0), and within
// the kOrdinaryQuantile quantile of the detector's ordinary recovery steps (so the kidnap costs
// no more than the detector's ordinary lapses); fewer than kMinOrdinaryRuns ordinary runs fails.
Claim kidnap_recovery_claim(const std::vector<long>& kidnap_steps, const std::vector<double>& ordinary, long confirm);

}  // namespace rcnav::experiments::ch4
