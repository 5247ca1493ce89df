#pragma once
// Claim checks of the ch4 location experiments, apart from them so a test can feed them.
#include <string>

#include "rcnav/experiments/result.hpp"

namespace rcnav::experiments::ch4 {

// "moving obstacles make location detection harder" (Sec. 4.4.5.2: S6mov 81.1 % vs S6): the
// mean test CR with leak in the world with moving obstacles against the static world recorded
// with the same seed and length and scored with the same reservoirs and protocol (`basis` says
// which CRs, for the evidence). Passes when the moving world's CR is lower.
Claim moving_obstacles_claim(const std::string& moving, double moving_cr, const std::string& still, double still_cr,
                             const std::string& basis);

}  // namespace rcnav::experiments::ch4
