#include "ch7/sfa_claims.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace rcnav::experiments::ch7 {

VectorXd spatial_sparsity(const Eigen::Ref<const MatrixXd>& activations, const std::vector<Index>& cells, Index n_cells) {
  const Index K = activations.cols();
  MatrixXd sum = MatrixXd::Zero(n_cells, K);
  VectorXd visits = VectorXd::Zero(n_cells);
  for (Index t = 0; t < activations.rows() && t < static_cast<Index>(cells.size()); ++t) {
    sum.row(cells[static_cast<std::size_t>(t)]) += activations.row(t);
    visits(cells[static_cast<std::size_t>(t)]) += 1.0;
  }
  const double total = visits.sum();
  VectorXd a = VectorXd::Ones(K);
  for (Index k = 0; k < K; ++k) {
    std::vector<double> mean, share;
    for (Index c = 0; c < n_cells; ++c)
      if (visits(c) > 0) mean.push_back(sum(c, k) / visits(c)), share.push_back(visits(c) / total);
    if (mean.empty()) continue;
    const auto [lo, hi] = std::minmax_element(mean.begin(), mean.end());
    const double sign = -*lo > *hi ? -1.0 : 1.0;  // the larger pole positive (SFA and ICA signs are arbitrary)
    const double peak = std::max(sign * *lo, sign * *hi);
    if (!(peak > 0.0)) continue;
    double m1 = 0.0, m2 = 0.0;
    for (std::size_t c = 0; c < mean.size(); ++c) {
      const double r = std::max(sign * mean[c], 0.0) / peak;
      m1 += share[c] * r;
      m2 += share[c] * r * r;
    }
    if (m2 > 0.0) a(k) = m1 * m1 / m2;
  }
  return a;
}

namespace {
double mean_of(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? NAN : s / static_cast<double>(v.size());
}
}  // namespace

Claim selectivity_claim(const std::string& env, const std::vector<double>& ica_sparsity,
                        const std::vector<double>& sfa_sparsity) {
  const double ica = mean_of(ica_sparsity), sfa = mean_of(sfa_sparsity);
  return {"ICA units are more place-selective than SFA units (" + env + ")", std::isfinite(ica) && ica < sfa,
          fmt::format("median spatial sparsity ICA {:.3f} vs SFA {:.3f} over {} reservoirs (rectified, peak-normalised "
                      "place fields; smaller = more selective; pass: ICA < SFA)",
                      ica, sfa, ica_sparsity.size())};
}

Claim localisation_claim(const std::string& env, double ica_error, const ChanceErrors& chance) {
  const double best = std::min({chance.prior_only, chance.shuffled, chance.mean_position});
  return {"the ICA place cells localise the robot (" + env + ")",
          std::isfinite(ica_error) && std::isfinite(best) && ica_error < kLocaliseShare * best,
          fmt::format("mean test error {:.1f} d.u.; chance baselines of the same run: decoder without activity (prior "
                      "only) {:.1f} d.u., decoder on time-shuffled activity {:.1f} d.u., constant guess at the mean "
                      "training position {:.1f} d.u. (pass: below {:g} x the smallest, {:.1f} d.u.)",
                      ica_error, chance.prior_only, chance.shuffled, chance.mean_position, kLocaliseShare,
                      kLocaliseShare * best)};
}

}  // namespace rcnav::experiments::ch7
