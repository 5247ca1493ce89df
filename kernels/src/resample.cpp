// Matlab-compatible resample (polyphase FIR, filter firls x Kaiser), decimation and hold.
//
// The filter (Matlab's resample.m, N = 10, beta = 5): with p, q divided by their gcd,
// pqmax = max(p, q), fc = 1 / (2 pqmax), L = 2 N pqmax + 1, M = (L - 1) / 2,
//   h = p * firls(L - 1, [0 2fc 2fc 1], [1 1 0 0]) .* kaiser(L, beta)'.
// firls here has a closed form: the bands [0, 2fc] and [2fc, 1] cover the whole axis with
// equal weights, so the cosine basis is orthogonal over the fit and the least-squares
// solution is the truncated Fourier series of the ideal lowpass:
//   firls(t) = 2 fc sinc(2 fc (t - M)) = sinc((t - M) / pqmax) / pqmax,  sinc(x) = sin(pi x)/(pi x).
// Matlab releases of the thesis era (resample.m rev. 1.9.4.x) do not renormalise h; later ones
// divide by sum(h). We follow the former: the DC gain is sum(h)/p = 0.99933 for (1, 10).
//
// The output is Matlab's upfirdn(x, h_padded, p, q) after removing `delay` leading samples;
// with Matlab's padding (nz leading zeros so that the centre tap lands on a kept sample) this
// reduces to
//   y[i] = sum_n x[n] h[i q + M - n p],  0 <= i q + M - n p < L,  0 <= n < rows,
// for i = 0 .. ceil(rows p / q) - 1, which is computed directly, one polyphase branch per
// output (only the taps that meet nonzero input samples).
#include "rcnav/kernels/resample.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <string>
#include <vector>

#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/threading.hpp"

namespace rcnav::kernels {
namespace {

constexpr int kHalfLengthFactor = 10;  // Matlab's N
constexpr double kKaiserBeta = 5.0;    // Matlab's bta
constexpr int kMaxRate = 1'000'000;    // max(p, q) after reduction: the filter has 20 * this taps
constexpr Index kOutputBlock = 4096;   // outputs per parallel task (fixed: thread-independent)

// Modified Bessel function of the first kind, order 0: sum_k ((x/2)^k / k!)^2.
double bessel_i0(double x) {
  const double y = 0.25 * x * x;
  double term = 1.0, sum = 1.0;
  for (int k = 1; k < 500 && term > 1e-17 * sum; ++k) {
    term *= y / (static_cast<double>(k) * k);
    sum += term;
  }
  return sum;
}

double sinc(double x) {
  if (x == 0.0) return 1.0;
  const double px = std::numbers::pi * x;
  return std::sin(px) / px;
}

struct Rates {
  int p, q;
};

Rates reduce(int p, int q, const char* who) {
  if (p < 1) throw InvalidArgument(std::string(who) + ": p = " + std::to_string(p) + " must be >= 1");
  if (q < 1) throw InvalidArgument(std::string(who) + ": q = " + std::to_string(q) + " must be >= 1");
  const int g = std::gcd(p, q);
  Rates r{p / g, q / g};
  if (std::max(r.p, r.q) > kMaxRate)
    throw InvalidArgument(std::string(who) + ": p/q = " + std::to_string(p) + "/" +
                          std::to_string(q) + " reduces to rates above " +
                          std::to_string(kMaxRate) + " (filter too long)");
  return r;
}

VectorXd design_filter(Rates r) {
  if (r.p == 1 && r.q == 1) return VectorXd::Ones(1);
  const int pqmax = std::max(r.p, r.q);
  const Index half = static_cast<Index>(kHalfLengthFactor) * pqmax;
  const Index L = 2 * half + 1;
  const double i0_beta = bessel_i0(kKaiserBeta);
  VectorXd h(L);
  for (Index t = 0; t < L; ++t) {
    const double k = static_cast<double>(t - half);
    const double firls = sinc(k / pqmax) / pqmax;
    const double u = k / static_cast<double>(half);
    const double kaiser = bessel_i0(kKaiserBeta * std::sqrt(std::max(0.0, 1.0 - u * u))) / i0_beta;
    h(t) = r.p * firls * kaiser;
  }
  return h;
}

// Dot product of n taps with n contiguous samples, 8 interleaved partial sums (vectorisable,
// and the same rounding whatever the data's address).
inline double dot(const double* a, const double* b, Index n) {
  double acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  Index j = 0;
  for (; j + 8 <= n; j += 8)
    for (int l = 0; l < 8; ++l) acc[l] += a[j + l] * b[j + l];
  for (; j < n; ++j) acc[0] += a[j] * b[j];
  return ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
}

// The p polyphase branches of h, each reversed so that it meets the input in increasing time.
struct Polyphase {
  Index p = 1, q = 1, half = 0, width = 0;  // width = taps of the longest branch
  std::vector<Index> taps;                  // taps of branch phi
  std::vector<double> coef;                 // branch phi at [phi * width, phi * width + taps[phi])

  Polyphase(const VectorXd& h, Rates r) : p(r.p), q(r.q), half((h.size() - 1) / 2) {
    const Index L = h.size();
    width = (L + p - 1) / p;
    taps.assign(static_cast<std::size_t>(p), 0);
    coef.assign(static_cast<std::size_t>(p * width), 0.0);
    for (Index phi = 0; phi < p; ++phi) {
      const Index K = phi < L ? (L - phi + p - 1) / p : 0;
      taps[static_cast<std::size_t>(phi)] = K;
      for (Index k = 0; k < K; ++k) coef[static_cast<std::size_t>(phi * width + K - 1 - k)] = h(phi + k * p);
    }
  }

  // Output i of one column x (length rows).
  double output(const double* x, Index rows, Index i) const {
    const Index m = i * q + half;  // filter index of input sample 0 (times p)
    const Index phi = m % p, n0 = m / p;
    const Index K = taps[static_cast<std::size_t>(phi)];
    const Index first = n0 - K + 1;  // input sample met by the first reversed tap
    const Index j_lo = std::max<Index>(0, -first);
    const Index j_hi = std::min<Index>(K, rows - first);  // exclusive
    if (j_hi <= j_lo) return 0.0;
    return dot(coef.data() + phi * width + j_lo, x + first + j_lo, j_hi - j_lo);
  }
};

void require_finite(const Eigen::Ref<const MatrixXd>& x, const char* who) {
  if (x.allFinite()) return;
  for (Index c = 0; c < x.cols(); ++c)
    for (Index r = 0; r < x.rows(); ++r)
      if (!std::isfinite(x(r, c)))
        throw InvalidArgument(std::string(who) + ": x(" + std::to_string(r) + ", " +
                              std::to_string(c) + ") is not finite");
}

}  // namespace

VectorXd resample_filter(int p, int q) { return design_filter(reduce(p, q, "resample_filter")); }

MatrixXd resample(const Eigen::Ref<const MatrixXd>& x, int p, int q) {
  const Rates r = reduce(p, q, "resample");
  require_finite(x, "resample");
  if (r.p == 1 && r.q == 1) return x;
  const Polyphase poly(design_filter(r), r);
  const Index rows = x.rows(), cols = x.cols();
  const Index out_rows = (rows * r.p + r.q - 1) / r.q;
  MatrixXd y(out_rows, cols);
  const Index blocks = (out_rows + kOutputBlock - 1) / kOutputBlock;
  const Index tasks = blocks * cols;
  const int threads = tasks > 1 ? kernel_threads() : 1;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (Index t = 0; t < tasks; ++t) {
    const Index c = t / blocks, i0 = (t % blocks) * kOutputBlock;
    const Index i1 = std::min(out_rows, i0 + kOutputBlock);
    const double* xc = x.col(c).data();
    double* yc = y.col(c).data();
    for (Index i = i0; i < i1; ++i) yc[i] = poly.output(xc, rows, i);
  }
  return y;
}

MatrixXd decimate(const Eigen::Ref<const MatrixXd>& x, int n, Index offset) {
  if (n < 1) throw InvalidArgument("decimate: n = " + std::to_string(n) + " must be >= 1");
  if (offset < 0)
    throw InvalidArgument("decimate: offset = " + std::to_string(offset) + " must be >= 0");
  const Index rows = offset < x.rows() ? (x.rows() - offset + n - 1) / n : 0;
  MatrixXd y(rows, x.cols());
  for (Index k = 0; k < rows; ++k) y.row(k) = x.row(offset + k * n);
  return y;
}

namespace {

// Row t of the result is y's row index(t), clamped to the last row (padding).
template <class RowOf>
MatrixXd upsample_rows(const char* name, const Eigen::Ref<const MatrixXd>& y, int factor, Index length, RowOf index) {
  if (factor < 1) throw InvalidArgument(std::string(name) + ": factor = " + std::to_string(factor) + " must be >= 1");
  if (length < 0) throw InvalidArgument(std::string(name) + ": length = " + std::to_string(length) + " must be >= 0");
  if (y.rows() == 0 && length > 0)
    throw InvalidArgument(std::string(name) + ": y has no rows to hold for length = " + std::to_string(length));
  MatrixXd out(length, y.cols());
  for (Index t = 0; t < length; ++t) out.row(t) = y.row(std::min(index(t), y.rows() - 1));
  return out;
}

}  // namespace

MatrixXd upsample_hold(const Eigen::Ref<const MatrixXd>& y, int factor, Index length) {
  return upsample_rows("upsample_hold", y, factor, length, [&](Index t) { return t / factor; });
}

MatrixXd upsample_nearest(const Eigen::Ref<const MatrixXd>& y, int factor, Index length) {
  return upsample_rows("upsample_nearest", y, factor, length, [&](Index t) { return nearest_row(t, factor); });
}

Index nearest_row_begin(Index k, int factor, Index rows, Index length) {
  if (factor < 1)
    throw InvalidArgument("nearest_row_begin: factor = " + std::to_string(factor) + " must be >= 1");
  if (k <= 0) return 0;
  if (k >= rows) return length;
  return std::clamp<Index>(k * factor - factor / 2, 0, length);
}

}  // namespace rcnav::kernels
