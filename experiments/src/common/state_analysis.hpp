#pragma once
// Analysis of reservoir states recorded in closed loop (Figs 3.6, 3.7, A.8): principal
// components, and how well a linear boundary separates the states of the two behaviours.
#include <vector>

#include "rcnav/kernels/types.hpp"

namespace rcnav::experiments {

struct Pca {
  VectorXd mean;         // n
  MatrixXd components;   // n x k, orthonormal columns, by decreasing variance
  VectorXd variance;     // k explained variances
  double total_variance = 0.0;
};

// The k leading principal components of the rows of X (T x n, T >= 2, 1 <= k <= n).
Pca principal_components(const Eigen::Ref<const MatrixXd>& X, Index k);
// Rows of X projected on the components: T x k.
MatrixXd project(const Pca& pca, const Eigen::Ref<const MatrixXd>& X);

// Fraction of rows of P classified right by the least-squares linear discriminant of the
// labels (true/false), fitted on the same rows: 1 means linearly separable in practice.
double linear_separability(const Eigen::Ref<const MatrixXd>& P, const std::vector<bool>& labels);

}  // namespace rcnav::experiments
