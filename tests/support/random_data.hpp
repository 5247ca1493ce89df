#pragma once
// Seeded random matrices for tests: every draw from an explicit seed, so a failing case
// reproduces exactly.
#include <cstdint>

#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/types.hpp"

namespace rcnav::test {

// Entries scale * U(-1, 1), drawn row by row from Rng(seed).
inline MatrixXd random_matrix(Index rows, Index cols, std::uint64_t seed, double scale = 1.0) {
  Rng rng(seed);
  MatrixXd m(rows, cols);
  for (Index i = 0; i < rows; ++i)
    for (Index j = 0; j < cols; ++j) m(i, j) = scale * rng.uniform(-1.0, 1.0);
  return m;
}

// Entries N(0, 1), drawn column by column from Rng(seed).
inline MatrixXd random_normal_matrix(Index rows, Index cols, std::uint64_t seed) {
  Rng rng(seed);
  MatrixXd m(rows, cols);
  for (Index j = 0; j < cols; ++j)
    for (Index i = 0; i < rows; ++i) m(i, j) = rng.normal();
  return m;
}

}  // namespace rcnav::test
