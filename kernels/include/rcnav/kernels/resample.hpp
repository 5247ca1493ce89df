#pragma once
// Changing the sampling rate of time series (rows = time, columns = channels).
#include "rcnav/kernels/types.hpp"

namespace rcnav::kernels {

// Matlab-compatible resample(x, p, q): polyphase FIR, filter designed by least squares
// (firls) times a Kaiser window with beta = 5, half-length 10 * max(p, q) (after dividing p,q
// by their gcd), gain p, output length ceil(rows * p / q), delay compensated as Matlab does.
MatrixXd resample(const Eigen::Ref<const MatrixXd>& x, int p, int q);

// The FIR filter resample uses for (p, q), as Matlab's second output (h).
VectorXd resample_filter(int p, int q);

// Plain decimation: keeps rows offset, offset + n, offset + 2n, ... (chapter 6 maps).
MatrixXd decimate(const Eigen::Ref<const MatrixXd>& x, int n, Index offset = 0);

// Hold each row `factor` times and cut or pad (repeating the last row) to `length` rows:
// original row t gets row floor(t / factor).
MatrixXd upsample_hold(const Eigen::Ref<const MatrixXd>& y, int factor, Index length);

// Brings outputs of a downsampled network back to the original rate, each original row
// taking the nearest reservoir-rate row: row t gets row round(t / factor) (ties to the later
// one), cut or padded with the last row to `length` rows. Both resample(x, 1, factor) and
// decimate(x, factor) put reservoir row k at original time k * factor, so this is the aligned
// inverse; upsample_hold would lag by (factor - 1) / 2 rows on average.
MatrixXd upsample_nearest(const Eigen::Ref<const MatrixXd>& y, int factor, Index length);

// Reservoir row that upsample_nearest gives original row t: round(t / factor), ties to the
// later row (t >= 0, factor >= 1; the caller clips to the rows it has).
constexpr Index nearest_row(Index t, int factor) { return (t + factor / 2) / factor; }

// First original row that upsample_nearest gives reservoir row k, for k in [0, rows] of a
// `rows`-row series upsampled to `length` rows: 0 for k = 0, `length` for k = rows, otherwise
// k * factor - factor / 2 clipped to [0, length]. Reservoir rows [a, b) stand for original
// rows [nearest_row_begin(a), nearest_row_begin(b)).
Index nearest_row_begin(Index k, int factor, Index rows, Index length);

}  // namespace rcnav::kernels
