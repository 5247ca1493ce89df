#pragma once
// Kernel selection and row partitioning for ReservoirMatrix products, shared by
// ReservoirMatrix::apply and the fused reservoir step.
#include <algorithm>
#include <cstddef>

#include "dense_dot.hpp"
#include "rcnav/kernels/reservoir_matrix.hpp"
#include "row_broadcast.hpp"

namespace rcnav::kernels::detail {

enum class Kernel {
  DenseDot,   // dense with many columns: register-tiled dot products
  Gather,     // CSR or narrow dense, one column at a time
  Broadcast,  // CSR or narrow dense, B columns per vector from a transposed X
};

// Dense matrices narrower than this use the entry-by-entry kernels: with a few columns
// (Win, Wfb) a dot product is mostly its horizontal sum. Depends on K only, so the choice,
// and so the rounding, is the same for every batch size and thread count.
template <class T>
inline constexpr Index kNarrowColumns = 4 * kLanes<T>;

template <class T>
inline Kernel choose_kernel(const ReservoirMatrix<T>& A, Index B) noexcept {
  if (!A.is_sparse() && A.cols() >= kNarrowColumns<T>) return Kernel::DenseDot;
  return B == 1 ? Kernel::Gather : Kernel::Broadcast;
}

// Rows [r0, r1) of Y (+)= A X. X: cols() x B column-major (ldx). Xt: X transposed with row
// stride ldxt = padded_columns<T>(B), needed only by Kernel::Broadcast.
template <class T>
inline void product_rows(const ReservoirMatrix<T>& A, Kernel kernel, Index r0, Index r1,
                         const T* X, Index ldx, Index B, const T* Xt, Index ldxt, T* Y,
                         Index ldy, bool accumulate) noexcept {
  if (r0 >= r1 || B == 0) return;
  if (A.is_sparse()) {
    const auto& S = A.sparse();
    const CsrRows<T> rows{S.valuePtr(), S.innerIndexPtr(), S.outerIndexPtr()};
    if (kernel == Kernel::Broadcast)
      broadcast_rows<T>(rows, r0, r1, Xt, ldxt, B, Y, ldy, accumulate);
    else
      gather_rows<T>(rows, r0, r1, X, ldx, B, Y, ldy, accumulate);
    return;
  }
  const auto& D = A.dense();
  if (kernel == Kernel::DenseDot) {
    dense_dot_rows<T>(D.data(), D.cols(), D.cols(), r0, r1, X, ldx, B, Y, ldy, accumulate);
    return;
  }
  const DenseRows<T> rows{D.data(), D.cols(), D.cols()};
  if (kernel == Kernel::Broadcast)
    broadcast_rows<T>(rows, r0, r1, Xt, ldxt, B, Y, ldy, accumulate);
  else
    gather_rows<T>(rows, r0, r1, X, ldx, B, Y, ldy, accumulate);
}

// Rows of thread t of nt: contiguous, the same for every call (static), balanced by stored
// entries for CSR, boundaries on whole cache lines of a column.
template <class T>
inline void row_range(const ReservoirMatrix<T>& A, int t, int nt, Index& r0, Index& r1) noexcept {
  const Index n = A.rows();
  constexpr Index kAlign = 64 / sizeof(T);
  auto boundary = [&](int s) -> Index {
    if (s <= 0) return 0;
    if (s >= nt) return n;
    Index r;
    if (A.is_sparse() && A.nonzeros() > 0) {
      const int* outer = A.sparse().outerIndexPtr();
      const Index target = A.nonzeros() * s / nt;
      r = std::lower_bound(outer, outer + n + 1, target) - outer;
    } else {
      r = n * s / nt;
    }
    r = (r + kAlign / 2) / kAlign * kAlign;
    return std::min(r, n);
  };
  r0 = boundary(t);
  r1 = boundary(t + 1);
}

// Fewer multiply-adds than this run on one thread: waking the second thread costs more.
inline constexpr Index kMinParallelWork = 32 * 1024;

}  // namespace rcnav::kernels::detail
