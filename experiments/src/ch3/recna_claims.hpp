#pragma once
// Claim checks of ch3.recna that are worth testing on their own.
#include <vector>

#include "rcnav/experiments/result.hpp"
#include "rcnav/kernels/types.hpp"

namespace rcnav::experiments::ch3 {

// Largest Spearman rank correlation between n_r and a run's collisions that still counts as
// "more units give fewer collisions" (a clearly falling trend over all sizes, not one pair).
inline constexpr double kCollisionTrendRho = -0.5;

// "more reservoir units give fewer collisions": collisions[i] holds the per-run collisions of
// sizes[i]. Passes when Spearman's rho between n_r and collisions over every run of every size
// is at most kCollisionTrendRho; fewer than 2 sizes, or no variation, fails.
Claim collision_trend_claim(const std::vector<Index>& sizes, const std::vector<std::vector<double>>& collisions);

}  // namespace rcnav::experiments::ch3
