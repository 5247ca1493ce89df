#pragma once
// Internal: random connection matrices with an exact fraction of nonzero weights.
#include <vector>

#include <Eigen/SparseCore>

#include "rcnav/engine/reservoir_spec.hpp"
#include "rcnav/kernels/random.hpp"

namespace rcnav::engine::detail {

// Number of nonzeros for a fraction of rows x cols entries: round(fraction * rows * cols),
// at least 1 when fraction > 0.
Index connection_count(Index rows, Index cols, double fraction);

// Exactly connection_count(rows, cols, fraction) entries at uniformly random positions
// (selection sampling over row-major positions, one uniform per position unless all are
// taken), each value drawn right after its position is chosen: N(0, 1) or +-1, times scale.
std::vector<Eigen::Triplet<double>> random_connections(Index rows, Index cols, double fraction,
                                                       WeightDistribution distribution,
                                                       double scale, Rng& rng);

}  // namespace rcnav::engine::detail
