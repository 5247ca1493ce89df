#pragma once
// Benchmark time series for reservoir computing, generated from documented equations (the
// tasks RC papers and libraries such as ReservoirPy use to compare networks): Mackey-Glass,
// NARMA and the memory-capacity input. Deterministic: the same options give the same series.
#include <cstdint>

#include "rcnav/kernels/types.hpp"

namespace rcnav::engine {

// Mackey-Glass delay equation dx/dt = beta x(t - tau) / (1 + x(t - tau)^n) - gamma x(t),
// integrated by forward Euler with step dt from a constant history x = x0 on [-tau, 0], and
// sampled every `subsample` steps (one sample per time unit with the defaults). tau = 17 is the
// usual mildly chaotic regime; the series lies in about [0.2, 1.4].
struct MackeyGlassOptions {
  double tau = 17.0;
  double beta = 0.2;
  double gamma = 0.1;
  double exponent = 10.0;  // n
  double dt = 0.1;         // tau / dt must be a whole number of steps
  int subsample = 10;      // Euler steps per sample
  double x0 = 1.2;
  void validate() const;   // InvalidArgument naming the field
};
// `samples` values x(0), x(subsample dt), ...; samples >= 0.
VectorXd mackey_glass(Index samples, const MackeyGlassOptions& options = {});

// NARMA of order N (NARMA-10 with the defaults):
//   y(t+1) = 0.3 y(t) + 0.05 y(t) sum_{i=0}^{N-1} y(t-i) + 1.5 u(t-N+1) u(t) + 0.1,
// with u(t) uniform on [0, 0.5] from Rng(seed) and y = 0 before the first N steps.
struct NarmaOptions {
  int order = 10;
  std::uint64_t seed = 1;
  void validate() const;
};
struct NarmaSeries {
  VectorXd u;  // input, samples values
  VectorXd y;  // target, y(t) aligned with u(t): predict y from u up to t
};
NarmaSeries narma(Index samples, const NarmaOptions& options = {});

// The memory-capacity task's input: i.i.d. uniform values on [-0.8, 0.8] from Rng(seed)
// (Jaeger 2002); the targets are the input delayed by k steps.
VectorXd memory_capacity_input(Index samples, std::uint64_t seed = 1);

}  // namespace rcnav::engine
