// Spectral radius: dense eigenvalues (Eigen) for small matrices, Arnoldi (Spectra) above.
#include "rcnav/kernels/spectral.hpp"

#include <Eigen/Eigenvalues>
#include <Spectra/GenEigsSolver.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "detail/eigen_serial_scope.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/threading.hpp"

namespace rcnav::kernels {
namespace {

// Krylov subspace sizes tried in turn when Arnoldi does not converge.
constexpr Index kArnoldiNcv[] = {20, 40, 80};
constexpr Index kArnoldiMaxRestarts = 1000;
// Rows per task of the parallel matrix-vector product: fixed, so results do not depend on
// the thread count (each row's dot product is always computed the same way).
constexpr Index kRowBlock = 256;

void validate(const SpectralOptions& o) {
  if (o.exact_up_to < 0)
    throw InvalidArgument("SpectralOptions: exact_up_to = " + std::to_string(o.exact_up_to) +
                          " must be >= 0");
  if (!(o.tolerance > 0.0 && o.tolerance < 1.0))
    throw InvalidArgument("SpectralOptions: tolerance = " + std::to_string(o.tolerance) +
                          " must be in (0, 1)");
}

void require_square(Index rows, Index cols, const char* who) {
  if (rows != cols || rows == 0)
    throw InvalidArgument(std::string(who) + ": W is " + std::to_string(rows) + " x " +
                          std::to_string(cols) + ", must be square and non-empty");
}

void require_finite(bool finite, const char* who) {
  if (!finite) throw InvalidArgument(std::string(who) + ": W contains NaN or Inf");
}

double exact_radius(const MatrixXd& W) {
  detail::EigenSerialScope serial;
  Eigen::EigenSolver<MatrixXd> solver(W, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success)
    throw NumericalError("spectral_radius: the dense eigen-solver did not converge");
  return solver.eigenvalues().cwiseAbs().maxCoeff();
}

// y = W x with W row-major (dense or CSR), rows split in fixed blocks over kernel_threads().
template <class RowMajorW>
class RowBlockProduct {
 public:
  using Scalar = double;
  explicit RowBlockProduct(const RowMajorW& W) : W_(W) {}
  Index rows() const { return W_.rows(); }
  Index cols() const { return W_.cols(); }
  void perform_op(const double* x_in, double* y_out) const {
    const Index n = W_.rows();
    const Eigen::Map<const VectorXd> x(x_in, W_.cols());
    Eigen::Map<VectorXd> y(y_out, n);
    const Index blocks = (n + kRowBlock - 1) / kRowBlock;
    const int threads = blocks > 1 ? kernel_threads() : 1;
#pragma omp parallel for schedule(static) num_threads(threads)
    for (Index b = 0; b < blocks; ++b) {
      const Index r0 = b * kRowBlock, nr = std::min(kRowBlock, n - r0);
      y.segment(r0, nr).noalias() = W_.middleRows(r0, nr) * x;
    }
  }

 private:
  const RowMajorW& W_;
};

template <class Op>
double arnoldi_radius(Op& op, const SpectralOptions& options) {
  const Index n = op.rows();
  VectorXd start(n);
  Rng rng(options.seed);
  for (Index i = 0; i < n; ++i) start(i) = rng.uniform(-0.5, 0.5);
  // Spectra's own dense algebra (restarts) must stay serial: see eigen_serial_scope.hpp.
  detail::EigenSerialScope serial;
  Index last_ncv = 0;
  for (Index ncv : kArnoldiNcv) {
    ncv = std::min(ncv, n);
    if (ncv <= last_ncv) break;
    last_ncv = ncv;
    Spectra::GenEigsSolver<Op> solver(op, 1, ncv);
    solver.init(start.data());
    solver.compute(Spectra::SortRule::LargestMagn, kArnoldiMaxRestarts, options.tolerance,
                   Spectra::SortRule::LargestMagn);
    if (solver.info() == Spectra::CompInfo::Successful) return std::abs(solver.eigenvalues()(0));
  }
  throw NumericalError("spectral_radius: Arnoldi did not converge (n = " + std::to_string(n) +
                       ", up to ncv = " + std::to_string(last_ncv) +
                       "); raise SpectralOptions::exact_up_to to use the dense solver");
}

// max |W_ij| over the stored entries (also for a W not in compressed mode); NaN if any is NaN.
double sparse_max_abs(const Eigen::SparseMatrix<double>& W, bool& finite) {
  double m = 0.0;
  finite = true;
  for (Index j = 0; j < W.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(W, j); it; ++it) {
      if (!std::isfinite(it.value())) finite = false;
      m = std::max(m, std::abs(it.value()));
    }
  return m;
}

// Arnoldi needs nev + 2 <= ncv <= n with nev = 1: tiny matrices always go to the dense solver.
bool use_exact(Index n, const SpectralOptions& options) { return n <= options.exact_up_to || n < 3; }

}  // namespace

double spectral_radius(const MatrixXd& W, const SpectralOptions& options) {
  validate(options);
  require_square(W.rows(), W.cols(), "spectral_radius");
  require_finite(W.allFinite(), "spectral_radius");
  if (W.cwiseAbs().maxCoeff() == 0.0) return 0.0;  // Arnoldi would break down on W = 0
  if (use_exact(W.rows(), options)) return exact_radius(W);
  const RowMajorMatrixX<double> Wr = W;
  RowBlockProduct<RowMajorMatrixX<double>> op(Wr);
  return arnoldi_radius(op, options);
}

double spectral_radius(const Eigen::SparseMatrix<double>& W, const SpectralOptions& options) {
  validate(options);
  require_square(W.rows(), W.cols(), "spectral_radius");
  bool finite = true;
  const double max_abs = sparse_max_abs(W, finite);
  require_finite(finite, "spectral_radius");
  if (max_abs == 0.0) return 0.0;
  if (use_exact(W.rows(), options)) return exact_radius(MatrixXd(W));
  const Eigen::SparseMatrix<double, Eigen::RowMajor> Wr = W;
  RowBlockProduct<Eigen::SparseMatrix<double, Eigen::RowMajor>> op(Wr);
  return arnoldi_radius(op, options);
}

namespace {
// Below this fraction of max |W_ij|, rho(W) is zero to rounding: rescaling would only amplify
// rounding noise (e.g. the eigenvalues of a nilpotent W).
constexpr double kZeroRadius = 1e-12;

void require_rho(double rho) {
  if (!(std::isfinite(rho) && rho >= 0.0))
    throw InvalidArgument("rescale_to_spectral_radius: rho = " + std::to_string(rho) +
                          " must be finite and >= 0");
}

double rescale_factor(double current, double max_abs, double rho) {
  if (!(current > kZeroRadius * max_abs))
    throw NumericalError("rescale_to_spectral_radius: rho(W) = 0 (zero or nilpotent W), cannot "
                         "rescale it to a spectral radius of " + std::to_string(rho));
  return rho / current;
}
}  // namespace

double rescale_to_spectral_radius(MatrixXd& W, double rho, const SpectralOptions& options) {
  require_rho(rho);
  const double current = spectral_radius(W, options);
  const double factor = rescale_factor(current, W.cwiseAbs().maxCoeff(), rho);
  W *= factor;
  return factor;
}

double rescale_to_spectral_radius(Eigen::SparseMatrix<double>& W, double rho,
                                  const SpectralOptions& options) {
  require_rho(rho);
  const double current = spectral_radius(W, options);
  bool finite = true;
  const double factor = rescale_factor(current, sparse_max_abs(W, finite), rho);
  W *= factor;
  return factor;
}

}  // namespace rcnav::kernels
