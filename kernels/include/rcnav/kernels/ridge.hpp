#pragma once
// Ridge readouts: Gram matrices accumulated in streaming row blocks, Cholesky solves.
//
//   (X'X + lambda P) W = X'Y        (2.19), P = identity except unpenalised columns (bias)
//   lambda = 0 is plain least squares (2.17).
//
// X never needs to be in memory at once: add() takes blocks of rows (time steps).
//
// Threads: add() uses rcnav::kernel_threads() threads (1 inside a SerialKernelScope); its work
// is split in fixed tiles and row chunks, so the sums are bit-identical with any thread count.
// Solves are serial (the factorisation costs far less than the Gram sums).
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "rcnav/kernels/types.hpp"

namespace rcnav::kernels {

class GramAccumulator {
 public:
  // An empty accumulator (0 features): only useful as the identity of merge().
  GramAccumulator() = default;
  // features >= 1, outputs >= 0, else InvalidArgument. All sums start at zero.
  GramAccumulator(Index features, Index outputs);

  // Adds rows: X_block is rows x features, Y_block rows x outputs. NaN/Inf -> InvalidArgument
  // (naming the first bad entry), as do values whose squares overflow; the accumulator is then
  // left unchanged. Blocks of a few hundred rows or more amortise the O(features^2) cost of
  // folding a block into the totals.
  void add(const Eigen::Ref<const MatrixXd>& X_block, const Eigen::Ref<const MatrixXd>& Y_block);
  // Adds another accumulator's sums (for parallel accumulation over disjoint row blocks).
  // Shapes must match (InvalidArgument otherwise), except that an empty accumulator
  // (default-constructed) merges as the identity on either side.
  void merge(const GramAccumulator& other);
  // Sums computed elsewhere, e.g. the updated and downdated totals of a sliding window
  // (kernels/sliding_gram.hpp), so that ridge_solve can take them. xtx: features x features
  // (its upper triangle is used and mirrored), xty: features x outputs, yty: outputs,
  // samples >= 0. Throws InvalidArgument for features < 1, mismatched shapes or non-finite sums.
  // Defined in gram_from_sums.cpp.
  static GramAccumulator from_sums(MatrixXd xtx, MatrixXd xty, VectorXd yty, Index samples);

  Index features() const noexcept { return xtx_.rows(); }
  Index outputs() const noexcept { return xty_.cols(); }
  Index samples() const noexcept { return samples_; }
  // Full symmetric X'X (features x features) and X'Y (features x outputs).
  const MatrixXd& xtx() const noexcept { return xtx_; }
  const MatrixXd& xty() const noexcept { return xty_; }
  // Y'Y diagonal (per-output sum of squares), for training errors without the data.
  const VectorXd& yty() const noexcept { return yty_; }

 private:
  MatrixXd xtx_, xty_;
  VectorXd yty_;
  Index samples_ = 0;

  // Sums of the block being added: checked for NaN/Inf before they touch the totals. Kept
  // between calls so that streaming does not allocate; never copied (it holds no state).
  struct Scratch {
    MatrixXd xtx, xty;
    VectorXd yty;
    Scratch() = default;
    Scratch(const Scratch&) {}
    Scratch& operator=(const Scratch&) { return *this; }
    Scratch(Scratch&&) noexcept = default;
    Scratch& operator=(Scratch&&) noexcept = default;
  };
  Scratch scratch_;
};

struct RidgeOptions {
  double lambda = 0.0;                 // >= 0
  std::vector<Index> unpenalized = {}; // columns of X not penalised (e.g. the bias column)
  // A singular system (lambda = 0 with a rank-deficient X'X, dependent unpenalised columns, or
  // a lambda below the rounding level of X'X): throw NumericalError (false) or return the
  // minimum-norm solution with a warning on stderr (true).
  bool allow_singular = false;
  // Optional: what column i of X is ("bias", "state 12"), for error messages. A caller that
  // knows the layout of X (the engine) sets it; otherwise columns are named by index.
  std::function<std::string(Index)> column_name = {};

  // Throws InvalidArgument naming the field: lambda < 0, NaN or Inf; an unpenalised index
  // outside [0, features). Duplicated indices are allowed (a set).
  void validate(Index features) const;
};

// Relative size below which a pivot (ridge_solve with lambda = 0 or unpenalised columns) or an
// eigenvalue (RidgePath with lambda = 0, minimum-norm solutions) counts as zero.
inline constexpr double kSingularTolerance = 1e-12;

// How ridge_solve solved the system.
enum class RidgeMethod {
  Cholesky,     // A = L L' (the normal case)
  PivotedLdlt,  // Cholesky met a non-positive pivot through rounding: A = P' L D L' P
  MinimumNorm,  // singular, allow_singular: pinv(A) X'Y
};
const char* to_string(RidgeMethod method) noexcept;

struct RidgeReport {
  RidgeMethod method = RidgeMethod::Cholesky;
  // Estimated 1-norm condition number of A = X'X + lambda P scaled to a unit diagonal,
  // S^-1 A S^-1 with S = diag(sqrt(A_ii)) (Hager-Higham estimate, a lower bound within a small
  // factor). Column scaling of X does not change it; the relative error of S W is about
  // condition * 1e-16. Infinity for MinimumNorm.
  double condition = 0.0;
  Index rank = 0;  // numerical rank of A (features unless MinimumNorm)
};

// Solves for W (features x outputs). Throws InvalidArgument for lambda < 0 or NaN.
//
// Method: Cholesky of A = X'X + lambda P (Eigen LLT, the fastest here: docs/bench_ridge.md).
// - lambda > 0: A is positive definite whenever the unpenalised columns are linearly
//   independent, so every lambda > 0 is solved. The unpenalised columns are tested first (the
//   relative-pivot test below on their own block A_UU). If rounding makes a Cholesky pivot
//   non-positive, the pivoted LDLT' factorisation (Eigen LDLT) is used instead. The system
//   counts as singular only when no digit of W would be significant: the scaled condition
//   number (RidgeReport::condition) reaches 1 / eps = 4.5e15, i.e. lambda is below the
//   rounding level of X'X.
// - lambda = 0 (least squares): X'X is singular when the Cholesky fails or when some pivot
//   d_i = L_ii^2 satisfies d_i < kSingularTolerance * A_ii. d_i / A_ii is the part of column i
//   not explained by the columns before it; the test is invariant to scaling the columns of X.
// Singular -> NumericalError naming the column (options.column_name), or with allow_singular
// the minimum-norm solution pinv(A) X'Y (symmetric eigendecomposition, eigenvalues <=
// kSingularTolerance * the largest dropped), with one warning per process.
// `report`, when given, receives the method, the condition estimate and the rank.
MatrixXd ridge_solve(const GramAccumulator& gram, const RidgeOptions& options,
                     RidgeReport* report = nullptr);

// Convenience: whole X and Y in memory.
MatrixXd ridge_fit(const Eigen::Ref<const MatrixXd>& X, const Eigen::Ref<const MatrixXd>& Y,
                   const RidgeOptions& options);

// Many lambdas from one eigendecomposition (regularisation sweeps): solve(lambda) costs
// O(features^2 * outputs) instead of a new factorisation.
//
// Unpenalised columns U are eliminated exactly: with the penalised columns P,
//   w_U = A_UU^-1 (b_U - A_UP w_P),  (S + lambda I) w_P = c,
//   S = A_PP - A_PU A_UU^-1 A_UP (Schur complement),  c = b_P - A_PU A_UU^-1 b_U,
// and S = V diag(s) V' is decomposed once. solve(lambda) equals ridge_solve with the same
// lambda and unpenalised columns (to rounding). The constructor throws NumericalError when the
// unpenalised columns alone are rank deficient. solve(lambda > 0) always succeeds: when
// s_min + lambda <= kSingularTolerance * (s_max + lambda), eigenvalues that rounding made
// negative count as 0 (S is positive semi-definite). solve(0) throws NumericalError when
// s_min <= kSingularTolerance * s_max (X'X singular), and InvalidArgument for lambda < 0 or NaN. Copies share the decomposition; solve is thread-safe.
class RidgePath {
 public:
  RidgePath(const GramAccumulator& gram, std::vector<Index> unpenalized = {});
  MatrixXd solve(double lambda) const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace rcnav::kernels
