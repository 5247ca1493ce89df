#include "ridge_checks.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <string>

#include "eigen_serial_scope.hpp"
#include "rcnav/kernels/error.hpp"
#include "ridge_lapack.hpp"

namespace rcnav::kernels::detail {

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

void require_solvable(const GramAccumulator& gram, const char* who) {
  if (gram.features() < 1)
    throw InvalidArgument(std::string(who) + ": the Gram accumulator is empty (0 features)");
  if (gram.samples() < 1)
    throw InvalidArgument(std::string(who) + ": the Gram accumulator holds no samples");
  if (!gram.xtx().allFinite() || !gram.xty().allFinite())
    throw NumericalError(std::string(who) + ": the Gram sums overflowed (X'X or X'Y not finite)");
}

void require_lambda(double lambda, const char* who) {
  if (!(std::isfinite(lambda) && lambda >= 0.0))
    throw InvalidArgument(std::string(who) + ": lambda = " + format_number(lambda) +
                          " must be finite and >= 0");
}

std::vector<Index> unpenalized_set(std::vector<Index> unpenalized, Index features, const char* who) {
  for (Index i : unpenalized)
    if (i < 0 || i >= features)
      throw InvalidArgument(std::string(who) + ": unpenalized index " + std::to_string(i) +
                            " is outside [0, " + std::to_string(features) + ")");
  std::sort(unpenalized.begin(), unpenalized.end());
  unpenalized.erase(std::unique(unpenalized.begin(), unpenalized.end()), unpenalized.end());
  return unpenalized;
}

std::string singular_message(double lambda, const std::string& column) {
  const std::string where = column.empty() ? "" : " (" + column + " depends on the ones before it)";
  if (lambda == 0.0)
    return "X'X is singular (rank deficient); use a ridge lambda > 0" + where;
  return "X'X + lambda P is singular (lambda = " + format_number(lambda) +
         "): the unpenalised columns are rank deficient" + where;
}

void warn_once(const std::string& message) {
  static std::atomic<bool> warned{false};
  if (!warned.exchange(true))
    std::fprintf(stderr, "rcnav warning: %s (further such warnings are not shown)\n",
                 message.c_str());
}

void cholesky_solve_in_place(const MatrixXd& factor, MatrixXd& B) {
  if (B.size() == 0) return;  // Eigen's triangular solver does not accept empty right-hand sides
  const auto L = factor.triangularView<Eigen::Lower>();
  L.solveInPlace(B);
  L.adjoint().solveInPlace(B);
}

MatrixXd min_norm_solve(MatrixXd A, const MatrixXd& B, Index& rank) {
  EigenSerialScope serial;
  const VectorXd s = symmetric_eigen_inplace(A);  // A now holds the eigenvectors V
  const double s_max = s.size() > 0 ? std::max(s.maxCoeff(), 0.0) : 0.0;
  VectorXd inv = VectorXd::Zero(s.size());
  rank = 0;
  for (Index i = 0; i < s.size(); ++i)
    if (s(i) > kSingularTolerance * s_max) {
      inv(i) = 1.0 / s(i);
      ++rank;
    }
  MatrixXd T = A.transpose() * B;
  T = inv.asDiagonal() * T;
  return A * T;
}

}  // namespace rcnav::kernels::detail
