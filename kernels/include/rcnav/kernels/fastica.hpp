#pragma once
// FastICA (thesis Section 7.3.3, Hyvarinen and Oja 2000): independent components of a linear
// mixture x = A s (7.7), recovered as s = W x (7.8) by maximising non-Gaussianity (negentropy
// approximation (7.11)).
//
// Steps:
//  1. Centring (subtract the training mean) and PCA whitening: the covariance C = V diag(d) V'
//     (population normalisation 1/T) gives z = diag(d_top^-1/2) V_top' (x - mean), keeping the
//     `components` directions of largest variance, so <z z'> = I.
//  2. Fixed-point iteration on the whitened data, one unit w:
//       w+ = E{z g(w'z)} - E{g'(w'z)} w,   then the rows of W are decorrelated;
//     symmetric (default): all units at once, W <- (W W')^-1/2 W (no unit is privileged and
//     errors do not accumulate from unit to unit);
//     deflation (the thesis's "one by one"): unit p is iterated alone and Gram-Schmidt
//     orthogonalised against the units found before it, then normalised.
//     Convergence: max_i | |<w_i+, w_i>| - 1 | < tolerance (w+ and w point in the same
//     direction, up to sign), checked after decorrelation.
//  3. Nonlinearities: "pow3" g(u) = u^3 (the thesis's choice for simulation) and "gauss"
//     g(u) = u exp(-u^2/2) (for the real robot).
//  4. Signs and order: each unit's sign is chosen so that its third moment on the training
//     data is >= 0 (ICA signs are arbitrary; this makes sparse, place-cell-like bumps
//     positive). Units are ordered by signed kurtosis (7.15), kurt(y) = E{y^4}/(E{y^2})^2 - 3,
//     highest first: the thesis orders units by kurtosis "such that the first unit has the most
//     kurtosis" to put the sparsest, most place-cell-like (super-Gaussian, peaked) units first;
//     a strongly sub-Gaussian unit (e.g. a two-state signal, kurtosis near -2) is not sparse,
//     so absolute kurtosis would wrongly rank it near the top.
//
// Randomness: the initial W (components x components, standard normal entries, row p is the
// start of unit p in deflation mode) is drawn from Rng(derive_seed(seed, {1})).
//
// Threads and determinism: the per-iteration work (two GEMMs over T x components: U = Z W',
// then G(U)' Z) runs over fixed chunks of kIcaChunkRows rows grouped into at most
// kIcaGroups fixed groups; threads (kernel_threads()) take whole groups, each group sums its
// chunks in order, and the group sums are added in group order. The same seed gives
// bit-identical results with 1 or N threads. OpenBLAS is not used for the GEMMs (Eigen's
// serial GEMM per chunk keeps the chunk in L2 between the two products).
//
// Errors: NaN/Inf input, components out of range, fewer than 2 samples -> InvalidArgument;
// fewer non-degenerate input directions than components (whitening would divide by ~0) or a
// numerically singular W W' -> NumericalError. Non-convergence is not an error: the result
// reports converged = false with the iterations used.
#include <cstdint>
#include <string>
#include <string_view>

#include "rcnav/kernels/types.hpp"

namespace rcnav::kernels {

enum class IcaNonlinearity { pow3, gauss };
enum class IcaDecorrelation { symmetric, deflation };

// "pow3" / "gauss" and "symmetric" / "deflation"; unknown names -> InvalidArgument.
IcaNonlinearity ica_nonlinearity_from_name(std::string_view name);
IcaDecorrelation ica_decorrelation_from_name(std::string_view name);
std::string to_string(IcaNonlinearity f);
std::string to_string(IcaDecorrelation d);

inline constexpr Index kIcaChunkRows = 512;
inline constexpr Index kIcaGroups = 16;

struct FastIcaOptions {
  Index components = 128;                                   // n_ICA of Table 7.2
  IcaNonlinearity fun = IcaNonlinearity::pow3;              // thesis: pow3 for SINAR
  IcaDecorrelation decorrelation = IcaDecorrelation::symmetric;
  double tolerance = 1e-4;                                  // > 0
  int max_iterations = 1000;                                // >= 1 (per unit in deflation)
  std::uint64_t seed = 0;
  // Whitening: the smallest kept covariance eigenvalue must exceed relative_cutoff * the
  // largest, in [0, 1).
  double relative_cutoff = 1e-10;

  // Throws InvalidArgument naming the field.
  void validate() const;
};

// A trained ICA layer (immutable; safe to share between threads).
class FastIcaModel {
 public:
  FastIcaModel() = default;
  // Rebuilds a model from its parts: mean (n), unmixing (K x n), kurtosis (K).
  FastIcaModel(VectorXd mean, MatrixXd unmixing, VectorXd kurtosis, int iterations = 0,
               bool converged = true);

  Index inputs() const noexcept { return unmixing_.cols(); }
  Index outputs() const noexcept { return unmixing_.rows(); }
  const VectorXd& mean() const noexcept { return mean_; }
  // K x n: s = unmixing (x - mean) (whitening and rotation combined; W_ICA of (7.14) when the
  // input is already centred).
  const MatrixXd& unmixing() const noexcept { return unmixing_; }
  // Kurtosis (7.15) of each unit on the training data, descending.
  const VectorXd& kurtosis() const noexcept { return kurtosis_; }
  // Symmetric: fixed-point iterations used. Deflation: the largest count of any unit.
  int iterations() const noexcept { return iterations_; }
  // Every unit met the tolerance within max_iterations.
  bool converged() const noexcept { return converged_; }

  // Sources of each row of X (T x n): returns T x K. Unit variance and zero mean on the
  // training data. Wrong width -> InvalidArgument. Bit-identical with any thread count.
  MatrixXd transform(const Eigen::Ref<const MatrixXd>& X) const;

 private:
  VectorXd mean_, kurtosis_;
  MatrixXd unmixing_;
  int iterations_ = 0;
  bool converged_ = false;
};

// Runs FastICA on X (T x n, rows = samples).
FastIcaModel fit_fastica(const Eigen::Ref<const MatrixXd>& X, const FastIcaOptions& options);

}  // namespace rcnav::kernels
