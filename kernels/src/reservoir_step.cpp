#include "rcnav/kernels/reservoir_step.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "detail/fast_tanh.hpp"
#include "detail/message.hpp"
#include "detail/parallel.hpp"
#include "detail/products.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/threading.hpp"

namespace rcnav::kernels {
namespace {

using detail::message;

template <class T>
void check_finite(const ReservoirMatrix<T>& A, const char* name) {
  if (A.is_sparse()) {
    const auto& S = A.sparse();
    for (Index i = 0; i < S.outerSize(); ++i)
      for (typename ReservoirMatrix<T>::SparseStorage::InnerIterator it(S, i); it; ++it)
        if (!std::isfinite(it.value()))
          throw InvalidArgument(message(name, ": non-finite value ", it.value(), " at (", it.row(),
                                        ", ", it.col(), ")"));
    return;
  }
  const auto& D = A.dense();
  if (D.allFinite()) return;
  for (Index i = 0; i < D.rows(); ++i)
    for (Index j = 0; j < D.cols(); ++j)
      if (!std::isfinite(D(i, j)))
        throw InvalidArgument(message(name, ": non-finite value ", D(i, j), " at (", i, ", ", j, ")"));
}

template <class T>
void check_connection(const ReservoirMatrix<T>& A, Index n, const char* name) {
  if (A.cols() > 0 && A.rows() != n)
    throw InvalidArgument(message(name, ": has ", A.rows(), " rows, expected ", n, " (W's size)"));
  check_finite(A, name);
}

template <class T>
void check_time_series(const MatrixX<T>& M, const char* name, std::size_t b, Index rows,
                       Index cols, const char* cols_meaning) {
  if (M.rows() != rows)
    throw InvalidArgument(message(name, "[", b, "]: has ", M.rows(), " rows, expected ", rows,
                                  " (all sequences must have the same length)"));
  if (M.cols() != cols)
    throw InvalidArgument(message(name, "[", b, "]: has ", M.cols(), " columns, expected ", cols,
                                  " (", cols_meaning, ")"));
  if (M.allFinite()) return;
  for (Index j = 0; j < M.cols(); ++j)
    for (Index i = 0; i < M.rows(); ++i)
      if (!std::isfinite(M(i, j)))
        throw InvalidArgument(message(name, "[", b, "]: non-finite value ", M(i, j), " at row ",
                                      i, ", column ", j));
}

void check_block(const char* name, Index rows, Index cols, Index want_rows, Index want_cols) {
  if (rows != want_rows || cols != want_cols)
    throw InvalidArgument(message(name, ": is ", rows, " x ", cols, ", expected ", want_rows, " x ",
                                  want_cols));
}

// x' for rows [r0, r1) of every column, from pre = W x + Win u + Wfb y (bias not yet added).
template <class T, LeakForm Form>
void update_rows(const ReservoirOperator<T>& op, Index r0, Index r1, Index B, const T* pre,
                 Index ldp, const T* X, Index ldx, T* Xn, Index ldxn, const T* noise,
                 Index ldnoise) noexcept {
  using V = detail::Vec<T>;
  constexpr int L = detail::kLanes<T>;
  const T* bias = op.bias.size() > 0 ? op.bias.data() : nullptr;
  const bool per_unit = op.leak.size() > 1;
  const V a_all = detail::broadcast<T>(op.leak[0]);
  const V one = detail::broadcast<T>(T(1));
  for (Index b = 0; b < B; ++b) {
    const T* p_col = pre + b * ldp;
    const T* x_col = X + b * ldx;
    const T* nu_col = noise ? noise + b * ldnoise : nullptr;
    T* out_col = Xn + b * ldxn;
    for (Index i = r0; i < r1; i += L) {
      const int count = static_cast<int>(std::min<Index>(L, r1 - i));
      auto get = [&](const T* p) {
        return count == L ? detail::load<T>(p + i) : detail::load_partial<T>(p + i, count);
      };
      V p = get(p_col);
      if (bias) p += get(bias);
      const V a = per_unit ? get(op.leak.data()) : a_all;
      const V x = get(x_col);
      V r;
      if constexpr (Form == LeakForm::After)
        r = (one - a) * x + a * detail::tanh_vec(p);
      else
        r = detail::tanh_vec((one - a) * x + a * p);
      if (nu_col) r += get(nu_col);
      if (count == L)
        detail::store<T>(out_col + i, r);
      else
        detail::store_partial<T>(out_col + i, r, count);
    }
  }
}

// One matrix of the step: its kernel and, for Broadcast, its transposed input.
template <class T>
struct Term {
  const ReservoirMatrix<T>* A = nullptr;
  detail::Kernel kernel = detail::Kernel::DenseDot;
  const T* in = nullptr;
  Index ld_in = 0;
  T* t = nullptr;  // transposed input (Broadcast only)
  Index ld_t = 0;

  Term() = default;
  Term(const ReservoirMatrix<T>& m, const T* x, Index ldx, Index B, MatrixX<T>& buffer)
      : A(&m), kernel(detail::choose_kernel(m, B)), in(x), ld_in(ldx) {
    if (kernel != detail::Kernel::Broadcast) return;
    ld_t = detail::padded_columns<T>(B);
    if (buffer.rows() != ld_t || buffer.cols() != m.cols()) buffer.resize(ld_t, m.cols());
    t = buffer.data();
  }
  bool active() const noexcept { return A != nullptr; }
  Index stored() const noexcept { return A->is_sparse() ? A->nonzeros() : A->rows() * A->cols(); }
};

}  // namespace

template <class T>
void ReservoirOperator<T>::validate() const {
  const Index n = W.rows();
  if (W.rows() == 0 || W.cols() == 0)
    throw InvalidArgument(message("W: is ", W.rows(), " x ", W.cols(), ", the reservoir has no units"));
  if (W.cols() != n)
    throw InvalidArgument(message("W: is ", W.rows(), " x ", W.cols(), ", must be square"));
  check_finite(W, "W");
  check_connection(Win, n, "Win");
  check_connection(Wfb, n, "Wfb");
  if (bias.size() != 0 && bias.size() != n)
    throw InvalidArgument(message("bias: has size ", bias.size(), ", expected ", n, " or 0"));
  for (Index i = 0; i < bias.size(); ++i)
    if (!std::isfinite(bias[i]))
      throw InvalidArgument(message("bias[", i, "]: ", bias[i], " is not finite"));
  if (leak.size() != 1 && leak.size() != n)
    throw InvalidArgument(message("leak: has size ", leak.size(), ", expected 1 or ", n));
  for (Index i = 0; i < leak.size(); ++i)
    if (!(leak[i] > T(0) && leak[i] <= T(1))) {
      if (leak.size() == 1) throw InvalidArgument(message("leak: ", leak[i], " is outside (0, 1]"));
      throw InvalidArgument(message("leak[", i, "]: ", leak[i], " is outside (0, 1]"));
    }
  if (form != LeakForm::After && form != LeakForm::Over)
    throw InvalidArgument(message("form: ", static_cast<int>(form), " is not a LeakForm"));
}

namespace {

// One step, checked and with its kernels chosen, ready for a team of threads to run: built
// serially (it may throw), then run by run_step_rows on every thread of the team.
template <class T>
struct PreparedStep {
  const ReservoirOperator<T>* op = nullptr;
  Index B = 0;
  Term<T> w, win, wfb;
  bool any_transpose = false;
  T* pre = nullptr;
  Index ldp = 0;
  const T* x = nullptr;
  Index ldx = 0;
  T* x_next = nullptr;
  Index ld_next = 0;
  const T* noise = nullptr;
  Index ld_noise = 0;
  int threads = 1;  // the team size this step is worth
};

template <class T>
PreparedStep<T> prepare_step(const ReservoirOperator<T>& op, const Eigen::Ref<const MatrixX<T>>& X,
                             const Eigen::Ref<const MatrixX<T>>& U,
                             const Eigen::Ref<const MatrixX<T>>& Y, Eigen::Ref<MatrixX<T>> X_next,
                             StepWorkspace<T>& ws, const T* noise, Index ld_noise,
                             Index noise_rows, Index noise_cols) {
  const Index n = op.size();
  const Index B = X.cols();
  if (n == 0 || op.W.cols() != n)
    throw InvalidArgument(message("W: is ", op.W.rows(), " x ", op.W.cols(), ", expected a square matrix of at least one unit"));
  if (op.leak.size() != 1 && op.leak.size() != n)
    throw InvalidArgument(message("leak: has size ", op.leak.size(), ", expected 1 or ", n));
  if (op.bias.size() != 0 && op.bias.size() != n)
    throw InvalidArgument(message("bias: has size ", op.bias.size(), ", expected ", n, " or 0"));
  check_block("X", X.rows(), X.cols(), n, B);
  check_block("X_next", X_next.rows(), X_next.cols(), n, B);
  const bool has_in = op.Win.cols() > 0, has_fb = op.Wfb.cols() > 0;
  if (has_in) {
    if (op.Win.rows() != n) check_block("Win", op.Win.rows(), op.Win.cols(), n, op.Win.cols());
    check_block("U", U.rows(), U.cols(), op.Win.cols(), B);
  }
  if (has_fb) {
    if (op.Wfb.rows() != n) check_block("Wfb", op.Wfb.rows(), op.Wfb.cols(), n, op.Wfb.cols());
    check_block("Y", Y.rows(), Y.cols(), op.Wfb.cols(), B);
  }
  if (noise) check_block("noise", noise_rows, noise_cols, n, B);
  PreparedStep<T> p;
  p.op = &op;
  p.B = B;
  if (B == 0) return p;
  {
    const T* xb = X.data();
    const T* xe = xb + X.outerStride() * (B - 1) + n;
    const T* yb = X_next.data();
    const T* ye = yb + X_next.outerStride() * (B - 1) + n;
    if (xb < ye && yb < xe) throw InvalidArgument("X_next: must not alias X");
  }
  ws.reserve(n, B);
  p.w = Term<T>(op.W, X.data(), X.outerStride(), B, ws.xt);
  if (has_in) p.win = Term<T>(op.Win, U.data(), U.outerStride(), B, ws.ut);
  if (has_fb) p.wfb = Term<T>(op.Wfb, Y.data(), Y.outerStride(), B, ws.yt);
  p.any_transpose = p.w.t || p.win.t || p.wfb.t;
  Index work = p.w.stored() + (p.win.active() ? p.win.stored() : 0) +
               (p.wfb.active() ? p.wfb.stored() : 0);
  work = (work + 16 * n) * B;  // the tanh update costs roughly 16 multiply-adds per unit
  p.threads = work < detail::kMinParallelWork ? 1 : kernel_threads();
  p.pre = ws.pre.data();
  p.ldp = ws.pre.outerStride();
  p.x = X.data();
  p.ldx = X.outerStride();
  p.x_next = X_next.data();
  p.ld_next = X_next.outerStride();
  p.noise = noise;
  p.ld_noise = ld_noise;
  return p;
}

// Thread t of a team of `team` runs its rows of the step (all threads must call it; B > 0).
template <class T>
void run_step_rows(const PreparedStep<T>& p, int t, int team) noexcept {
  const Index B = p.B;
  if (p.any_transpose) {
    for (const Term<T>* term : {&p.w, &p.win, &p.wfb}) {
      if (!term->t) continue;
      const Index k = term->A->cols();
      detail::transpose_rows<T>(term->in, term->ld_in, k * t / team, k * (t + 1) / team, B,
                                term->t, term->ld_t);
    }
    if (team > 1) {
#pragma omp barrier
    }
  }
  const ReservoirOperator<T>& op = *p.op;
  Index r0, r1;
  detail::row_range(op.W, t, team, r0, r1);
  if (r0 >= r1) return;
  detail::product_rows(op.W, p.w.kernel, r0, r1, p.w.in, p.w.ld_in, B, p.w.t, p.w.ld_t, p.pre,
                       p.ldp, false);
  for (const Term<T>* term : {&p.win, &p.wfb})
    if (term->active())
      detail::product_rows(*term->A, term->kernel, r0, r1, term->in, term->ld_in, B, term->t,
                           term->ld_t, p.pre, p.ldp, true);
  if (op.form == LeakForm::After)
    update_rows<T, LeakForm::After>(op, r0, r1, B, p.pre, p.ldp, p.x, p.ldx, p.x_next,
                                    p.ld_next, p.noise, p.ld_noise);
  else
    update_rows<T, LeakForm::Over>(op, r0, r1, B, p.pre, p.ldp, p.x, p.ldx, p.x_next,
                                   p.ld_next, p.noise, p.ld_noise);
}

}  // namespace

template <class T>
void reservoir_step(const ReservoirOperator<T>& op, const Eigen::Ref<const MatrixX<T>>& X,
                    const Eigen::Ref<const MatrixX<T>>& U, const Eigen::Ref<const MatrixX<T>>& Y,
                    Eigen::Ref<MatrixX<T>> X_next, StepWorkspace<T>& ws, const MatrixX<T>* noise) {
  const PreparedStep<T> p =
      prepare_step<T>(op, X, U, Y, X_next, ws, noise ? noise->data() : nullptr,
                      noise ? noise->outerStride() : 0, noise ? noise->rows() : 0,
                      noise ? noise->cols() : 0);
  if (p.B == 0) return;
  detail::parallel_run(p.threads, [&](int t, int team) { run_step_rows(p, t, team); });
}

template <class T>
StateNoise<T>::StateNoise(double noise_std, std::uint64_t seed, std::span<const Index> sequences)
    : scale_(static_cast<T>(noise_std)) {
  if (!(noise_std >= 0.0) || !std::isfinite(noise_std))
    throw InvalidArgument(message("noise_std: ", noise_std, " must be finite and >= 0"));
  if (noise_std == 0.0) return;
  for (Index b : sequences) streams_.emplace_back(derive_seed(seed, {static_cast<std::uint64_t>(b)}));
}

template <class T>
void harvest(const ReservoirOperator<T>& op, std::span<const MatrixX<T>> inputs,
             std::span<const MatrixX<T>> teacher, std::span<MatrixX<T>> states,
             const HarvestNoise& options) {
  op.validate();
  if (!(options.noise_std >= 0.0) || !std::isfinite(options.noise_std))
    throw InvalidArgument(message("noise_std: ", options.noise_std, " must be finite and >= 0"));
  if (options.first_sequence < 0)
    throw InvalidArgument(message("first_sequence: ", options.first_sequence, " must be >= 0"));
  const std::size_t B = inputs.size();
  if (states.size() != B)
    throw InvalidArgument(message("states: holds ", states.size(), " matrices, expected ", B,
                                  " (one per input sequence)"));
  if (!teacher.empty() && teacher.size() != B)
    throw InvalidArgument(message("teacher: holds ", teacher.size(), " sequences, expected ", B,
                                  " (one per input sequence) or none"));
  const Index n = op.size(), n_i = op.inputs(), n_o = op.feedbacks();
  if (n_o > 0 && teacher.empty() && B > 0)
    throw InvalidArgument("teacher: the reservoir has output feedback (Wfb) but no teacher was given");
  if (B == 0) return;
  const Index steps = inputs[0].rows();
  for (std::size_t b = 0; b < B; ++b) {
    check_time_series(inputs[b], "inputs", b, steps, n_i, "Win's columns");
    if (!teacher.empty()) check_time_series(teacher[b], "teacher", b, steps, n_o, "Wfb's columns");
  }
  for (auto& S : states) S.resize(steps, n);
  if (steps == 0) return;

  const Index nb = static_cast<Index>(B);
  // States are buffered for kChunk steps so that each column of states[b] is written one
  // whole cache line at a time rather than one element per step. The inputs, teacher values
  // and noise of a chunk are gathered first, so that its kChunk steps run in one OpenMP
  // region with a barrier between steps: a region per step cost about 3 us of fork and
  // join, a tenth of a 600-unit single-sequence step (docs/bench_step.md).
  constexpr Index kChunk = 64 / sizeof(T);
  MatrixX<T> chunk(n, nb * kChunk);
  MatrixX<T> carry = MatrixX<T>::Zero(n, nb);  // x[0] = 0, then the last state of a chunk
  MatrixX<T> U(n_i, nb * kChunk), Yf = MatrixX<T>::Zero(n_o, nb * kChunk);
  const bool noisy = options.noise_std > 0.0;
  MatrixX<T> noise(noisy ? n : 0, noisy ? nb * kChunk : 0);
  std::vector<Index> sequences(B);
  for (Index b = 0; b < nb; ++b) sequences[static_cast<std::size_t>(b)] = options.first_sequence + b;
  StateNoise<T> state_noise(options.noise_std, options.seed, sequences);
  StepWorkspace<T> ws;
  ws.reserve(n, nb);
  const int nt = static_cast<int>(std::min<Index>(kernel_threads(), nb));
  std::vector<PreparedStep<T>> plan(static_cast<std::size_t>(kChunk));

  for (Index t0 = 0; t0 < steps; t0 += kChunk) {
    const Index tc = std::min(kChunk, steps - t0);
    for (Index s = 0; s < tc; ++s) {
      const Index t = t0 + s;
      for (Index b = 0; b < nb; ++b) {
        if (n_i > 0) U.col(s * nb + b) = inputs[b].row(t).transpose();
        if (n_o > 0 && t > 0) Yf.col(s * nb + b) = teacher[b].row(t - 1).transpose();
      }
    }
    if (noisy) {
      // One stream per sequence (StateNoise), each filled by one thread.
      detail::parallel_run(nt, [&](int th, int team) {
        for (Index b = nb * th / team; b < nb * (th + 1) / team; ++b)
          for (Index s = 0; s < tc; ++s) state_noise.fill(b, noise.col(s * nb + b).data(), n);
      });
    }
    for (Index s = 0; s < tc; ++s) {
      const T* nu = noisy ? noise.col(s * nb).data() : nullptr;
      // Plain column blocks of column-major matrices: they bind to the Refs without a copy,
      // so the pointers a PreparedStep keeps stay valid after prepare_step returns.
      auto next = chunk.middleCols(s * nb, nb);
      auto in = U.middleCols(s * nb, nb);
      auto fb = Yf.middleCols(s * nb, nb);
      plan[s] = s == 0 ? prepare_step<T>(op, carry, in, fb, next, ws, nu, n, n, nb)
                       : prepare_step<T>(op, chunk.middleCols((s - 1) * nb, nb), in, fb, next,
                                         ws, nu, n, n, nb);
    }
    detail::parallel_run(plan[0].threads, [&](int th, int team) {
      for (Index s = 0; s < tc; ++s) {
        if (s > 0 && team > 1) {
#pragma omp barrier
        }
        run_step_rows(plan[s], th, team);
      }
    });
    carry = chunk.middleCols((tc - 1) * nb, nb);
    detail::parallel_run(nt, [&](int th, int team) {
      for (Index b = nb * th / team; b < nb * (th + 1) / team; ++b) {
        T* dst = states[b].data() + t0;
        const Index ld = states[b].rows();
        for (Index i = 0; i < n; ++i)
          for (Index s = 0; s < tc; ++s) dst[i * ld + s] = chunk(i, s * nb + b);
      }
    });
  }
}

template <class T>
void vector_tanh(std::span<T> values) noexcept {
  detail::tanh_array<T>(values.data(), values.data(), static_cast<long>(values.size()));
}

template struct ReservoirOperator<float>;
template struct ReservoirOperator<double>;

#define RCNAV_INSTANTIATE_STEP(T)                                                               \
  template void reservoir_step<T>(const ReservoirOperator<T>&, const Eigen::Ref<const MatrixX<T>>&, \
                                  const Eigen::Ref<const MatrixX<T>>&,                           \
                                  const Eigen::Ref<const MatrixX<T>>&, Eigen::Ref<MatrixX<T>>,    \
                                  StepWorkspace<T>&, const MatrixX<T>*);                         \
  template class StateNoise<T>;                                                                  \
  template void harvest<T>(const ReservoirOperator<T>&, std::span<const MatrixX<T>>,             \
                           std::span<const MatrixX<T>>, std::span<MatrixX<T>>,                   \
                           const HarvestNoise&);                                               \
  template void vector_tanh<T>(std::span<T>) noexcept;
RCNAV_INSTANTIATE_STEP(float)
RCNAV_INSTANTIATE_STEP(double)
#undef RCNAV_INSTANTIATE_STEP

}  // namespace rcnav::kernels
