#pragma once
// Spectral radius rho(W) = max |eigenvalue|, and rescaling W to a requested radius.
#include <cstdint>

#include <Eigen/SparseCore>

#include "rcnav/kernels/types.hpp"

namespace rcnav::kernels {

struct SpectralOptions {
  Index exact_up_to = 400;   // dense eigen-solver (exact) for n <= this, Arnoldi above
  double tolerance = 1e-10;  // Arnoldi relative tolerance
  std::uint64_t seed = 1;    // start vector of Arnoldi: fixed, so results are reproducible
};

double spectral_radius(const MatrixXd& W, const SpectralOptions& options = {});
double spectral_radius(const Eigen::SparseMatrix<double>& W, const SpectralOptions& options = {});

// Scales W in place so that rho(W) = rho; returns the factor used. rho(W) = 0 -> NumericalError.
double rescale_to_spectral_radius(MatrixXd& W, double rho, const SpectralOptions& options = {});
double rescale_to_spectral_radius(Eigen::SparseMatrix<double>& W, double rho,
                                  const SpectralOptions& options = {});

}  // namespace rcnav::kernels
