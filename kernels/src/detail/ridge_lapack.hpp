#pragma once
// The one LAPACK routine the ridge code uses: the symmetric eigendecomposition (dsyevd of
// OpenBLAS's LAPACK, about twice as fast as Eigen's SelfAdjointEigenSolver here; see
// docs/bench_ridge.md). OpenBLAS is switched to one thread first (ARCHITECTURE.md).
#include "rcnav/kernels/types.hpp"

namespace rcnav::kernels::detail {

// Makes OpenBLAS run single-threaded in the calling process (idempotent, thread-safe).
void ensure_blas_single_threaded();

// A (n x n, symmetric, upper triangle read) is overwritten by its orthonormal eigenvectors
// (columns); returns the eigenvalues in ascending order. Throws NumericalError on failure.
VectorXd symmetric_eigen_inplace(MatrixXd& A);

}  // namespace rcnav::kernels::detail
