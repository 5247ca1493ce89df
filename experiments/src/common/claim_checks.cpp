#include "common/claim_checks.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include "common/classification_task.hpp"

namespace rcnav::experiments {

std::vector<double> average_ranks(const std::vector<double>& v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> rank(v.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    const double shared = 0.5 * static_cast<double>(i + j) + 1.0;  // average of ranks i+1 .. j+1
    for (std::size_t k = i; k <= j; ++k) rank[order[k]] = shared;
    i = j + 1;
  }
  return rank;
}

double spearman_rho(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size() || x.size() < 2) return NAN;
  const auto rx = average_ranks(x), ry = average_ranks(y);
  const double n = static_cast<double>(x.size());
  const double mx = std::accumulate(rx.begin(), rx.end(), 0.0) / n, my = std::accumulate(ry.begin(), ry.end(), 0.0) / n;
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < rx.size(); ++i) {
    sxy += (rx[i] - mx) * (ry[i] - my);
    sxx += (rx[i] - mx) * (rx[i] - mx);
    syy += (ry[i] - my) * (ry[i] - my);
  }
  if (sxx == 0.0 || syy == 0.0) return NAN;
  return sxy / std::sqrt(sxx * syy);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

ErrorsNearChanges errors_near_changes(const std::vector<int>& truth, const std::vector<int>& pred, long window) {
  ErrorsNearChanges e;
  e.window = window;
  const auto to_change = steps_to_label_change(truth);
  for (std::size_t t = 0; t < truth.size() && t < pred.size(); ++t) {
    const bool near = to_change[t] <= window;
    ++e.steps;
    e.all_near += near ? 1 : 0;
    if (pred[t] != truth[t]) ++e.wrong, e.wrong_near += near ? 1 : 0;
  }
  return e;
}

Claim errors_gather_claim(const std::string& text, const ErrorsNearChanges& e, const std::string& what,
                          const std::string& unit) {
  const double share = e.wrong > 0 ? 100.0 * static_cast<double>(e.wrong_near) / static_cast<double>(e.wrong) : 0.0;
  const double base = e.steps > 0 ? 100.0 * static_cast<double>(e.all_near) / static_cast<double>(e.steps) : 0.0;
  const bool pass = e.wrong == 0 || (2 * e.wrong_near > e.wrong && share > base);
  const std::string rule = fmt::format("pass: more than half of the wrong {} within {} of a {}, and a larger share "
                                       "than of all {}",
                                       unit, e.window, what, unit);
  if (e.wrong == 0) return {text, pass, fmt::format("no wrong test {} ({})", unit, rule)};
  return {text, pass,
          fmt::format("{:.1f} % of the {} wrong test {} lie within {} {} of a {}, where {:.1f} % of all {} {} lie ({})",
                      share, e.wrong, unit, e.window, unit, what, base, e.steps, unit, rule)};
}

}  // namespace rcnav::experiments
