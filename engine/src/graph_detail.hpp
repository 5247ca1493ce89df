#pragma once
// Internal: the arithmetic shared by the reservoir graph's offline harvest and its online
// step. Both paths call these same functions in the same order, which is what makes online
// and offline (and batched and one-by-one) results equal bit for bit.
#include <vector>

#include "output_function.hpp"
#include "rcnav/engine/readout.hpp"
#include "rcnav/engine/reservoir_graph.hpp"

namespace rcnav::engine::detail {

// Update order of the modules; throws InvalidArgument naming a module on an input cycle.
// `deps[m]` lists the modules that m reads.
std::vector<Index> topological_order(const GraphSpec& spec, const std::vector<std::vector<Index>>& deps);

// y = g(W z) for one z (contiguous, readout.features() values) into y (readout.outputs()).
// A plain loop in a fixed order: Eigen's products pick their summation order by the batch
// width and the alignment of z, which would make a batch differ from a single rollout.
inline void evaluate_readout(const Readout& readout, const double* z, double* y) {
  const Index n_o = readout.outputs(), n_z = readout.features();
  const double* w = readout.weights.data();  // column-major: w[o + j * n_o]
  for (Index o = 0; o < n_o; ++o) {
    double sum = 0.0;
    for (Index j = 0; j < n_z; ++j) sum += w[o + j * n_o] * z[j];
    y[o] = sum;
  }
  apply_output_function(Eigen::Map<VectorXd>(y, n_o), readout.function, readout.threshold);
}

// Base steps whose samples make module step k's input: [first, last] (first = last for Last).
struct Window {
  Index first = 0, last = 0;
};
inline Window module_window(Index k, int rate, InputSampling sampling) {
  const Index last = k * rate;
  if (sampling == InputSampling::Last || k == 0) return {last, last};
  return {last - rate + 1, last};
}

// Reduces base-rate samples to module rate: row k of `out` (module_steps(T, rate) rows) from
// fill(t, sample) called for the base steps of k's window, in time order. Mean: the running
// sum of the samples divided by their count, as the online step does it.
template <class Fill>
void reduce_to_module_rate(Index rows, int rate, InputSampling sampling, Index width,
                           MatrixXd& out, Fill&& fill) {
  const Index K = module_steps(rows, rate);
  out.resize(K, width);
  VectorXd sample(width), sum(width);
  for (Index k = 0; k < K; ++k) {
    const Window w = module_window(k, rate, sampling);
    if (w.first == w.last) {
      fill(w.last, sample);
      out.row(k) = sample.transpose();
      continue;
    }
    sum.setZero();
    for (Index t = w.first; t <= w.last; ++t) {
      fill(t, sample);
      sum += sample;
    }
    out.row(k) = (sum / static_cast<double>(w.last - w.first + 1)).transpose();
  }
}

}  // namespace rcnav::engine::detail
