#pragma once
// The data passes of FastICA: sums over all rows of the whitened data Z, computed over fixed
// chunks of kIcaChunkRows rows in at most kIcaGroups fixed groups (see fastica.hpp). Threads
// take whole groups; each group sums its chunks in order; the group sums are added in group
// order. So every sum is bit-identical with 1 or N threads.
#include <algorithm>
#include <vector>

#include "eigen_serial_scope.hpp"
#include "parallel.hpp"
#include "rcnav/kernels/fastica.hpp"
#include "rcnav/kernels/threading.hpp"
#include "rcnav/kernels/types.hpp"

namespace rcnav::kernels::detail {

using RowMatrix = RowMajorMatrixX<double>;

// Calls chunk(r0, rows, acc, scratch) for every chunk of [0, T) and returns the sum of the
// group accumulators (each starts as `zero`). `work` (multiply-adds) decides whether a second
// thread pays off. scratch is a per-thread matrix the callback may resize freely.
template <class ChunkFn>
MatrixXd grouped_sum(Index T, const MatrixXd& zero, double work, ChunkFn&& chunk) {
  const Index chunks = (T + kIcaChunkRows - 1) / kIcaChunkRows;
  const Index groups = std::max<Index>(1, std::min(kIcaGroups, chunks));
  std::vector<MatrixXd> part(static_cast<std::size_t>(groups), zero);
  const int threads = work < 4.0e6 ? 1 : kernel_threads();
  parallel_run(threads, [&](int t, int nt) {
    EigenSerialScope serial;
    RowMatrix scratch;
    for (Index g = t; g < groups; g += nt) {
      const Index c0 = g * chunks / groups, c1 = (g + 1) * chunks / groups;
      for (Index c = c0; c < c1; ++c) {
        const Index r0 = c * kIcaChunkRows, rows = std::min(kIcaChunkRows, T - r0);
        chunk(r0, rows, part[static_cast<std::size_t>(g)], scratch);
      }
    }
  });
  EigenSerialScope serial;
  MatrixXd total = zero;
  for (const MatrixXd& p : part) total += p;
  return total;
}

// Symmetric pass: u = W z for every row z of Z (k columns). Returns (k + 1) x k:
// rows 0..k-1 hold sum_t g(u_t) z_t' (row i: unit i), row k holds sum_t g'(u_t).
MatrixXd symmetric_pass(const RowMatrix& Z, const MatrixXd& W, IcaNonlinearity f);

// One-unit pass: u = w'z. Returns (k + 1) x 1: sum_t z_t g(u_t), then sum_t g'(u_t).
MatrixXd unit_pass(const RowMatrix& Z, const VectorXd& w, IcaNonlinearity f);

// Moments of the sources u = W z: 3 x k, rows = sums of u^2, u^3, u^4.
MatrixXd moment_pass(const RowMatrix& Z, const MatrixXd& W);

}  // namespace rcnav::kernels::detail
