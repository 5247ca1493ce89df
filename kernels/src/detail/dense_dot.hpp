#pragma once
// Dense product Y = W X for a row-major W and a column-major X, by register tiles of
// MR rows x NR columns: each output is a dot product of a row of W and a column of X, both
// contiguous, accumulated lane-wise over k and summed by a fixed tree. No packing: both
// operands are already contiguous along k, and a tile's rows of W stay in L1 while they meet
// every column of X. Measured faster than OpenBLAS 0.3.21 and Eigen on the benchmark machine
// for n_r = 600, B = 1..128 (docs/bench_step.md).
//
// Every output element gets the same arithmetic whatever the tile shape, the row range or the
// number of columns, so a batch equals single-column runs bit for bit and results do not
// depend on how rows are split between threads.
#include <algorithm>
#include <cstddef>

#include "simd.hpp"

namespace rcnav::kernels::detail {

// Tile shape: MR * NR accumulators plus NR column vectors must fit the register file.
inline constexpr int kTileRows = kVectorRegisters >= 32 ? 6 : 4;
inline constexpr int kTileCols = kVectorRegisters >= 32 ? 4 : 3;

template <class T, int MR, int NR>
inline void dot_tile(const T* W, std::ptrdiff_t ldw, const T* X, std::ptrdiff_t ldx,
                     std::ptrdiff_t K, T* Y, std::ptrdiff_t ldy, bool accumulate) noexcept {
  using V = Vec<T>;
  constexpr int L = kLanes<T>;
  V acc[MR][NR];
  for (int r = 0; r < MR; ++r)
    for (int c = 0; c < NR; ++c) acc[r][c] = V{};
  std::ptrdiff_t k = 0;
  for (; k + L <= K; k += L) {
    V x[NR];
    for (int c = 0; c < NR; ++c) x[c] = load<T>(X + c * ldx + k);
    for (int r = 0; r < MR; ++r) {
      V w = load<T>(W + r * ldw + k);
      keep_in_register(w);
      for (int c = 0; c < NR; ++c) acc[r][c] += w * x[c];
    }
  }
  if (k < K) {  // zero-padded last block: the same lane arithmetic as a full one
    const int count = static_cast<int>(K - k);
    V x[NR];
    for (int c = 0; c < NR; ++c) x[c] = load_partial<T>(X + c * ldx + k, count);
    for (int r = 0; r < MR; ++r) {
      const V w = load_partial<T>(W + r * ldw + k, count);
      for (int c = 0; c < NR; ++c) acc[r][c] += w * x[c];
    }
  }
  for (int c = 0; c < NR; ++c)
    for (int r = 0; r < MR; ++r) {
      const T s = horizontal_sum<T>(acc[r][c]);
      T& y = Y[r + c * ldy];
      y = accumulate ? y + s : s;
    }
}

template <class T, int MR>
inline void dot_tile_cols(int nr, const T* W, std::ptrdiff_t ldw, const T* X, std::ptrdiff_t ldx,
                          std::ptrdiff_t K, T* Y, std::ptrdiff_t ldy, bool accumulate) noexcept {
  static_assert(kTileCols <= 4);
  switch (nr) {
    case 4: if constexpr (kTileCols >= 4) { dot_tile<T, MR, 4>(W, ldw, X, ldx, K, Y, ldy, accumulate); } break;
    case 3: dot_tile<T, MR, 3>(W, ldw, X, ldx, K, Y, ldy, accumulate); break;
    case 2: dot_tile<T, MR, 2>(W, ldw, X, ldx, K, Y, ldy, accumulate); break;
    default: dot_tile<T, MR, 1>(W, ldw, X, ldx, K, Y, ldy, accumulate); break;
  }
}

template <class T>
inline void dot_tile_any(int mr, int nr, const T* W, std::ptrdiff_t ldw, const T* X,
                         std::ptrdiff_t ldx, std::ptrdiff_t K, T* Y, std::ptrdiff_t ldy,
                         bool accumulate) noexcept {
  static_assert(kTileRows <= 6);
  switch (mr) {
    case 6: if constexpr (kTileRows >= 6) { dot_tile_cols<T, 6>(nr, W, ldw, X, ldx, K, Y, ldy, accumulate); } break;
    case 5: if constexpr (kTileRows >= 5) { dot_tile_cols<T, 5>(nr, W, ldw, X, ldx, K, Y, ldy, accumulate); } break;
    case 4: dot_tile_cols<T, 4>(nr, W, ldw, X, ldx, K, Y, ldy, accumulate); break;
    case 3: dot_tile_cols<T, 3>(nr, W, ldw, X, ldx, K, Y, ldy, accumulate); break;
    case 2: dot_tile_cols<T, 2>(nr, W, ldw, X, ldx, K, Y, ldy, accumulate); break;
    default: dot_tile_cols<T, 1>(nr, W, ldw, X, ldx, K, Y, ldy, accumulate); break;
  }
}

// Columns of W per pass: a tile's rows of W and columns of X stay in L1 across the column
// tiles (4 KiB per row; measured +15% at n_r >= 800, neutral below). The pass length depends
// on K only, so the rounding does not depend on B or on the row split.
template <class T>
inline constexpr std::ptrdiff_t kDepthChunk = 4096 / sizeof(T);

// One column (B = 1, the single-sequence step): MR rows of W against x, each row read once
// from start to end with the depth chunks done inside the tile, so W streams through the
// prefetchers row by row. Same lane arithmetic, chunk boundaries and summation tree as
// dot_tile, so the result equals the batched kernel's bit for bit (tests/kernels).
template <class T, int MR>
inline void dot_column_tile(const T* W, std::ptrdiff_t ldw, const T* x, std::ptrdiff_t K,
                            T* y, bool accumulate) noexcept {
  using V = Vec<T>;
  constexpr int L = kLanes<T>;
  for (std::ptrdiff_t k0 = 0; k0 < K; k0 += kDepthChunk<T>) {
    const std::ptrdiff_t kc = std::min(kDepthChunk<T>, K - k0);
    const bool add = k0 > 0 || accumulate;
    const T* Wk = W + k0;
    const T* xk = x + k0;
    V acc[MR];
    for (int r = 0; r < MR; ++r) acc[r] = V{};
    std::ptrdiff_t k = 0;
    for (; k + L <= kc; k += L) {
      const V xv = load<T>(xk + k);
      for (int r = 0; r < MR; ++r) acc[r] += load<T>(Wk + r * ldw + k) * xv;
    }
    if (k < kc) {
      const int count = static_cast<int>(kc - k);
      const V xv = load_partial<T>(xk + k, count);
      for (int r = 0; r < MR; ++r) acc[r] += load_partial<T>(Wk + r * ldw + k, count) * xv;
    }
    for (int r = 0; r < MR; ++r) {
      const T s = horizontal_sum<T>(acc[r]);
      y[r] = add ? y[r] + s : s;
    }
  }
}

// Rows per single-column tile: 8 accumulators and x fit any register file; measured 4 %
// faster than 4 or 12 rows at n_r = 600 (docs/bench_step.md).
inline constexpr int kColumnTileRows = 8;

template <class T>
void dense_dot_column(const T* W, std::ptrdiff_t ldw, std::ptrdiff_t K, std::ptrdiff_t r0,
                      std::ptrdiff_t r1, const T* x, T* y, bool accumulate) noexcept {
  std::ptrdiff_t i = r0;
  for (; i + kColumnTileRows <= r1; i += kColumnTileRows)
    dot_column_tile<T, kColumnTileRows>(W + i * ldw, ldw, x, K, y + i, accumulate);
  for (; i < r1; ++i) dot_column_tile<T, 1>(W + i * ldw, ldw, x, K, y + i, accumulate);
}

// Rows [r0, r1) of Y (+)= W X. W: row-major, row i at W + i * ldw, K columns. X: K x B
// column-major (column j at X + j * ldx). Y: column-major, Y(i, j) at Y[i + j * ldy].
template <class T>
void dense_dot_rows(const T* W, std::ptrdiff_t ldw, std::ptrdiff_t K, std::ptrdiff_t r0,
                    std::ptrdiff_t r1, const T* X, std::ptrdiff_t ldx, std::ptrdiff_t B, T* Y,
                    std::ptrdiff_t ldy, bool accumulate) noexcept {
  if (B == 1) {
    dense_dot_column<T>(W, ldw, K, r0, r1, X, Y, accumulate);
    return;
  }
  for (std::ptrdiff_t k0 = 0; k0 < K; k0 += kDepthChunk<T>) {
    const std::ptrdiff_t kc = std::min(kDepthChunk<T>, K - k0);
    const bool add = k0 > 0 || accumulate;
    for (std::ptrdiff_t i = r0; i < r1; i += kTileRows) {
      const int mr = static_cast<int>(std::min<std::ptrdiff_t>(kTileRows, r1 - i));
      for (std::ptrdiff_t j = 0; j < B; j += kTileCols) {
        const int nr = static_cast<int>(std::min<std::ptrdiff_t>(kTileCols, B - j));
        dot_tile_any<T>(mr, nr, W + i * ldw + k0, ldw, X + j * ldx + k0, ldx, kc,
                        Y + i + j * ldy, ldy, add);
      }
    }
  }
}

}  // namespace rcnav::kernels::detail
