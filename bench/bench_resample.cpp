// resample(x, 1, 10) of 500,000 x 8 (the thesis's long recordings, d_t = 10), plus other rates.
// Items are input samples (rows x columns) per second. docs/bench_ridge.md has the numbers.
#include <benchmark/benchmark.h>

#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/resample.hpp"
#include "rcnav/kernels/threading.hpp"

using namespace rcnav;
using namespace rcnav::kernels;

namespace {

MatrixXd signal(Index rows, Index cols) {
  Rng rng(5);
  MatrixXd x(rows, cols);
  for (Index j = 0; j < cols; ++j)
    for (Index i = 0; i < rows; ++i) x(i, j) = rng.uniform(-1.0, 1.0);
  return x;
}

// range: rows, columns, p, q, threads
void BM_Resample(benchmark::State& state) {
  const MatrixXd x = signal(state.range(0), state.range(1));
  const int p = static_cast<int>(state.range(2)), q = static_cast<int>(state.range(3));
  set_thread_count(static_cast<int>(state.range(4)));
  for (auto _ : state) {
    MatrixXd y = resample(x, p, q);
    benchmark::DoNotOptimize(y.data());
  }
  state.SetItemsProcessed(state.iterations() * x.size());
  set_thread_count(0);
}

void BM_Decimate(benchmark::State& state) {
  const MatrixXd x = signal(state.range(0), state.range(1));
  for (auto _ : state) {
    MatrixXd y = decimate(x, static_cast<int>(state.range(2)));
    benchmark::DoNotOptimize(y.data());
  }
  state.SetItemsProcessed(state.iterations() * x.size());
}

}  // namespace

BENCHMARK(BM_Resample)
    ->Args({500000, 8, 1, 10, 1})
    ->Args({500000, 8, 1, 10, 2})
    ->Args({500000, 8, 1, 30, 2})
    ->Args({500000, 1, 1, 10, 2})
    ->Args({50000, 8, 10, 1, 2})
    ->Args({500000, 8, 2, 3, 2})
    ->ArgNames({"rows", "cols", "p", "q", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Decimate)->Args({500000, 8, 10})->Unit(benchmark::kMillisecond)->UseRealTime();
