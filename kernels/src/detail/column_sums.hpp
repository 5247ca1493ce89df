#pragma once
// Per-column sums in a fixed order: 8 interleaved partial sums by row index, combined by a fixed
// tree, so the result depends on the values only, never on their address, the thread count or
// how the caller cut the rows. Eigen's colwise().sum() peels to the column's alignment: the same
// numbers at another address (a block starting at an odd row) round differently, and FastICA
// turns such 1e-16 differences into other local solutions (docs/ch7.md).
#include "rcnav/kernels/types.hpp"

namespace rcnav::kernels::detail {

// s(c) += sum over the rows of f(X(r, c)), for every column (s has X.cols() entries).
template <class Vector, class F>
inline void add_column_sums_of(const Eigen::Ref<const MatrixXd>& X, Vector& s, F f) {
  const Index rows = X.rows();
  for (Index c = 0; c < X.cols(); ++c) {
    const double* x = X.col(c).data();
    double acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    Index r = 0;
    for (; r + 8 <= rows; r += 8)
      for (int l = 0; l < 8; ++l) acc[l] += f(x[r + l]);
    for (; r < rows; ++r) acc[r % 8] += f(x[r]);
    s(c) += ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
  }
}

// Column sums (FastICA's means).
template <class Vector>
inline void add_column_sums(const Eigen::Ref<const MatrixXd>& X, Vector& s) {
  add_column_sums_of(X, s, [](double v) { return v; });
}

}  // namespace rcnav::kernels::detail
