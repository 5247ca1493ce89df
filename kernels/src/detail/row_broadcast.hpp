#pragma once
// Products Y = A X for matrices whose rows are short lists of (value, column) pairs: CSR
// matrices, and dense matrices with few columns (Win, Wfb: n_i or n_o is small). Each output
// element is summed over its row's entries in storage order, one fused multiply-add at a time:
//  - gather_rows: one column of X at a time, scalar (for B = 1);
//  - broadcast_rows: X transposed to Xt (K x B row-major, rows padded to whole vectors), each
//    entry's value broadcast and multiplied with a contiguous row of Xt, B columns per vector.
// Both follow the same order, so a batch equals single-column runs bit for bit.
#include <algorithm>
#include <cstddef>

#include "simd.hpp"

namespace rcnav::kernels::detail {

// Rows of a CSR matrix (Eigen's compressed row-major storage).
template <class T>
struct CsrRows {
  static constexpr bool kDense = false;
  const T* values;
  const int* inner;  // column of each entry
  const int* outer;  // row i holds entries [outer[i], outer[i + 1])
  std::ptrdiff_t begin(std::ptrdiff_t i) const noexcept { return outer[i]; }
  std::ptrdiff_t end(std::ptrdiff_t i) const noexcept { return outer[i + 1]; }
  std::ptrdiff_t column(std::ptrdiff_t e) const noexcept { return inner[e]; }
};

// Rows of a row-major dense matrix: entry e of row i is column e - i * ldw.
template <class T>
struct DenseRows {
  static constexpr bool kDense = true;
  const T* values;
  std::ptrdiff_t ldw;
  std::ptrdiff_t cols;
  std::ptrdiff_t begin(std::ptrdiff_t i) const noexcept { return i * ldw; }
  std::ptrdiff_t end(std::ptrdiff_t i) const noexcept { return i * ldw + cols; }
};

// Rows [r0, r1) of Y (+)= A X, X column-major (K x B, ldx), Y(i, j) at Y[i + j * ldy].
template <class T, class Rows>
void gather_rows(const Rows& A, std::ptrdiff_t r0, std::ptrdiff_t r1, const T* X,
                 std::ptrdiff_t ldx, std::ptrdiff_t B, T* Y, std::ptrdiff_t ldy,
                 bool accumulate) noexcept {
  for (std::ptrdiff_t i = r0; i < r1; ++i) {
    const std::ptrdiff_t e0 = A.begin(i), e1 = A.end(i);
    for (std::ptrdiff_t j = 0; j < B; ++j) {
      const T* x = X + j * ldx;
      T s = 0;
      if constexpr (Rows::kDense) {
        const T* w = A.values + e0;
        for (std::ptrdiff_t k = 0; k < e1 - e0; ++k) s = multiply_add(w[k], x[k], s);
      } else {
        for (std::ptrdiff_t e = e0; e < e1; ++e) s = multiply_add(A.values[e], x[A.column(e)], s);
      }
      T& y = Y[i + j * ldy];
      y = accumulate ? y + s : s;
    }
  }
}

// R rows x NV vectors of columns. The R rows advance together so that R * NV independent
// multiply-add chains hide the FMA latency (one row alone is latency-bound); each element
// still sums its own row's entries in storage order.
template <class T, int NV, int R, class Rows>
inline void broadcast_tile(const Rows& A, std::ptrdiff_t i0, const T* Xt, std::ptrdiff_t ldxt,
                           std::ptrdiff_t j0, int nb, T* Y, std::ptrdiff_t ldy,
                           bool accumulate) noexcept {
  using V = Vec<T>;
  constexpr int L = kLanes<T>;
  V acc[R][NV];
  std::ptrdiff_t first[R], count[R];
  std::ptrdiff_t common = 0;
  for (int r = 0; r < R; ++r) {
    for (int q = 0; q < NV; ++q) acc[r][q] = V{};
    first[r] = A.begin(i0 + r);
    count[r] = A.end(i0 + r) - first[r];
    common = r == 0 ? count[r] : std::min(common, count[r]);
  }
  auto entry = [&](int r, std::ptrdiff_t t) {
    const std::ptrdiff_t e = first[r] + t;
    const V w = broadcast<T>(A.values[e]);
    std::ptrdiff_t col;
    if constexpr (Rows::kDense)
      col = t;
    else
      col = A.column(e);
    const T* xr = Xt + col * ldxt + j0;
    for (int q = 0; q < NV; ++q) acc[r][q] += w * load<T>(xr + q * L);
  };
  for (std::ptrdiff_t t = 0; t < common; ++t)
    for (int r = 0; r < R; ++r) entry(r, t);
  for (int r = 0; r < R; ++r)
    for (std::ptrdiff_t t = common; t < count[r]; ++t) entry(r, t);
  for (int r = 0; r < R; ++r) {
    T out[NV * L];
    for (int q = 0; q < NV; ++q) store<T>(out + q * L, acc[r][q]);
    for (int b = 0; b < nb; ++b) {
      T& y = Y[i0 + r + (j0 + b) * ldy];
      y = accumulate ? y + out[b] : out[b];
    }
  }
}

inline constexpr int kBroadcastVectors = kVectorRegisters >= 32 ? 8 : 4;  // per column block

// Rows advanced together for NV vectors per row: about 8 chains in flight (2 FMA units x
// 4 cycles latency), within the register file.
template <int NV>
inline constexpr int kBroadcastRows = NV >= 5 ? 1 : NV >= 3 ? 2 : 4;

template <class T, int NV, class Rows>
inline void broadcast_rows_nv(const Rows& A, std::ptrdiff_t r0, std::ptrdiff_t r1, const T* Xt,
                              std::ptrdiff_t ldxt, std::ptrdiff_t j0, int nb, T* Y,
                              std::ptrdiff_t ldy, bool accumulate) noexcept {
  constexpr int R = kBroadcastRows<NV>;
  std::ptrdiff_t i = r0;
  for (; i + R <= r1; i += R)
    broadcast_tile<T, NV, R>(A, i, Xt, ldxt, j0, nb, Y, ldy, accumulate);
  for (; i < r1; ++i) broadcast_tile<T, NV, 1>(A, i, Xt, ldxt, j0, nb, Y, ldy, accumulate);
}

// Rows [r0, r1) of Y (+)= A X from Xt = X^T (row k at Xt + k * ldxt, ldxt a multiple of the
// lane count, columns B..ldxt zero).
template <class T, class Rows>
void broadcast_rows(const Rows& A, std::ptrdiff_t r0, std::ptrdiff_t r1, const T* Xt,
                    std::ptrdiff_t ldxt, std::ptrdiff_t B, T* Y, std::ptrdiff_t ldy,
                    bool accumulate) noexcept {
  constexpr int L = kLanes<T>;
  // As wide as the registers allow. (Narrower blocks whose slice of Xt stays in L1 measured
  // slower: each pass re-reads the row entries and re-broadcasts every value.)
  constexpr std::ptrdiff_t block = kBroadcastVectors * L;
  for (std::ptrdiff_t j0 = 0; j0 < B; j0 += block) {
    const int nb = static_cast<int>(std::min(block, B - j0));
    switch ((nb + L - 1) / L) {
      case 8: if constexpr (kBroadcastVectors >= 8) { broadcast_rows_nv<T, 8>(A, r0, r1, Xt, ldxt, j0, nb, Y, ldy, accumulate); } break;
      case 7: if constexpr (kBroadcastVectors >= 7) { broadcast_rows_nv<T, 7>(A, r0, r1, Xt, ldxt, j0, nb, Y, ldy, accumulate); } break;
      case 6: if constexpr (kBroadcastVectors >= 6) { broadcast_rows_nv<T, 6>(A, r0, r1, Xt, ldxt, j0, nb, Y, ldy, accumulate); } break;
      case 5: if constexpr (kBroadcastVectors >= 5) { broadcast_rows_nv<T, 5>(A, r0, r1, Xt, ldxt, j0, nb, Y, ldy, accumulate); } break;
      case 4: broadcast_rows_nv<T, 4>(A, r0, r1, Xt, ldxt, j0, nb, Y, ldy, accumulate); break;
      case 3: broadcast_rows_nv<T, 3>(A, r0, r1, Xt, ldxt, j0, nb, Y, ldy, accumulate); break;
      case 2: broadcast_rows_nv<T, 2>(A, r0, r1, Xt, ldxt, j0, nb, Y, ldy, accumulate); break;
      default: broadcast_rows_nv<T, 1>(A, r0, r1, Xt, ldxt, j0, nb, Y, ldy, accumulate); break;
    }
  }
}

// Row stride of Xt for B columns: whole vectors.
template <class T>
constexpr std::ptrdiff_t padded_columns(std::ptrdiff_t B) noexcept {
  return (B + kLanes<T> - 1) / kLanes<T> * kLanes<T>;
}

// Rows [k0, k1) of Xt = X^T with zero padding: Xt[k * ldxt + j] = X[k + j * ldx] for j < B.
template <class T>
void transpose_rows(const T* X, std::ptrdiff_t ldx, std::ptrdiff_t k0, std::ptrdiff_t k1,
                    std::ptrdiff_t B, T* Xt, std::ptrdiff_t ldxt) noexcept {
  for (std::ptrdiff_t k = k0; k < k1; ++k) {
    T* row = Xt + k * ldxt;
    for (std::ptrdiff_t j = 0; j < B; ++j) row[j] = X[k + j * ldx];
    for (std::ptrdiff_t j = B; j < ldxt; ++j) row[j] = T(0);
  }
}

}  // namespace rcnav::kernels::detail
