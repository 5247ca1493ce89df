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

// Hold each row `factor` times and cut or pad (repeating the last row) to `length` rows,
// to bring outputs of a downsampled network back to the original rate.
MatrixXd upsample_hold(const Eigen::Ref<const MatrixXd>& y, int factor, Index length);

}  // namespace rcnav::kernels
