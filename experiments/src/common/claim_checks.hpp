#pragma once
// Small statistics behind the claim checks of several chapters.
#include <string>
#include <vector>

#include "rcnav/experiments/result.hpp"

namespace rcnav::experiments {

// 1-based ranks of v; tied values share their average rank.
std::vector<double> average_ranks(const std::vector<double>& v);

// Spearman's rank correlation of x and y: Pearson's correlation of their average ranks. NaN when
// the lengths differ, fewer than 2 pairs, or either side is constant.
double spearman_rho(const std::vector<double>& x, const std::vector<double>& y);

// The q-quantile (q in [0, 1]) of v by linear interpolation between order statistics; NaN for
// an empty v.
double quantile(std::vector<double> v, double q);

// Where the wrong steps of a labelled sequence lie: `near` = within `window` steps of a change
// of the true label (truth[t] != truth[t - 1]).
struct ErrorsNearChanges {
  long window = 0;
  std::size_t steps = 0, wrong = 0, wrong_near = 0, all_near = 0;
};
ErrorsNearChanges errors_near_changes(const std::vector<int>& truth, const std::vector<int>& pred, long window);

// "most errors fall at the label changes": more than half of the wrong steps are near a change,
// and a larger share of the wrong steps than of all steps is (the errors gather there, not just
// the steps). No wrong step passes (nothing contradicts it). `what` names the changes and the
// step unit in the evidence, e.g. "event boundary" and "samples".
Claim errors_gather_claim(const std::string& text, const ErrorsNearChanges& e, const std::string& what,
                          const std::string& unit);

}  // namespace rcnav::experiments
