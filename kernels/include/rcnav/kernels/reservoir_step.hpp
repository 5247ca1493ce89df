#pragma once
// The fused reservoir step and sequence harvesting, for a batch of B columns.
//
//   pre = W x + Win u + Wfb y + b
//   LeakForm::After (2.9, 2.14):  x' = (1 - a) .* x + a .* tanh(pre)
//   LeakForm::Over  (2.10, 2.15): x' = tanh((1 - a) .* x + a .* pre)
//   optional state noise (2.20):   x' += nu,  nu ~ N(0, noise_std^2) per unit and step
//
// a is a scalar leak rate or one rate per unit. a = 1 gives the plain ESN (2.1).
#include <cstdint>
#include <span>
#include <vector>

#include "rcnav/kernels/reservoir_matrix.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/types.hpp"

namespace rcnav::kernels {

enum class LeakForm {
  After,  // (2.9): integrator after the nonlinearity (chapters 5, 7, Appendix A)
  Over,   // (2.10): integrator over the nonlinearity
};

// The read-only part of a reservoir: shared by every thread that runs it.
template <class T>
struct ReservoirOperator {
  ReservoirMatrix<T> W;    // n_r x n_r
  ReservoirMatrix<T> Win;  // n_r x n_i; empty when there are no inputs
  ReservoirMatrix<T> Wfb;  // n_r x n_o; empty when there is no output feedback
  VectorX<T> bias;         // n_r, or empty for no bias
  LeakForm form = LeakForm::After;
  VectorX<T> leak;         // size 1 (one rate for all units) or n_r (per-unit rates)

  Index size() const noexcept { return W.rows(); }
  Index inputs() const noexcept { return Win.cols(); }
  Index feedbacks() const noexcept { return Wfb.cols(); }
  // Throws InvalidArgument naming the field (shape mismatch, leak outside (0, 1], NaN).
  void validate() const;
};

// Scratch memory for steps; sized once, reused every step (no allocation in the loop).
template <class T>
struct StepWorkspace {
  MatrixX<T> pre;
  // X, U and Y transposed (B padded to whole SIMD vectors x rows), for CSR and narrow dense
  // matrices in batched steps; sized by reservoir_step on first use.
  MatrixX<T> xt, ut, yt;
  void reserve(Index n_r, Index batch) {
    if (pre.rows() != n_r || pre.cols() != batch) pre.resize(n_r, batch);
  }
};

// One step of B columns. X, X_next: n_r x B (must not alias); U: n_i x B (ignored when
// n_i = 0); Y: n_o x B feedback values (ignored without feedback); noise: n_r x B values
// already scaled, added to x', or nullptr.
// Shapes are checked (InvalidArgument); the contents of op are not: call op.validate() once.
// Rows are split between kernel_threads() OpenMP threads, each thread always the same rows;
// every element's arithmetic is independent of the split, so results do not depend on the
// thread count, and column b of a batch equals a single-column step of column b.
template <class T>
void reservoir_step(const ReservoirOperator<T>& op, const Eigen::Ref<const MatrixX<T>>& X,
                    const Eigen::Ref<const MatrixX<T>>& U, const Eigen::Ref<const MatrixX<T>>& Y,
                    Eigen::Ref<MatrixX<T>> X_next, StepWorkspace<T>& ws,
                    const MatrixX<T>* noise = nullptr);

// The state-noise rule (2.20) of every harvest, in one place: column b of a batch draws its
// noise from Rng(derive_seed(seed, {sequences[b]})), n_r normals per step in unit order, each
// scaled by the standard deviation. kernels::harvest and the engine's stepping both use it, so
// a sequence gets the same noise whichever path harvests it.
template <class T>
class StateNoise {
 public:
  StateNoise() = default;  // inactive
  StateNoise(double noise_std, std::uint64_t seed, std::span<const Index> sequences);
  bool active() const noexcept { return !streams_.empty(); }
  // The next step's noise of column b: n values written to out.
  void fill(Index b, T* out, Index n) noexcept {
    Rng& rng = streams_[static_cast<std::size_t>(b)];
    for (Index i = 0; i < n; ++i) out[i] = scale_ * static_cast<T>(rng.normal());
  }

 private:
  std::vector<Rng> streams_;
  T scale_ = T(0);
};

struct HarvestNoise {
  double noise_std = 0.0;   // state noise (2.20), standard deviation; 0 = none
  std::uint64_t seed = 0;   // noise of sequence b comes from Rng(derive_seed(seed, {b}))
  Index first_sequence = 0; // index b of inputs[0] in that rule (for splitting batches)
};

// Harvests B sequences of equal length T through one reservoir, as one batched product per
// step. inputs[b]: T x n_i. teacher[b]: T x n_o (teacher forcing; empty span = no feedback).
// states[b] (output, resized): T x n_r, row n = x[n+1] from x[0] = 0, computed from input
// row n and teacher row n-1 (zero before the first row), so that row n of the states lines up
// with row n of the teacher as a regression target. Noise is drawn per sequence, so a batch
// equals B separate runs.
template <class T>
void harvest(const ReservoirOperator<T>& op, std::span<const MatrixX<T>> inputs,
             std::span<const MatrixX<T>> teacher, std::span<MatrixX<T>> states,
             const HarvestNoise& options = {});

// values[i] = tanh(values[i]), vectorised (the nonlinearity of reservoir_step). Maximum
// error measured against a long double reference over [-20, 20]: about 1.2 ulp in double
// and in float; exactly +-1 where tanh rounds to +-1, tanh(x) = x for tiny x, NaN stays NaN.
template <class T>
void vector_tanh(std::span<T> values) noexcept;

extern template struct ReservoirOperator<float>;
extern template struct ReservoirOperator<double>;

}  // namespace rcnav::kernels
