#pragma once
// Matrix and vector aliases used across rcnav.
//
// Layout conventions:
//  - A batch of reservoir states is n_r x B, column-major: column b is sequence b (or
//    reservoir variant b). One step of the batch is one matrix product W * X.
//  - Time series (inputs, states, targets) are T x n, time along rows, as in the .npy files.
#include <Eigen/Core>

#include "rcnav/kernels/abi.hpp"

// Eigen's alignment changes how matrices are allocated and freed: it must be the library's
// (docs/engine.md, "Linking the library": add -DEIGEN_MAX_ALIGN_BYTES=64 to your flags).
static_assert(EIGEN_MAX_ALIGN_BYTES == RCNAV_EIGEN_MAX_ALIGN_BYTES,
              "rcnav was built with EIGEN_MAX_ALIGN_BYTES=64: compile with -DEIGEN_MAX_ALIGN_BYTES=64");

namespace rcnav {

using Index = Eigen::Index;
template <class T>
using MatrixX = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
template <class T>
using VectorX = Eigen::Matrix<T, Eigen::Dynamic, 1>;
template <class T>
using RowMajorMatrixX = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

using MatrixXd = MatrixX<double>;
using VectorXd = VectorX<double>;
using MatrixXf = MatrixX<float>;
using VectorXf = VectorX<float>;

}  // namespace rcnav
