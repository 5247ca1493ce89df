// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 kernels (eigen-solver
// and reductions inlined here) with -march=native; the values are always written before use.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include "common/state_analysis.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>

#include "rcnav/kernels/error.hpp"

namespace rcnav::experiments {

Pca principal_components(const Eigen::Ref<const MatrixXd>& X, Index k) {
  const Index T = X.rows(), n = X.cols();
  if (T < 2 || k < 1 || k > n)
    throw InvalidArgument(fmt::format("principal_components: {} rows, {} columns, {} components", T, n, k));
  Pca p;
  p.mean = X.colwise().mean().transpose();
  const MatrixXd C = (X.rowwise() - p.mean.transpose()).eval();
  const MatrixXd cov = (C.transpose() * C) / static_cast<double>(T - 1);
  Eigen::SelfAdjointEigenSolver<MatrixXd> eig(cov);
  if (eig.info() != Eigen::Success) throw NumericalError("principal_components: eigen-decomposition failed");
  // Eigen sorts eigenvalues increasingly: take the last k, largest first.
  p.components.resize(n, k);
  p.variance.resize(k);
  for (Index j = 0; j < k; ++j) {
    p.components.col(j) = eig.eigenvectors().col(n - 1 - j);
    p.variance(j) = eig.eigenvalues()(n - 1 - j);
  }
  p.total_variance = eig.eigenvalues().sum();
  return p;
}

MatrixXd project(const Pca& pca, const Eigen::Ref<const MatrixXd>& X) {
  return (X.rowwise() - pca.mean.transpose()) * pca.components;
}

double linear_separability(const Eigen::Ref<const MatrixXd>& P, const std::vector<bool>& labels) {
  const Index T = P.rows();
  if (static_cast<std::size_t>(T) != labels.size() || T == 0)
    throw InvalidArgument(fmt::format("linear_separability: {} rows, {} labels", T, labels.size()));
  MatrixXd Z(T, P.cols() + 1);
  Z << P, VectorXd::Ones(T);
  VectorXd y(T);
  for (Index t = 0; t < T; ++t) y(t) = labels[static_cast<std::size_t>(t)] ? 1.0 : -1.0;
  const VectorXd w = Z.colPivHouseholderQr().solve(y);
  const VectorXd s = Z * w;
  Index right = 0;
  for (Index t = 0; t < T; ++t) right += ((s(t) > 0) == labels[static_cast<std::size_t>(t)]) ? 1 : 0;
  return static_cast<double>(right) / static_cast<double>(T);
}

}  // namespace rcnav::experiments
