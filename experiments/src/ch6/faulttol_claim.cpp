#include "ch6/faulttol_claim.hpp"

#include <cmath>

#include <fmt/format.h>

namespace rcnav::experiments::ch6 {

Claim fault_tolerance_claim(const std::vector<int>& ks, const std::vector<double>& rc, const std::vector<double>& grc,
                            const FaultToleranceRule& rule) {
  bool works = false;
  std::string base = "no k = 0 in faults.broken_counts";
  bool ok = true, any = false;
  std::string curves;
  for (std::size_t i = 0; i < ks.size() && i < rc.size() && i < grc.size(); ++i) {
    if (ks[i] == 0) {
      works = rc[i] < rule.working_nmse && grc[i] < rule.working_nmse;
      base = fmt::format("k=0: RC NMSE {:.3f}, GRC NMSE {:.3f}", rc[i], grc[i]);
    }
    if (ks[i] < rule.from_k) continue;
    const double ratio = grc[i] / rc[i];
    ok = ok && std::isfinite(ratio) && ratio <= rule.max_ratio;
    any = true;
    curves += fmt::format("; k={}: GRC/RC = {:.3f}", ks[i], ratio);
  }
  return {fmt::format("GRC's error stays well below plain RC's as k grows (GRC <= {} x RC for k >= {})", rule.max_ratio,
                      rule.from_k),
          works && ok && any,
          fmt::format("{}{} (pass: both NMSEs below {:g} at k = 0, a working estimator, and GRC/RC <= {:g} at every "
                      "k >= {})",
                      base, curves, rule.working_nmse, rule.max_ratio, rule.from_k)};
}

}  // namespace rcnav::experiments::ch6
