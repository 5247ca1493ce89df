#pragma once
// Row-chunked dense products shared by SFA and FastICA: Y = X E - 1 offset', computed over
// fixed chunks of rows, each by one serial Eigen GEMM. The chunks do not depend on the thread
// count, so every entry is summed in the same order with 1 or N threads.
#include <algorithm>

#include "eigen_serial_scope.hpp"
#include "huge_pages.hpp"
#include "parallel.hpp"
#include "rcnav/kernels/threading.hpp"
#include "rcnav/kernels/types.hpp"

namespace rcnav::kernels::detail {

inline constexpr Index kProductChunkRows = 1024;

// X: T x n, E: n x K, offset: length K (subtracted from every row of X E).
inline MatrixXd chunked_affine_product(const Eigen::Ref<const MatrixXd>& X, const MatrixXd& E,
                                       const VectorXd& offset) {
  const Index T = X.rows();
  MatrixXd Y(T, E.cols());
  advise_huge_pages(Y.data(), static_cast<std::size_t>(Y.size()) * sizeof(double));
  const Index chunks = (T + kProductChunkRows - 1) / kProductChunkRows;
  const double work = static_cast<double>(T) * static_cast<double>(X.cols()) *
                      static_cast<double>(E.cols());
  const int threads = work < 4.0e6 ? 1 : kernel_threads();
  parallel_run(threads, [&](int t, int nt) {
    EigenSerialScope serial;
    for (Index c = t; c < chunks; c += nt) {
      const Index r0 = c * kProductChunkRows, rows = std::min(kProductChunkRows, T - r0);
      auto Yc = Y.middleRows(r0, rows);
      Yc.noalias() = X.middleRows(r0, rows) * E;
      Yc.rowwise() -= offset.transpose();
    }
  });
  return Y;
}

}  // namespace rcnav::kernels::detail
