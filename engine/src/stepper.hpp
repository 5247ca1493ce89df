#pragma once
// Internal: B columns of reservoir state advanced one step at a time through
// kernels::reservoir_step, in the model's precision T, with per-sequence state noise.
// Shared by harvesting (teacher forcing) and EsnRunner (closed loop).
#include <vector>

#include "rcnav/engine/esn.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/reservoir_step.hpp"

namespace rcnav::engine::detail {

template <class T>
struct Stepper {
  const kernels::ReservoirOperator<T>* op = nullptr;
  MatrixX<T> x, x_next;  // n_r x B
  MatrixX<T> u;          // n_i x B, set before step()
  MatrixX<T> y;          // n_o x B fed back (zeros without feedback), set before step()
  MatrixX<T> noise;      // n_r x B, filled by step() when noise_std > 0
  kernels::StepWorkspace<T> ws;
  std::vector<Rng> rngs;  // one noise stream per column
  double noise_std = 0.0;

  Stepper(const kernels::ReservoirOperator<T>& op_, Index n_i, Index n_o, Index batch)
      : op(&op_),
        x(MatrixX<T>::Zero(op_.size(), batch)),
        x_next(op_.size(), batch),
        u(MatrixX<T>::Zero(n_i, batch)),
        y(MatrixX<T>::Zero(n_o, batch)) {
    ws.reserve(op_.size(), batch);
  }

  // Noise of column b, as kernels::harvest draws it with seed noise_seed(spec):
  // Rng(derive_seed(noise_seed, {sequences[b]})), per step n_r normals in unit order.
  void enable_noise(double std, std::uint64_t seed, const std::vector<Index>& sequences) {
    noise_std = std;
    rngs.clear();
    if (std <= 0.0) return;
    noise.resize(x.rows(), x.cols());
    for (Index b = 0; b < x.cols(); ++b)
      rngs.emplace_back(
          derive_seed(seed, {static_cast<std::uint64_t>(sequences[static_cast<std::size_t>(b)])}));
  }

  void step() {
    const MatrixX<T>* noise_ptr = nullptr;
    if (noise_std > 0.0) {
      const T scale = static_cast<T>(noise_std);
      for (Index b = 0; b < noise.cols(); ++b)
        for (Index i = 0; i < noise.rows(); ++i)
          noise(i, b) = scale * static_cast<T>(rngs[static_cast<std::size_t>(b)].normal());
      noise_ptr = &noise;
    }
    kernels::reservoir_step<T>(*op, x, u, y, x_next, ws, noise_ptr);
    x.swap(x_next);
  }
};

// Calls f(op) with the model's operator in its precision (double or float).
template <class F>
decltype(auto) with_operator(const Esn& esn, F&& f) {
  if (esn.spec().precision == Precision::Float) return f(esn.op_float());
  return f(esn.op());
}

}  // namespace rcnav::engine::detail
