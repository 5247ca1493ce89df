#pragma once
// Small statistics behind the claim checks of several chapters.
#include <vector>

namespace rcnav::experiments {

// 1-based ranks of v; tied values share their average rank.
std::vector<double> average_ranks(const std::vector<double>& v);

// Spearman's rank correlation of x and y: Pearson's correlation of their average ranks. NaN when
// the lengths differ, fewer than 2 pairs, or either side is constant.
double spearman_rho(const std::vector<double>& x, const std::vector<double>& y);

// The q-quantile (q in [0, 1]) of v by linear interpolation between order statistics; NaN for
// an empty v.
double quantile(std::vector<double> v, double q);

}  // namespace rcnav::experiments
