#include "random_weights.hpp"

#include <cmath>

namespace rcnav::engine::detail {

Index connection_count(Index rows, Index cols, double fraction) {
  const double total = static_cast<double>(rows) * static_cast<double>(cols);
  if (fraction <= 0.0 || total == 0.0) return 0;
  const auto k = static_cast<Index>(std::llround(fraction * total));
  return std::max<Index>(1, std::min<Index>(k, rows * cols));
}

std::vector<Eigen::Triplet<double>> random_connections(Index rows, Index cols, double fraction,
                                                       WeightDistribution distribution,
                                                       double scale, Rng& rng) {
  const Index total = rows * cols;
  const Index wanted = connection_count(rows, cols, fraction);
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(wanted));
  auto draw = [&] {
    return scale * (distribution == WeightDistribution::Gaussian ? rng.normal() : rng.sign());
  };
  Index chosen = 0;
  for (Index p = 0; p < total && chosen < wanted; ++p) {
    // Knuth's Algorithm S: take position p with probability (still needed) / (still left).
    const Index needed = wanted - chosen, left = total - p;
    const bool take = needed == left ||
                      rng.uniform() * static_cast<double>(left) < static_cast<double>(needed);
    if (!take) continue;
    triplets.emplace_back(static_cast<int>(p / cols), static_cast<int>(p % cols), draw());
    ++chosen;
  }
  return triplets;
}

}  // namespace rcnav::engine::detail
