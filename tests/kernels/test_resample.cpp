// Matlab-compatible resample, its filter, decimate and upsample_hold.
//
// Independent truths: (1) the firls closed form checked against a numerical least-squares fit
// of the ideal lowpass; (2) Matlab's kaiser.m transcribed with std::cyl_bessel_i; (3) Matlab's
// resample.m transcribed literally (zero-padding of h, a naive upfirdn = upsample, full
// convolution, downsample, then the delay cut), compared with the library's polyphase code;
// (4) signal properties: lengths, sines below the new Nyquist and constants preserved.
#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <vector>

#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/resample.hpp"
#include "rcnav/kernels/threading.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_kernels_resample {

using namespace rcnav;
using namespace rcnav::kernels;

namespace {

constexpr double kPi = std::numbers::pi;

double msinc(double x) { return x == 0.0 ? 1.0 : std::sin(kPi * x) / (kPi * x); }

// Matlab kaiser(L, beta) for odd L, as kaiser.m computes it (half window, then mirrored).
std::vector<double> matlab_kaiser(int L, double beta) {
  const int n = (L + 1) / 2;
  const double xind = static_cast<double>(L - 1) * (L - 1);
  std::vector<double> half(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double xi = 4.0 * k * k;
    half[static_cast<std::size_t>(k)] =
        std::cyl_bessel_i(0.0, beta * std::sqrt(1.0 - xi / xind)) / std::cyl_bessel_i(0.0, beta);
  }
  std::vector<double> w;
  for (int k = n - 1; k >= 1; --k) w.push_back(half[static_cast<std::size_t>(k)]);
  for (int k = 0; k < n; ++k) w.push_back(half[static_cast<std::size_t>(k)]);
  return w;
}

// Matlab's filter for reduced (p, q): p * firls(L-1, [0 2fc 2fc 1], [1 1 0 0]) .* kaiser(L, 5)'.
std::vector<double> matlab_filter(int p, int q) {
  const int pqmax = std::max(p, q);
  const double fc = 0.5 / pqmax;
  const int L = 2 * 10 * pqmax + 1, M = (L - 1) / 2;
  const std::vector<double> w = matlab_kaiser(L, 5.0);
  std::vector<double> h(static_cast<std::size_t>(L));
  for (int t = 0; t < L; ++t)
    h[static_cast<std::size_t>(t)] = p * 2 * fc * msinc(2 * fc * (t - M)) * w[static_cast<std::size_t>(t)];
  return h;
}

// resample.m line by line (1-based Matlab indices turned 0-based), for one column.
VectorXd matlab_resample(const VectorXd& x, int p, int q) {
  const int g = std::gcd(p, q);
  p /= g;
  q /= g;
  if (p == 1 && q == 1) return x;
  std::vector<double> h = matlab_filter(p, q);
  const int L = static_cast<int>(h.size());
  double Lhalf = (L - 1) / 2.0;
  const int Lx = static_cast<int>(x.size());
  const int nz = static_cast<int>(std::floor(q - std::fmod(Lhalf, q)));
  h.insert(h.begin(), static_cast<std::size_t>(nz), 0.0);
  Lhalf += nz;
  const int delay = static_cast<int>(std::floor(std::ceil(Lhalf) / q));
  const auto ceil_div = [](long a, long b) { return (a + b - 1) / b; };
  int nz1 = 0;
  while (ceil_div((Lx - 1L) * p + static_cast<long>(h.size()) + nz1, q) - delay < ceil_div(long(Lx) * p, q))
    ++nz1;
  h.insert(h.end(), static_cast<std::size_t>(nz1), 0.0);
  // upfirdn: upsample by p (p - 1 zeros after each sample), full convolution, keep every q-th.
  std::vector<double> up(static_cast<std::size_t>((Lx - 1) * p + 1), 0.0);
  for (int n = 0; n < Lx; ++n) up[static_cast<std::size_t>(n * p)] = x(n);
  const std::size_t conv_len = up.size() + h.size() - 1;
  std::vector<double> conv(conv_len, 0.0);
  for (std::size_t i = 0; i < up.size(); ++i)
    for (std::size_t j = 0; j < h.size(); ++j) conv[i + j] += up[i] * h[j];
  std::vector<double> y;
  for (std::size_t k = 0; k < conv_len; k += static_cast<std::size_t>(q)) y.push_back(conv[k]);
  const int Ly = static_cast<int>(ceil_div(long(Lx) * p, q));
  VectorXd out(Ly);
  for (int i = 0; i < Ly; ++i) out(i) = y[static_cast<std::size_t>(delay + i)];
  return out;
}

VectorXd random_vector(Index n, std::uint64_t seed) {
  Rng rng(seed);
  VectorXd v(n);
  for (Index i = 0; i < n; ++i) v(i) = rng.normal();
  return v;
}

}  // namespace

TEST_CASE("the output has ceil(rows * p / q) rows", "[resample]") {
  for (Index len : {0, 1, 2, 9, 10, 11, 99, 1001})
    for (auto [p, q] : std::vector<std::pair<int, int>>{{1, 10}, {1, 3}, {2, 3}, {3, 2}, {10, 1},
                                                        {7, 30}, {4, 4}, {6, 4}}) {
      const MatrixXd y = resample(MatrixXd::Ones(len, 2), p, q);
      INFO("len " << len << " p " << p << " q " << q);
      REQUIRE(y.rows() == (len * p + q - 1) / q);
      REQUIRE(y.cols() == 2);
    }
}

TEST_CASE("firls has the closed form 2 fc sinc(2 fc (t - M)) (numerical least squares)",
          "[resample][filter]") {
  // Type-I FIR A(w) = a_0 + sum_k 2 a_k cos(k w) fitted to the ideal lowpass D(w) = [w < wc]
  // in least squares over [0, pi] (Matlab firls, unit weights), solved by quadrature.
  const int M = 20;               // (1, 2): L = 41
  const double wc = kPi * 0.5;    // 2 fc = 1/2 of Nyquist
  const int points = 20000;       // midpoint rule, per band
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(M + 1, M + 1);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(M + 1);
  for (int band = 0; band < 2; ++band) {
    const double lo = band == 0 ? 0.0 : wc, hi = band == 0 ? wc : kPi, d = band == 0 ? 1.0 : 0.0;
    const double dw = (hi - lo) / points;
    for (int i = 0; i < points; ++i) {
      const double w = lo + (i + 0.5) * dw;
      Eigen::VectorXd c(M + 1);
      c(0) = 1.0;
      for (int k = 1; k <= M; ++k) c(k) = 2.0 * std::cos(k * w);
      G.noalias() += dw * c * c.transpose();
      b += dw * d * c;
    }
  }
  const Eigen::VectorXd a = G.ldlt().solve(b);
  for (int k = 0; k <= M; ++k) REQUIRE(a(k) == Approx(0.5 * msinc(0.5 * k)).margin(1e-6));
}

TEST_CASE("resample_filter is p * firls .* kaiser(L, 5), Matlab's h", "[resample][filter]") {
  // Matlab's kaiser.m form against the textbook I0(beta sqrt(1 - ((t - M)/M)^2)) / I0(beta).
  const std::vector<double> w = matlab_kaiser(41, 5.0);
  for (int t = 0; t < 41; ++t) {
    const double u = (t - 20) / 20.0;
    REQUIRE(w[static_cast<std::size_t>(t)] ==
            Approx(std::cyl_bessel_i(0.0, 5.0 * std::sqrt(1 - u * u)) / std::cyl_bessel_i(0.0, 5.0))
                .epsilon(1e-14));
  }
  for (auto [p, q] : std::vector<std::pair<int, int>>{{1, 2}, {1, 10}, {3, 2}, {2, 6}}) {
    const VectorXd h = resample_filter(p, q);
    const int g = std::gcd(p, q);
    const std::vector<double> ref = matlab_filter(p / g, q / g);
    REQUIRE(h.size() == static_cast<Index>(ref.size()));
    for (Index t = 0; t < h.size(); ++t)
      REQUIRE(h(t) == Approx(ref[static_cast<std::size_t>(t)]).margin(1e-15).epsilon(1e-13));
  }
  // (1, 2): 41 taps, centre tap p * 2 fc = 1/2, even symmetric, zeros of the sinc at even offsets.
  const VectorXd h = resample_filter(1, 2);
  REQUIRE(h.size() == 41);
  REQUIRE(h(20) == Approx(0.5).epsilon(1e-15));
  for (Index k = 1; k <= 20; ++k) {
    REQUIRE(h(20 - k) == h(20 + k));
    if (k % 2 == 0) REQUIRE(std::abs(h(20 + k)) < 1e-16);  // sin(pi k) rounds to ~1e-16
  }
  REQUIRE(resample_filter(5, 5).size() == 1);
}

TEST_CASE("the polyphase resample equals a literal transcription of Matlab's resample.m",
          "[resample][matlab]") {
  for (auto [p, q] : std::vector<std::pair<int, int>>{{1, 10}, {1, 2}, {2, 3}, {3, 2}, {10, 1},
                                                      {3, 7}, {2, 20}, {5, 5}})
    for (Index len : {1, 5, 37, 250}) {
      const VectorXd x = random_vector(len, 100 + len);
      const VectorXd ref = matlab_resample(x, p, q);
      const MatrixXd y = resample(x, p, q);
      INFO("p " << p << " q " << q << " len " << len);
      REQUIRE(y.rows() == ref.size());
      REQUIRE((y.col(0) - ref).cwiseAbs().maxCoeff() < 1e-13);
    }
}

TEST_CASE("a sine well below the new Nyquist frequency passes unchanged", "[resample]") {
  // Interior only: within a filter half-length (10 output samples) of the ends, Matlab's
  // resample assumes zeros outside the signal.
  struct Case { int p, q; double f; };  // f in cycles per input sample
  for (const Case c : {Case{1, 10, 0.004}, Case{1, 30, 0.0015}, Case{2, 3, 0.03}, Case{10, 1, 0.02},
                       Case{3, 2, 0.05}}) {
    const Index len = 3000;
    VectorXd x(len);
    for (Index n = 0; n < len; ++n) x(n) = std::sin(2 * kPi * c.f * n + 0.3);
    const MatrixXd y = resample(x, c.p, c.q);
    const Index margin = 12 * std::max(c.p, c.q) * c.p / c.q + 12;
    double err = 0.0;
    for (Index i = margin; i < y.rows() - margin; ++i) {
      const double t = static_cast<double>(i) * c.q / c.p;  // output i sits at input time t
      err = std::max(err, std::abs(y(i, 0) - std::sin(2 * kPi * c.f * t + 0.3)));
    }
    INFO("p " << c.p << " q " << c.q);
    REQUIRE(err < 1e-3);
  }
}

TEST_CASE("a constant stays constant in the interior, scaled by the filter's DC gain",
          "[resample]") {
  const MatrixXd x = MatrixXd::Constant(500, 1, 3.0);
  const MatrixXd y = resample(x, 1, 10);
  const double gain = resample_filter(1, 10).sum();  // p = 1: one polyphase branch
  for (Index i = 15; i < y.rows() - 15; ++i) REQUIRE(y(i, 0) == Approx(3.0 * gain).epsilon(1e-13));
  REQUIRE(std::abs(gain - 1.0) < 1e-3);
  const MatrixXd z = resample(x, 3, 2);
  for (Index i = 40; i < z.rows() - 40; ++i) REQUIRE(std::abs(z(i, 0) - 3.0) < 3e-3);
}

TEST_CASE("columns are resampled independently, gcd-reduced, with any thread count",
          "[resample][threads]") {
  MatrixXd x(20000, 3);
  for (Index c = 0; c < 3; ++c) x.col(c) = random_vector(20000, 200 + c);
  set_thread_count(1);
  const MatrixXd y1 = resample(x, 1, 10);
  set_thread_count(2);
  const MatrixXd y2 = resample(x, 1, 10);
  set_thread_count(0);
  REQUIRE(y1 == y2);
  for (Index c = 0; c < 3; ++c) REQUIRE(resample(x.col(c), 1, 10) == y1.col(c));
  REQUIRE(resample(x, 3, 30) == y1);
  REQUIRE(resample(x.topRows(50), 4, 4) == x.topRows(50));
}

TEST_CASE("resample rejects bad rates and non-finite samples", "[resample][errors]") {
  const MatrixXd x = MatrixXd::Ones(10, 1);
  REQUIRE_THROWS_AS(resample(x, 0, 1), InvalidArgument);
  REQUIRE_THROWS_AS(resample(x, 1, -2), InvalidArgument);
  REQUIRE_THROWS_AS(resample_filter(0, 3), InvalidArgument);
  MatrixXd bad = x;
  bad(4, 0) = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_THROWS_AS(resample(bad, 1, 2), InvalidArgument);
}

TEST_CASE("decimate keeps every n-th row from an offset", "[decimate]") {
  MatrixXd x(10, 2);
  for (Index r = 0; r < 10; ++r) x.row(r) << r, -r;
  const MatrixXd y = decimate(x, 3);
  REQUIRE(y.rows() == 4);
  for (Index k = 0; k < 4; ++k) REQUIRE(y(k, 0) == 3 * k);
  const MatrixXd z = decimate(x, 4, 2);
  REQUIRE(z.rows() == 2);
  REQUIRE(z(0, 0) == 2);
  REQUIRE(z(1, 1) == -6);
  REQUIRE(decimate(x, 1) == x);
  REQUIRE(decimate(x, 3, 10).rows() == 0);
  REQUIRE_THROWS_AS(decimate(x, 0), InvalidArgument);
  REQUIRE_THROWS_AS(decimate(x, 2, -1), InvalidArgument);
}

TEST_CASE("upsample_hold repeats rows and cuts or pads to the length", "[upsample]") {
  MatrixXd y(3, 1);
  y << 1, 2, 3;
  const MatrixXd a = upsample_hold(y, 2, 5);
  REQUIRE(a.rows() == 5);
  REQUIRE(a(0, 0) == 1);
  REQUIRE(a(1, 0) == 1);
  REQUIRE(a(2, 0) == 2);
  REQUIRE(a(4, 0) == 3);
  const MatrixXd b = upsample_hold(y, 2, 9);  // padded with the last row
  REQUIRE(b(5, 0) == 3);
  REQUIRE(b(8, 0) == 3);
  REQUIRE(upsample_hold(y, 1, 3) == y);
  // Round trip with decimate: holding then decimating gives the rows back.
  REQUIRE(decimate(upsample_hold(y, 4, 12), 4) == y);
  REQUIRE_THROWS_AS(upsample_hold(y, 0, 3), InvalidArgument);
  REQUIRE_THROWS_AS(upsample_hold(y, 2, -1), InvalidArgument);
  REQUIRE_THROWS_AS(upsample_hold(MatrixXd(0, 1), 2, 3), InvalidArgument);
}

TEST_CASE("upsample_nearest gives each original row the nearest reservoir row", "[upsample]") {
  MatrixXd y(3, 1);
  y << 1, 2, 3;
  // factor 4: reservoir row k stands at original time 4k, so rows 0-1 -> 1, 2-5 -> 2, 6.. -> 3.
  const MatrixXd a = upsample_nearest(y, 4, 12);
  const std::vector<double> want{1, 1, 2, 2, 2, 2, 3, 3, 3, 3, 3, 3};
  REQUIRE(a.rows() == 12);
  for (Index t = 0; t < 12; ++t) REQUIRE(a(t, 0) == want[static_cast<std::size_t>(t)]);
  // Odd factor: the window is centred (3k - 1 .. 3k + 1).
  const MatrixXd b = upsample_nearest(y, 3, 7);
  REQUIRE(b(1, 0) == 1);
  REQUIRE(b(2, 0) == 2);
  REQUIRE(b(4, 0) == 2);
  REQUIRE(b(5, 0) == 3);
  REQUIRE(upsample_nearest(y, 1, 3) == y);
  // The aligned inverse of decimate: decimating the upsampled rows gives them back.
  REQUIRE(decimate(upsample_nearest(y, 4, 12), 4) == y);
  REQUIRE(decimate(upsample_nearest(y, 5, 15), 5) == y);
  REQUIRE_THROWS_AS(upsample_nearest(y, 0, 3), InvalidArgument);
  REQUIRE_THROWS_AS(upsample_nearest(y, 2, -1), InvalidArgument);
  REQUIRE_THROWS_AS(upsample_nearest(MatrixXd(0, 1), 2, 3), InvalidArgument);
}

TEST_CASE("nearest_row rounds t / factor, ties to the later row", "[upsample]") {
  REQUIRE(nearest_row(0, 50) == 0);
  REQUIRE(nearest_row(24, 50) == 0);
  REQUIRE(nearest_row(25, 50) == 1);  // the tie
  REQUIRE(nearest_row(74, 50) == 1);
  REQUIRE(nearest_row(75, 50) == 2);
  REQUIRE(nearest_row(1, 2) == 1);
  REQUIRE(nearest_row(7, 1) == 7);
}

TEST_CASE("nearest_row_begin delimits the original rows upsample_nearest gives each reservoir row",
          "[upsample]") {
  for (int factor : {1, 2, 3, 4, 7, 50}) {
    for (Index rows : {1, 2, 5, 13}) {
      for (Index length : {rows * factor, rows * factor - factor / 2, rows * factor + 3}) {
        if (length < 0) continue;
        MatrixXd y(rows, 1);
        for (Index k = 0; k < rows; ++k) y(k, 0) = static_cast<double>(k);
        const MatrixXd up = upsample_nearest(y, factor, length);
        REQUIRE(nearest_row_begin(0, factor, rows, length) == 0);
        REQUIRE(nearest_row_begin(rows, factor, rows, length) == length);
        for (Index k = 0; k < rows; ++k) {
          const Index a = nearest_row_begin(k, factor, rows, length);
          const Index b = nearest_row_begin(k + 1, factor, rows, length);
          REQUIRE(a <= b);
          for (Index t = a; t < b; ++t) {
            REQUIRE(up(t, 0) == static_cast<double>(k));
            REQUIRE(std::min(nearest_row(t, factor), rows - 1) == k);
          }
        }
      }
    }
  }
}

}  // namespace rcnav_test_kernels_resample
