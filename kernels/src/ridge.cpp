// GramAccumulator (streaming X'X, X'Y, Y'Y), ridge_solve (Cholesky of X'X + lambda P) and
// ridge_fit. RidgePath lives in detail/ridge_path.cpp, the tiled Gram kernel in
// detail/ridge_gram_tiles.cpp.
#include "rcnav/kernels/ridge.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "detail/eigen_serial_scope.hpp"
#include "detail/ridge_checks.hpp"
#include "detail/ridge_gram_tiles.hpp"
#include "rcnav/kernels/error.hpp"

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

const char* to_string(RidgeMethod method) noexcept {
  switch (method) {
    case RidgeMethod::Cholesky: return "cholesky";
    case RidgeMethod::PivotedLdlt: return "pivoted-ldlt";
    case RidgeMethod::MinimumNorm: return "minimum-norm";
  }
  return "?";
}

namespace {

// First column i (in `columns` order) whose relative pivot d_i / A_ii of the Cholesky of the
// sub-matrix A(columns, columns) is below kSingularTolerance, or -1 (an index into columns).
Index first_dependent(const MatrixXd& A, const std::vector<Index>& columns) {
  const Index u = static_cast<Index>(columns.size());
  MatrixXd S(u, u);
  for (Index j = 0; j < u; ++j)
    for (Index i = 0; i < u; ++i) S(i, j) = A(columns[i], columns[j]);
  const VectorXd diag = S.diagonal();
  Index bad = Eigen::internal::llt_inplace<double, Eigen::Lower>::blocked(S);
  for (Index i = 0; i < u && bad < 0; ++i)
    if (!(S(i, i) * S(i, i) >= kSingularTolerance * diag(i))) bad = i;
  return bad;
}

// A factorisation of A seen as the equilibrated As = S^-1 A S^-1, S = diag(sqrt(A_ii)): the
// interface Eigen's condition estimator asks for (As^-1 v = S A^-1 S v).
template <class Factor>
struct Equilibrated {
  using MatrixType = MatrixXd;
  using Scalar = double;
  using RealScalar = double;
  const Factor& factor;
  VectorXd s;
  Index rows() const { return s.size(); }
  Index cols() const { return s.size(); }
  VectorXd solve(const VectorXd& v) const {
    const VectorXd w = factor.solve(VectorXd(v.cwiseProduct(s)));
    return w.cwiseProduct(s);
  }
  const Equilibrated& adjoint() const { return *this; }  // symmetric
};

// Estimated 1-norm condition number of S^-1 A S^-1 (Hager-Higham, a few solves). Unlike
// cond(A) it does not grow with mere column scaling, and it governs the accuracy of a
// Cholesky solve: the relative error of S W is about condition * eps.
template <class Factor>
double equilibrated_condition(const MatrixXd& A, const Factor& factor) {
  const VectorXd s = A.diagonal().cwiseSqrt();
  double norm = 0.0;
  for (Index j = 0; j < A.cols(); ++j)
    norm = std::max(norm, (A.col(j).cwiseAbs().cwiseQuotient(s)).sum() / s(j));
  const double rcond = Eigen::internal::rcond_estimate_helper(norm, Equilibrated<Factor>{factor, s});
  return rcond > 0.0 ? 1.0 / rcond : std::numeric_limits<double>::infinity();
}

// Below this reciprocal condition number no digit of W is significant: A is singular to
// working precision.
constexpr double kRoundingLevel = std::numeric_limits<double>::epsilon();

}  // namespace

MatrixXd ridge_solve(const GramAccumulator& gram, const RidgeOptions& options,
                     RidgeReport* report) {
  detail::require_solvable(gram, "ridge_solve");
  options.validate(gram.features());
  detail::EigenSerialScope serial;
  const Index n = gram.features();
  const bool ridge = options.lambda > 0.0;

  MatrixXd A = gram.xtx();
  VectorXd penalty = VectorXd::Constant(n, options.lambda);
  for (Index i : options.unpenalized) penalty(i) = 0.0;
  A.diagonal() += penalty;

  std::string message;  // set when the system counts as singular
  auto name = [&](Index column) {
    std::string s = "column " + std::to_string(column);
    if (options.column_name) s += ", " + options.column_name(column) + ",";
    return s;
  };
  if (ridge && !options.unpenalized.empty()) {
    // With lambda > 0 only dependent unpenalised columns make A singular.
    const std::vector<Index> unpen = detail::unpenalized_set(options.unpenalized, n, "ridge_solve");
    const Index bad = first_dependent(A, unpen);
    if (bad >= 0)
      message = detail::singular_message(options.lambda, name(unpen[static_cast<std::size_t>(bad)]));
  }

  if (message.empty()) {
    // Blocked Cholesky A = L L' (Eigen's LLT: the same routine as before lambda > 0 was
    // always solved, so accepted problems give the same numbers).
    const Eigen::LLT<MatrixXd, Eigen::Lower> llt(A);
    Index bad = llt.info() == Eigen::Success ? -1 : n;
    if (bad < 0 && !ridge) {
      const MatrixXd& L = llt.matrixLLT();
      for (Index i = 0; i < n && bad < 0; ++i)
        if (!(L(i, i) * L(i, i) >= kSingularTolerance * A(i, i))) bad = i;
    }
    // lambda > 0: the condition estimate decides whether the factorisation means anything.
    const double condition =
        bad < 0 && (ridge || report) ? equilibrated_condition(A, llt) : 0.0;
    if (bad < 0 && !(ridge && condition * kRoundingLevel >= 1.0)) {
      MatrixXd W = gram.xty();
      detail::cholesky_solve_in_place(llt.matrixLLT(), W);
      if (report) *report = {RidgeMethod::Cholesky, condition, n};
      return W;
    }
    if (ridge) {
      if (bad >= 0) {
        // Rounding defeated the Cholesky of a positive definite A: pivoted LDLT'.
        const Eigen::LDLT<MatrixXd, Eigen::Lower> ldlt(A);
        if (ldlt.info() == Eigen::Success && ldlt.vectorD().minCoeff() > 0.0) {
          const double c = equilibrated_condition(A, ldlt);
          if (c * kRoundingLevel < 1.0) {
            MatrixXd W = ldlt.solve(gram.xty());
            if (report) *report = {RidgeMethod::PivotedLdlt, c, n};
            return W;
          }
        }
      }
      message = "X'X + lambda P is numerically singular: lambda = " +
                detail::format_number(options.lambda) + " is below the rounding level of X'X (about " +
                detail::format_number(kRoundingLevel * A.diagonal().maxCoeff()) + ")";
    } else {
      if (bad == n) {  // where did the Cholesky stop?
        MatrixXd F = A;
        bad = Eigen::internal::llt_inplace<double, Eigen::Lower>::blocked(F);
      }
      message = detail::singular_message(0.0, bad >= 0 ? name(bad) : std::string());
    }
  }

  if (!options.allow_singular) throw NumericalError(message);
  Index rank = 0;
  MatrixXd W = detail::min_norm_solve(std::move(A), gram.xty(), rank);
  detail::warn_once(message + "; allow_singular: returning the minimum-norm solution (rank " +
                    std::to_string(rank) + " of " + std::to_string(n) + ")");
  if (report) *report = {RidgeMethod::MinimumNorm, std::numeric_limits<double>::infinity(), rank};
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
