#pragma once
// The claim check of ch6.faulttol.S5 (Fig. 6.11), apart from the experiment so a test can feed it.
#include <cstdint>
#include <vector>

#include "rcnav/experiments/result.hpp"

namespace rcnav::experiments::ch6 {

struct FaultToleranceRule {
  double max_ratio = 0.5;     // "well below": GRC's mean NMSE at most this times RC's ...
  std::int64_t from_k = 2;    // ... at every k >= from_k
  double working_nmse = 0.5;  // ... and both estimators work with no broken sensor (k = 0 NMSE below this)
};

// "GRC's error stays well below plain RC's as k grows": ks[i] broken sensors gave mean test NMSE
// rc[i] and grc[i]. A GRC that degrades less is only a claim about a working estimator, so k = 0
// must be in ks with both NMSEs below rule.working_nmse; then GRC <= max_ratio x RC at every
// k >= from_k (at least one such k).
Claim fault_tolerance_claim(const std::vector<int>& ks, const std::vector<double>& rc, const std::vector<double>& grc,
                            const FaultToleranceRule& rule);

}  // namespace rcnav::experiments::ch6
