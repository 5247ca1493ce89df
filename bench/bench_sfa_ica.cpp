// SFA and FastICA at the sizes of chapter 7 (docs/bench_sfa_ica.md):
//  - SFA fit on 3,000 x 317 (SINAR S6 after d_t = 50: 17 sensors + 300 units) and on
//    172,800 x 608 (e-puck E3 training set: 8 sensors + 600 units), 128 outputs; fit alone and
//    fit + transform of the training data.
//  - FastICA with 128 components on 172,800 samples of a random mixture of 128 non-Gaussian
//    sources, pow3 and gauss, symmetric decorrelation; the counters report the iterations.
// --rcnav_threads=N sets rcnav's thread count (default: all hardware threads).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <utility>

#include "rcnav/kernels/fastica.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/sfa.hpp"

namespace {

using rcnav::Index;
using rcnav::MatrixXd;

// Reservoir-like states: AR(1) low-pass noise per column (time constants from 1 to ~50
// steps) plus one of 16 shared slow components, so B is dense and has a spread of variances.
const MatrixXd& states(Index T, Index n) {
  static std::map<std::pair<Index, Index>, MatrixXd> cache;
  auto& X = cache[{T, n}];
  if (X.size() > 0) return X;
  X.resize(T, n);
  rcnav::Rng rng(rcnav::derive_seed(17, {static_cast<std::uint64_t>(T), static_cast<std::uint64_t>(n)}));
  MatrixXd common(T, 16);
  for (Index k = 0; k < 16; ++k) {
    double v = 0.0;
    const double a = 1.0 - 1.0 / (20.0 + 10.0 * static_cast<double>(k));
    for (Index t = 0; t < T; ++t) common(t, k) = v = a * v + rng.normal();
  }
  for (Index j = 0; j < n; ++j) {
    const double a = 1.0 - 1.0 / (1.0 + static_cast<double>(j % 50));
    double v = 0.0;
    for (Index t = 0; t < T; ++t) {
      v = a * v + rng.normal();
      X(t, j) = std::tanh(0.1 * v + 0.05 * common(t, j % 16));
    }
  }
  return X;
}

// 128 independent non-Gaussian sources (uniform, Laplace, sparse bursts, square waves of
// different periods), mixed by a random 128 x 128 matrix.
const MatrixXd& ica_input(Index T, Index n) {
  static std::map<std::pair<Index, Index>, MatrixXd> cache;
  auto& X = cache[{T, n}];
  if (X.size() > 0) return X;
  rcnav::Rng rng(rcnav::derive_seed(23, {static_cast<std::uint64_t>(T)}));
  MatrixXd S(T, n);
  for (Index j = 0; j < n; ++j)
    for (Index t = 0; t < T; ++t) {
      switch (j % 4) {
        case 0: S(t, j) = rng.uniform(-1.0, 1.0); break;
        case 1: {
          const double u = rng.uniform() - 0.5;
          S(t, j) = (u < 0 ? 1.0 : -1.0) * std::log(1.0 - 2.0 * std::abs(u) + 1e-300);
          break;
        }
        case 2: S(t, j) = rng.uniform() < 0.2 ? rng.normal() : 0.0; break;
        default: S(t, j) = ((t / (7 + j)) % 2 == 0) ? 1.0 : -1.0; break;
      }
    }
  MatrixXd A(n, n);
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < n; ++j) A(i, j) = rng.normal();
  X = S * A.transpose();
  return X;
}

void BM_SfaFit(benchmark::State& state) {
  const Index T = state.range(0), n = state.range(1);
  const MatrixXd& X = states(T, n);
  rcnav::kernels::SfaOptions o;
  o.out_dim = 128;
  Index dropped = 0;
  for (auto _ : state) {
    const auto model = rcnav::kernels::fit_sfa(X, o);
    dropped = model.dropped_dimensions();
    benchmark::DoNotOptimize(model.weights().data());
  }
  state.counters["dropped"] = static_cast<double>(dropped);
}

void BM_SfaFitTransform(benchmark::State& state) {
  const Index T = state.range(0), n = state.range(1);
  const MatrixXd& X = states(T, n);
  rcnav::kernels::SfaOptions o;
  o.out_dim = 128;
  for (auto _ : state) {
    const auto model = rcnav::kernels::fit_sfa(X, o);
    const MatrixXd Y = model.transform(X);
    benchmark::DoNotOptimize(Y.data());
  }
}

void BM_FastIca(benchmark::State& state) {
  const Index T = state.range(0), n = 128;
  const MatrixXd& X = ica_input(T, n);
  rcnav::kernels::FastIcaOptions o;
  o.components = 128;
  o.fun = state.range(1) == 0 ? rcnav::kernels::IcaNonlinearity::pow3 : rcnav::kernels::IcaNonlinearity::gauss;
  o.seed = 1;
  int iterations = 0;
  bool converged = false;
  for (auto _ : state) {
    const auto model = rcnav::kernels::fit_fastica(X, o);
    iterations = model.iterations();
    converged = model.converged();
    benchmark::DoNotOptimize(model.unmixing().data());
  }
  state.SetLabel(o.fun == rcnav::kernels::IcaNonlinearity::pow3 ? "pow3" : "gauss");
  state.counters["iterations"] = iterations;
  state.counters["converged"] = converged ? 1 : 0;
}

}  // namespace

BENCHMARK(BM_SfaFit)->Args({3000, 317})->Args({172800, 608})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SfaFitTransform)->Args({3000, 317})->Args({172800, 608})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FastIca)->Args({172800, 0})->Args({172800, 1})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1)->Repetitions(2);
