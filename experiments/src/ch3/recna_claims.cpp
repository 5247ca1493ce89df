#include "ch3/recna_claims.hpp"

#include <cmath>

#include <fmt/format.h>

#include "common/claim_checks.hpp"

namespace rcnav::experiments::ch3 {

Claim collision_trend_claim(const std::vector<Index>& sizes, const std::vector<std::vector<double>>& collisions) {
  std::vector<double> n_r, col;
  std::string means;
  for (std::size_t i = 0; i < sizes.size() && i < collisions.size(); ++i) {
    double sum = 0.0;
    for (double c : collisions[i]) n_r.push_back(static_cast<double>(sizes[i])), col.push_back(c), sum += c;
    means += fmt::format("{}n_r={}: {:.1f}", i ? ", " : "", sizes[i],
                         collisions[i].empty() ? NAN : sum / static_cast<double>(collisions[i].size()));
  }
  const double rho = sizes.size() >= 2 ? spearman_rho(n_r, col) : NAN;
  const bool pass = std::isfinite(rho) && rho <= kCollisionTrendRho;
  return {"more reservoir units give fewer collisions", pass,
          fmt::format("mean collisions {}; Spearman rho(n_r, collisions) = {:.2f} over {} runs of {} sizes "
                      "(pass: rho <= {:g}, a falling trend over all sizes)",
                      means, rho, col.size(), sizes.size(), kCollisionTrendRho)};
}

}  // namespace rcnav::experiments::ch3
