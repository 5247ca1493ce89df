#pragma once
// Linear Slow Feature Analysis (thesis Section 7.3.2, Wiskott and Sejnowski 2002).
//
// Finds outputs y_i = w_i' x_std (x_std = the input standardised per dimension to zero mean and
// unit variance, as the thesis prescribes before solving) that vary as slowly as possible:
//
//   (7.1) Delta(y_i) = <ydot_i^2>_t minimal, under
//   (7.2) <y_i>_t = 0,  (7.3) <y_i^2>_t = 1,  (7.4) <y_i y_j>_t = 0 for j < i,
//
// by the generalised symmetric eigenproblem (7.5) A W = B W Lambda with
//   A = <xdot xdot'>_t, xdot[t] = x_std[t+1] - x_std[t] (first differences, T - 1 of them:
//       the thesis leaves the derivative open; this is the usual choice),
//   B = <x_std x_std'>_t (T samples, population normalisation 1/T),
// keeping the eigenvectors of the smallest eigenvalues in ascending order: output 0 is the
// slowest, and its eigenvalue is its Delta value.
//
// Near-singular B (reservoir states often are): B_std = V diag(s) V' is decomposed, directions
// with s_i <= relative_cutoff * max(s) are dropped (reported as dropped_dimensions), the rest
// is whitened, P = V_kept diag(s_kept^-1/2), and the ordinary symmetric problem
// P' A P U = U Lambda is solved; W = P U. Outputs then meet (7.2)-(7.4) exactly on the training
// data in the kept subspace, and are never NaN. A constant input column has zero variance; it
// is left unscaled (scale 1) and falls into the dropped subspace.
//
// Streaming: SfaAccumulator::add takes consecutive row blocks (rows = time steps) of any size;
// it copies them into fixed chunks of kSfaChunkRows rows and accumulates sums of the shifted
// data (x - x[0], which avoids the cancellation of E[xx'] - mm'), their Gram matrix and the
// Gram matrix of the differences (including the difference across block boundaries). Memory:
// two n x n Gram matrices and two chunk buffers, whatever T is: 172,800 x 608 never needs a
// second copy. The sums depend only on the data, not on how it is cut into blocks nor on the
// thread count (the Gram kernel is rcnav::kernels::GramAccumulator: bit-identical with 1 or N
// threads).
//
// Several segments (separate recordings, or a series with a test block cut out for
// cross-validation): SfaAccumulator::start_segment() ends the current segment, so no difference
// is taken across the gap; A is then normalised by the number of differences, T - segments.
//
// Errors: NaN/Inf input -> InvalidArgument naming the row and column; negative or NaN
// eigenvalues beyond rounding -> NumericalError; fewer kept dimensions than out_dim ->
// NumericalError naming both numbers.
#include <string>

#include "rcnav/kernels/ridge.hpp"
#include "rcnav/kernels/types.hpp"

namespace rcnav::kernels {

// Rows per internal chunk of SfaAccumulator (fixed, so the sums never depend on block sizes).
inline constexpr Index kSfaChunkRows = 8192;

struct SfaOptions {
  // Number of slow features kept (n_SFA of Table 7.2).
  Index out_dim = 128;
  // Eigenvalues of the standardised covariance B at or below relative_cutoff * (its largest
  // eigenvalue) count as degenerate and are dropped before whitening. In [0, 1).
  double relative_cutoff = 1e-10;
  // Eigenvalues of the whitened derivative covariance must be >= -negative_tolerance * (its
  // largest |eigenvalue|); values within the tolerance are rounding and are set to 0, beyond
  // it NumericalError. In [0, 1).
  double negative_tolerance = 1e-8;

  // Throws InvalidArgument naming the field (out_dim < 1, cutoffs outside [0, 1) or NaN).
  void validate() const;
};

// A trained SFA layer (immutable; safe to share between threads).
class SfaModel {
 public:
  SfaModel() = default;
  // Rebuilds a model from its parts (e.g. loaded from files). Shapes: mean, scale length n;
  // weights n x K; delta length K. Throws InvalidArgument on mismatched shapes, non-finite
  // values or a scale <= 0.
  SfaModel(VectorXd mean, VectorXd scale, MatrixXd weights, VectorXd delta,
           Index dropped_dimensions = 0);

  Index inputs() const noexcept { return weights_.rows(); }
  Index outputs() const noexcept { return weights_.cols(); }
  // Per-input mean and standard deviation of the training data (x_std = (x - mean) / scale).
  const VectorXd& mean() const noexcept { return mean_; }
  const VectorXd& scale() const noexcept { return scale_; }
  // n x K: column i is w_i acting on x_std (W_SFA of (7.6) is its transpose).
  const MatrixXd& weights() const noexcept { return weights_; }
  // Delta(y_i) = <ydot_i^2> on the training data, ascending (slowest first).
  const VectorXd& delta() const noexcept { return delta_; }
  // Directions of B dropped by the relative cut-off (0 when B is well conditioned).
  Index dropped_dimensions() const noexcept { return dropped_; }

  // (7.6) for every row of X (T x n): returns T x K. Uses kernel_threads() threads over fixed
  // row chunks (bit-identical with any thread count). X with the wrong width -> InvalidArgument.
  MatrixXd transform(const Eigen::Ref<const MatrixXd>& X) const;

 private:
  VectorXd mean_, scale_, delta_;
  MatrixXd weights_;
  Index dropped_ = 0;
};

class SfaAccumulator {
 public:
  // features >= 1, else InvalidArgument.
  explicit SfaAccumulator(Index features);

  // Appends rows (time steps) that follow the rows added before. NaN/Inf -> InvalidArgument
  // naming the global row and the column; the accumulator is then unchanged.
  void add(const Eigen::Ref<const MatrixXd>& block);

  // The rows added next do not follow the rows added so far (another recording, or rows left
  // out in between): no difference is taken across. The partial chunk is folded in now, so the
  // sums depend on the data and on where the segments start, not on block sizes. A no-op before
  // the first row and directly after another call.
  void start_segment();

  Index features() const noexcept { return features_; }
  Index samples() const noexcept { return samples_; }
  // Differences folded into A so far and pending: samples() - (number of non-empty segments).
  Index differences() const noexcept;

  // Solves (7.5) on everything added so far (the accumulator stays usable: more rows may be
  // added and fit called again). Needs >= 1 difference, i.e. a segment of >= 2 samples
  // (InvalidArgument). out_dim > features -> InvalidArgument.
  SfaModel fit(const SfaOptions& options) const;

 private:
  struct Sums {
    GramAccumulator xx, dd;  // Gram of shifted rows, Gram of differences
    VectorXd sum;            // column sums of shifted rows
    VectorXd last;           // last shifted row folded in (for the next difference)
    bool has_last = false;
  };
  // Folds the first `rows` rows of `chunk` (shifted rows) into `sums`; `diff` is scratch.
  static void fold(Sums& sums, const MatrixXd& chunk, Index rows, MatrixXd& diff);

  Index features_ = 0;
  Index samples_ = 0;
  Index segments_ = 0;  // non-empty segments so far (the current one included)
  bool segment_open_ = false;  // false before the first row and after start_segment()
  VectorXd shift_;      // x[0]: subtracted from every row before summing
  Sums sums_;
  MatrixXd pending_;    // (up to) kSfaChunkRows x n buffer of shifted rows not yet folded in
  Index pending_rows_ = 0;
  MatrixXd diff_;       // scratch of fold()
};

// Convenience: the whole series in memory (streams it through an SfaAccumulator).
SfaModel fit_sfa(const Eigen::Ref<const MatrixXd>& X, const SfaOptions& options);

}  // namespace rcnav::kernels
