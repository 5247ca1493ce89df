#include "ch4/location_claims.hpp"

#include <cmath>

#include <fmt/format.h>

namespace rcnav::experiments::ch4 {

Claim moving_obstacles_claim(const std::string& moving, double moving_cr, const std::string& still, double still_cr,
                             const std::string& basis) {
  return {"moving obstacles make location detection harder (" + moving + " below " + still + ")",
          std::isfinite(moving_cr) && std::isfinite(still_cr) && moving_cr < still_cr,
          fmt::format("test CR with leak {:.1f} % in {} vs {:.1f} % in {} ({}; same seed, length, protocol and "
                      "reservoirs; pass: {} lower)",
                      moving_cr, moving, still_cr, still, basis, moving)};
}

}  // namespace rcnav::experiments::ch4
