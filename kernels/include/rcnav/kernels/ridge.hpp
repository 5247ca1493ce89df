#pragma once
// Ridge readouts: Gram matrices accumulated in streaming row blocks, Cholesky solves.
//
//   (X'X + lambda P) W = X'Y        (2.19), P = identity except unpenalised columns (bias)
//   lambda = 0 is plain least squares (2.17).
//
// X never needs to be in memory at once: add() takes blocks of rows (time steps).
#include <memory>
#include <span>
#include <vector>

#include "rcnav/kernels/types.hpp"

namespace rcnav::kernels {

class GramAccumulator {
 public:
  GramAccumulator() = default;
  GramAccumulator(Index features, Index outputs);

  // Adds rows: X_block is rows x features, Y_block rows x outputs. NaN/Inf -> InvalidArgument.
  void add(const Eigen::Ref<const MatrixXd>& X_block, const Eigen::Ref<const MatrixXd>& Y_block);
  // Adds another accumulator's sums (for parallel accumulation over disjoint row blocks).
  void merge(const GramAccumulator& other);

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
};

struct RidgeOptions {
  double lambda = 0.0;                 // >= 0
  std::vector<Index> unpenalized = {}; // columns of X not penalised (e.g. the bias column)
  // lambda = 0 with a singular X'X: throw NumericalError (false) or return the minimum-norm
  // least-squares solution with a warning on stderr (true).
  bool allow_singular = false;
};

// Solves for W (features x outputs). Throws InvalidArgument for lambda < 0 or NaN.
MatrixXd ridge_solve(const GramAccumulator& gram, const RidgeOptions& options);

// Convenience: whole X and Y in memory.
MatrixXd ridge_fit(const Eigen::Ref<const MatrixXd>& X, const Eigen::Ref<const MatrixXd>& Y,
                   const RidgeOptions& options);

// Many lambdas from one eigendecomposition (regularisation sweeps): solve(lambda) costs
// O(features^2 * outputs) instead of a new factorisation.
class RidgePath {
 public:
  RidgePath(const GramAccumulator& gram, std::vector<Index> unpenalized = {});
  MatrixXd solve(double lambda) const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace rcnav::kernels
