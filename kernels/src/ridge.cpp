// GramAccumulator (streaming X'X, X'Y, Y'Y), ridge_solve (Cholesky of X'X + lambda P) and
// ridge_fit. RidgePath lives in detail/ridge_path.cpp, the tiled Gram kernel in
// detail/ridge_gram_tiles.cpp.
// GCC 12 warns (-Wmaybe-uninitialized) inside its own AVX-512 intrinsics when Eigen's products are
// inlined with -march=native: a known false positive in a system header, silenced for the
// included headers only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include "rcnav/kernels/ridge.hpp"

#include <Eigen/Cholesky>

#include <cmath>
#include <string>

#include "detail/eigen_serial_scope.hpp"
#include "detail/ridge_checks.hpp"
#include "detail/ridge_gram_tiles.hpp"
#include "rcnav/kernels/error.hpp"
#pragma GCC diagnostic pop

namespace rcnav::kernels {
namespace {

std::string shape(Index r, Index c) { return std::to_string(r) + " x " + std::to_string(c); }

// Called only once a block's sums came out non-finite: names the first non-finite entry,
// or reports an overflow of finite values.
[[noreturn]] void throw_non_finite(const Eigen::Ref<const MatrixXd>& X,
                                   const Eigen::Ref<const MatrixXd>& Y) {
  auto first_bad = [](const Eigen::Ref<const MatrixXd>& M, const char* name) {
    for (Index c = 0; c < M.cols(); ++c)
      for (Index r = 0; r < M.rows(); ++r)
        if (!std::isfinite(M(r, c)))
          throw InvalidArgument("GramAccumulator::add: " + std::string(name) + "(" +
                                std::to_string(r) + ", " + std::to_string(c) +
                                ") = " + detail::format_number(M(r, c)) + " is not finite");
  };
  first_bad(X, "X_block");
  first_bad(Y, "Y_block");
  throw InvalidArgument(
      "GramAccumulator::add: values too large, their sums of squares overflow to Inf");
}

}  // namespace

GramAccumulator::GramAccumulator(Index features, Index outputs) {
  if (features < 1)
    throw InvalidArgument("GramAccumulator: features = " + std::to_string(features) +
                          " must be >= 1");
  if (outputs < 0)
    throw InvalidArgument("GramAccumulator: outputs = " + std::to_string(outputs) +
                          " must be >= 0");
  xtx_ = MatrixXd::Zero(features, features);
  xty_ = MatrixXd::Zero(features, outputs);
  yty_ = VectorXd::Zero(outputs);
}

void GramAccumulator::add(const Eigen::Ref<const MatrixXd>& X_block,
                          const Eigen::Ref<const MatrixXd>& Y_block) {
  const Index n = features(), m = outputs();
  if (X_block.cols() != n || Y_block.cols() != m || X_block.rows() != Y_block.rows())
    throw InvalidArgument("GramAccumulator::add: blocks X " + shape(X_block.rows(), X_block.cols()) +
                          " and Y " + shape(Y_block.rows(), Y_block.cols()) +
                          " do not fit features = " + std::to_string(n) +
                          ", outputs = " + std::to_string(m) + " (same rows needed)");
  if (X_block.rows() == 0) return;

  // Sums of this block alone, so that a block with NaN/Inf is rejected before it touches the
  // totals (a NaN anywhere in X shows in diag(X'X), in Y in Y'Y).
  Scratch& s = scratch_;
  s.xtx.setZero(n, n);
  s.xty.setZero(n, m);
  s.yty.setZero(m);
  detail::gram_update(X_block, Y_block, s.xtx, s.xty);
  detail::add_column_sums_of_squares(Y_block, s.yty);
  // The lower triangle of s.xtx stays zero, so allFinite() sees exactly the upper sums.
  if (!s.xtx.allFinite() || !s.xty.allFinite() || !s.yty.allFinite())
    throw_non_finite(X_block, Y_block);

  for (Index j = 0; j < n; ++j)
    for (Index i = 0; i <= j; ++i) xtx_(i, j) += s.xtx(i, j);
  for (Index j = 0; j < n; ++j)  // mirror: X'X is kept full
    for (Index i = j + 1; i < n; ++i) xtx_(i, j) = xtx_(j, i);
  xty_ += s.xty;
  yty_ += s.yty;
  samples_ += X_block.rows();
}

void GramAccumulator::merge(const GramAccumulator& other) {
  if (other.features() == 0 && other.samples() == 0) return;
  if (features() == 0 && samples() == 0) {
    xtx_ = other.xtx_;
    xty_ = other.xty_;
    yty_ = other.yty_;
    samples_ = other.samples_;
    return;
  }
  if (other.features() != features() || other.outputs() != outputs())
    throw InvalidArgument("GramAccumulator::merge: shapes differ (features " +
                          std::to_string(features()) + " vs " + std::to_string(other.features()) +
                          ", outputs " + std::to_string(outputs()) + " vs " +
                          std::to_string(other.outputs()) + ")");
  xtx_ += other.xtx_;
  xty_ += other.xty_;
  yty_ += other.yty_;
  samples_ += other.samples_;
}

void RidgeOptions::validate(Index features) const {
  detail::require_lambda(lambda, "RidgeOptions");
  (void)detail::unpenalized_set(unpenalized, features, "RidgeOptions");
}

MatrixXd ridge_solve(const GramAccumulator& gram, const RidgeOptions& options) {
  detail::require_solvable(gram, "ridge_solve");
  options.validate(gram.features());
  detail::EigenSerialScope serial;
  const Index n = gram.features();

  MatrixXd A = gram.xtx();
  VectorXd penalty = VectorXd::Constant(n, options.lambda);
  for (Index i : options.unpenalized) penalty(i) = 0.0;
  A.diagonal() += penalty;
  const VectorXd diag = A.diagonal();

  // In-place blocked Cholesky A = L L' (lower triangle). This is the routine behind Eigen::LLT,
  // called directly because it also returns the column whose pivot failed (or -1).
  Index bad = Eigen::internal::llt_inplace<double, Eigen::Lower>::blocked(A);
  for (Index i = 0; i < n && bad < 0; ++i)
    if (!(A(i, i) * A(i, i) >= kSingularTolerance * diag(i))) bad = i;
  if (bad < 0) {
    MatrixXd W = gram.xty();
    detail::cholesky_solve_in_place(A, W);
    return W;
  }

  const std::string message = detail::singular_message(options.lambda, bad);
  if (!options.allow_singular) throw NumericalError(message);
  MatrixXd S = gram.xtx();
  S.diagonal() += penalty;
  Index rank = 0;
  MatrixXd W = detail::min_norm_solve(std::move(S), gram.xty(), rank);
  detail::warn_once(message + "; allow_singular: returning the minimum-norm solution (rank " +
                    std::to_string(rank) + " of " + std::to_string(n) + ")");
  return W;
}

MatrixXd ridge_fit(const Eigen::Ref<const MatrixXd>& X, const Eigen::Ref<const MatrixXd>& Y,
                   const RidgeOptions& options) {
  if (X.rows() != Y.rows())
    throw InvalidArgument("ridge_fit: X has " + std::to_string(X.rows()) + " rows but Y has " +
                          std::to_string(Y.rows()));
  GramAccumulator gram(X.cols(), Y.cols());
  gram.add(X, Y);
  return ridge_solve(gram, options);
}

}  // namespace rcnav::kernels
