#pragma once
// Internal: B columns of reservoir state advanced one step at a time through
// kernels::reservoir_step, in the model's precision T, with per-sequence state noise.
// Shared by harvesting (teacher forcing) and EsnRunner (closed loop).
#include <memory>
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
  kernels::StateNoise<T> state_noise;  // one noise stream per column, kernels' rule

  Stepper(const kernels::ReservoirOperator<T>& op_, Index n_i, Index n_o, Index batch)
      : op(&op_),
        x(MatrixX<T>::Zero(op_.size(), batch)),
        x_next(op_.size(), batch),
        u(MatrixX<T>::Zero(n_i, batch)),
        y(MatrixX<T>::Zero(n_o, batch)) {
    ws.reserve(op_.size(), batch);
  }

  // Noise of column b from the stream of sequence sequences[b] (kernels::StateNoise, the rule
  // kernels::harvest uses with seed noise_seed(spec)).
  void enable_noise(double std, std::uint64_t seed, const std::vector<Index>& sequences) {
    state_noise = kernels::StateNoise<T>(std, seed, sequences);
    if (state_noise.active()) noise.resize(x.rows(), x.cols());
  }

  void step() {
    const MatrixX<T>* noise_ptr = nullptr;
    if (state_noise.active()) {
      for (Index b = 0; b < noise.cols(); ++b) state_noise.fill(b, noise.col(b).data(), noise.rows());
      noise_ptr = &noise;
    }
    kernels::reservoir_step<T>(*op, x, u, y, x_next, ws, noise_ptr);
    x.swap(x_next);
  }
};

// A Stepper in the model's precision, chosen at run time: visit(f) calls f with the
// Stepper<double> or Stepper<float> it holds (EsnRunner and the reservoir graph's modules).
class ModelStepper {
 public:
  ModelStepper() = default;
  ModelStepper(const Esn& esn, Index n_o, Index batch) {
    if (esn.spec().precision == Precision::Float)
      sf_ = std::make_unique<Stepper<float>>(esn.op_float(), esn.inputs(), n_o, batch);
    else
      sd_ = std::make_unique<Stepper<double>>(esn.op(), esn.inputs(), n_o, batch);
  }

  template <class F>
  decltype(auto) visit(F&& f) {
    if (sf_) return f(*sf_);
    return f(*sd_);
  }
  template <class F>
  decltype(auto) visit(F&& f) const {
    if (sf_) return f(static_cast<const Stepper<float>&>(*sf_));
    return f(static_cast<const Stepper<double>&>(*sd_));
  }

 private:
  std::unique_ptr<Stepper<double>> sd_;
  std::unique_ptr<Stepper<float>> sf_;
};

// Calls f(op) with the model's operator in its precision (double or float).
template <class F>
decltype(auto) with_operator(const Esn& esn, F&& f) {
  if (esn.spec().precision == Precision::Float) return f(esn.op_float());
  return f(esn.op());
}

}  // namespace rcnav::engine::detail
