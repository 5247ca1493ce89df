// FastICA: centring, PCA whitening, symmetric or deflationary fixed-point iteration, sign and
// kurtosis ordering (fastica.hpp). The data passes live in detail/fastica_passes.cpp.
#include "rcnav/kernels/fastica.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "detail/column_sums.hpp"
#include "detail/eigen_serial_scope.hpp"
#include "detail/fastica_passes.hpp"
#include "detail/huge_pages.hpp"
#include "detail/message.hpp"
#include "detail/parallel.hpp"
#include "detail/ridge_lapack.hpp"
#include "detail/sfa_products.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"

namespace rcnav::kernels {
namespace {

using detail::RowMatrix;

// W <- (W W')^-1/2 W by the eigendecomposition of W W'.
MatrixXd symmetric_decorrelation(const MatrixXd& W) {
  MatrixXd E = W * W.transpose();
  const VectorXd d = detail::symmetric_eigen_inplace(E);
  if (!d.allFinite() || !(d(0) > 1e-12 * d(d.size() - 1)))
    throw NumericalError(detail::message("FastICA: W W' is numerically singular (eigenvalues ",
                                         d(0), " .. ", d(d.size() - 1), ")"));
  const MatrixXd root = E * d.cwiseSqrt().cwiseInverse().asDiagonal() * E.transpose();
  return root * W;
}

// w <- w - W_prev' W_prev w, then unit length (deflation).
void orthonormalise_against(VectorXd& w, const MatrixXd& W, Index found) {
  if (found > 0) {
    const auto prev = W.topRows(found);
    const VectorXd proj = prev * w;
    w.noalias() -= prev.transpose() * proj;
  }
  const double norm = w.norm();
  if (!(norm > 1e-300) || !std::isfinite(norm))
    throw NumericalError(detail::message("FastICA: unit ", found,
                                         " collapsed to zero during deflation"));
  w /= norm;
}

struct Whitening {
  VectorXd mean;  // n
  MatrixXd K;     // n x k: z = K' (x - mean)
  RowMatrix Z;    // T x k whitened data
};

Whitening whiten(const Eigen::Ref<const MatrixXd>& X, Index k, double cutoff) {
  const Index T = X.rows(), n = X.cols();
  Whitening w;
  const double cheap = static_cast<double>(T) * static_cast<double>(n);
  const MatrixXd sums = detail::grouped_sum(
      T, MatrixXd::Zero(1, n), cheap, [&](Index r0, Index rows, MatrixXd& acc, RowMatrix&) {
        auto row = acc.row(0);
        detail::add_column_sums(X.middleRows(r0, rows), row);
      });
  w.mean = sums.row(0).transpose() / static_cast<double>(T);
  const MatrixXd C = detail::grouped_sum(
                         T, MatrixXd::Zero(n, n), cheap * static_cast<double>(n),
                         [&](Index r0, Index rows, MatrixXd& acc, RowMatrix& Xc) {
                           Xc = X.middleRows(r0, rows).rowwise() - w.mean.transpose();
                           acc.noalias() += Xc.transpose() * Xc;
                         }) /
                     static_cast<double>(T);
  MatrixXd V = C;
  const VectorXd d = detail::symmetric_eigen_inplace(V);  // ascending
  const double d_max = d(n - 1), d_low = d(n - k);
  if (!d.allFinite() || !(d_max > 0.0) || !(d_low > cutoff * d_max))
    throw NumericalError(detail::message(
        "FastICA: components = ", k, " but the input covariance has only ",
        (d.array() > cutoff * std::max(d_max, 0.0)).count(),
        " non-degenerate directions (eigenvalue > relative_cutoff ", cutoff, " x largest ", d_max,
        "); use fewer components"));
  w.K.resize(n, k);
  for (Index j = 0; j < k; ++j) w.K.col(j) = V.col(n - 1 - j) / std::sqrt(d(n - 1 - j));

  // Z = (X - mean) K over fixed row chunks (no reduction: any split gives the same numbers).
  w.Z.resize(T, k);
  detail::advise_huge_pages(w.Z.data(), static_cast<std::size_t>(w.Z.size()) * sizeof(double));
  const VectorXd offset = w.K.transpose() * w.mean;
  const Index chunks = (T + kIcaChunkRows - 1) / kIcaChunkRows;
  detail::parallel_run(cheap * static_cast<double>(k) < 4.0e6 ? 1 : kernel_threads(),
                       [&](int t, int nt) {
                         detail::EigenSerialScope serial;
                         for (Index c = t; c < chunks; c += nt) {
                           const Index r0 = c * kIcaChunkRows;
                           const Index rows = std::min(kIcaChunkRows, T - r0);
                           auto Zc = w.Z.middleRows(r0, rows);
                           Zc.noalias() = X.middleRows(r0, rows) * w.K;
                           Zc.rowwise() -= offset.transpose();
                         }
                       });
  return w;
}

MatrixXd initial_weights(Index k, std::uint64_t seed) {
  Rng rng(derive_seed(seed, {1}));
  MatrixXd W0(k, k);
  for (Index i = 0; i < k; ++i)
    for (Index j = 0; j < k; ++j) W0(i, j) = rng.normal();
  return W0;
}

}  // namespace

IcaNonlinearity ica_nonlinearity_from_name(std::string_view name) {
  if (name == "pow3") return IcaNonlinearity::pow3;
  if (name == "gauss") return IcaNonlinearity::gauss;
  throw InvalidArgument(detail::message("FastICA: fun '", name, "' is not pow3 or gauss"));
}

IcaDecorrelation ica_decorrelation_from_name(std::string_view name) {
  if (name == "symmetric") return IcaDecorrelation::symmetric;
  if (name == "deflation") return IcaDecorrelation::deflation;
  throw InvalidArgument(
      detail::message("FastICA: decorrelation '", name, "' is not symmetric or deflation"));
}

std::string to_string(IcaNonlinearity f) { return f == IcaNonlinearity::pow3 ? "pow3" : "gauss"; }
std::string to_string(IcaDecorrelation d) {
  return d == IcaDecorrelation::symmetric ? "symmetric" : "deflation";
}

void FastIcaOptions::validate() const {
  if (components < 1)
    throw InvalidArgument(detail::message("FastIcaOptions: components = ", components, " must be >= 1"));
  if (!(tolerance > 0.0) || !std::isfinite(tolerance))
    throw InvalidArgument(detail::message("FastIcaOptions: tolerance = ", tolerance, " must be > 0"));
  if (max_iterations < 1)
    throw InvalidArgument(
        detail::message("FastIcaOptions: max_iterations = ", max_iterations, " must be >= 1"));
  if (!(relative_cutoff >= 0.0 && relative_cutoff < 1.0))
    throw InvalidArgument(detail::message("FastIcaOptions: relative_cutoff = ", relative_cutoff,
                                          " must be in [0, 1)"));
  if (fun != IcaNonlinearity::pow3 && fun != IcaNonlinearity::gauss)
    throw InvalidArgument("FastIcaOptions: fun is not pow3 or gauss");
  if (decorrelation != IcaDecorrelation::symmetric && decorrelation != IcaDecorrelation::deflation)
    throw InvalidArgument("FastIcaOptions: decorrelation is not symmetric or deflation");
}

FastIcaModel::FastIcaModel(VectorXd mean, MatrixXd unmixing, VectorXd kurtosis, int iterations,
                           bool converged)
    : mean_(std::move(mean)),
      kurtosis_(std::move(kurtosis)),
      unmixing_(std::move(unmixing)),
      iterations_(iterations),
      converged_(converged) {
  if (mean_.size() != unmixing_.cols() || kurtosis_.size() != unmixing_.rows() ||
      unmixing_.size() == 0)
    throw InvalidArgument(detail::message("FastIcaModel: shapes do not fit: mean ", mean_.size(),
                                          ", unmixing ", unmixing_.rows(), " x ", unmixing_.cols(),
                                          ", kurtosis ", kurtosis_.size()));
  if (!mean_.allFinite() || !unmixing_.allFinite() || !kurtosis_.allFinite())
    throw InvalidArgument("FastIcaModel: parts hold NaN or Inf");
}

MatrixXd FastIcaModel::transform(const Eigen::Ref<const MatrixXd>& X) const {
  if (X.cols() != inputs())
    throw InvalidArgument(detail::message("FastIcaModel::transform: X has ", X.cols(),
                                          " columns, the model ", inputs(), " inputs"));
  const MatrixXd E = unmixing_.transpose();
  const VectorXd offset = unmixing_ * mean_;
  return detail::chunked_affine_product(X, E, offset);
}

FastIcaModel fit_fastica(const Eigen::Ref<const MatrixXd>& X, const FastIcaOptions& options) {
  options.validate();
  const Index T = X.rows(), n = X.cols(), k = options.components;
  if (T < 2) throw InvalidArgument(detail::message("FastICA: ", T, " samples; need at least 2"));
  if (k > n)
    throw InvalidArgument(detail::message("FastIcaOptions: components = ", k, " exceeds the ", n,
                                          " input dimensions"));
  if (!X.allFinite()) {
    for (Index c = 0; c < n; ++c)
      for (Index r = 0; r < T; ++r)
        if (!std::isfinite(X(r, c)))
          throw InvalidArgument(detail::message("FastICA: X(", r, ", ", c, ") = ", X(r, c),
                                                " is not finite"));
  }

  const Whitening wh = whiten(X, k, options.relative_cutoff);
  detail::EigenSerialScope serial;  // small k x k algebra: serial and deterministic
  const double inv_T = 1.0 / static_cast<double>(T);
  const MatrixXd W0 = initial_weights(k, options.seed);
  MatrixXd W(k, k);
  int iterations = 0;
  bool converged = false;

  if (options.decorrelation == IcaDecorrelation::symmetric) {
    W = symmetric_decorrelation(W0);
    for (int it = 1; it <= options.max_iterations; ++it) {
      const MatrixXd acc = detail::symmetric_pass(wh.Z, W, options.fun);
      // w_i+ = E{z g(u_i)} - E{g'(u_i)} w_i
      const MatrixXd Wp = acc.topRows(k) * inv_T -
                          (acc.row(k).transpose() * inv_T).asDiagonal() * W;
      const MatrixXd W1 = symmetric_decorrelation(Wp);
      const double lim =
          ((W1 * W.transpose()).diagonal().cwiseAbs().array() - 1.0).abs().maxCoeff();
      W = W1;
      iterations = it;
      if (lim < options.tolerance) {
        converged = true;
        break;
      }
    }
  } else {
    converged = true;
    for (Index p = 0; p < k; ++p) {
      VectorXd w = W0.row(p).transpose();
      orthonormalise_against(w, W, p);
      bool unit_converged = false;
      int used = 0;
      for (int it = 1; it <= options.max_iterations; ++it) {
        const MatrixXd acc = detail::unit_pass(wh.Z, w, options.fun);
        VectorXd wp = acc.col(0).head(k) * inv_T - (acc(k, 0) * inv_T) * w;
        orthonormalise_against(wp, W, p);
        const double lim = std::abs(std::abs(wp.dot(w)) - 1.0);
        w = wp;
        used = it;
        if (lim < options.tolerance) {
          unit_converged = true;
          break;
        }
      }
      W.row(p) = w.transpose();
      iterations = std::max(iterations, used);
      converged = converged && unit_converged;
    }
  }

  // Signs (third moment >= 0) and order (signed kurtosis (7.15), highest first).
  const MatrixXd m = detail::moment_pass(wh.Z, W) * inv_T;
  VectorXd kurt(k);
  for (Index i = 0; i < k; ++i) {
    kurt(i) = m(2, i) / (m(0, i) * m(0, i)) - 3.0;
    if (m(1, i) < 0.0) W.row(i) = -W.row(i);
  }
  std::vector<Index> order(static_cast<std::size_t>(k));
  std::iota(order.begin(), order.end(), Index{0});
  std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) { return kurt(a) > kurt(b); });
  MatrixXd Wsorted(k, k);
  VectorXd kurt_sorted(k);
  for (Index i = 0; i < k; ++i) {
    Wsorted.row(i) = W.row(order[static_cast<std::size_t>(i)]);
    kurt_sorted(i) = kurt(order[static_cast<std::size_t>(i)]);
  }
  MatrixXd unmixing = Wsorted * wh.K.transpose();  // k x n
  return FastIcaModel(wh.mean, std::move(unmixing), std::move(kurt_sorted), iterations, converged);
}

}  // namespace rcnav::kernels
