// Limits of the benchmark machine, to judge kernels against: memory bandwidth by a
// STREAM-like triad at cache and DRAM sizes, register-resident FMA peak, and the dense GEMM
// rate OpenBLAS reaches. See docs/bench_step.md.
#include <benchmark/benchmark.h>
#include <cblas.h>
#include <omp.h>

#include <cstring>
#include <vector>

#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/types.hpp"

namespace {

// a[i] = b[i] + s * c[i] over arrays totalling range(0) KiB, on range(1) OpenMP threads, each
// thread always on the same static slice (so a slice stays in its own core's caches).
// Bytes counted as in STREAM: 3 x 8 per element (no write-allocate traffic).
void BM_Triad(benchmark::State& state) {
  const std::size_t total = static_cast<std::size_t>(state.range(0)) * 1024;
  const int threads = static_cast<int>(state.range(1));
  const std::size_t n = total / (3 * sizeof(double));
  std::vector<double> a(n), b(n, 1.0), c(n, 2.0);
  const double s = 0.5;
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::size_t i = 0; i < n; ++i) a[i] = 0.0;  // first touch by the owning thread
  for (auto _ : state) {
#pragma omp parallel num_threads(threads)
    {
      const int t = omp_get_thread_num(), team = omp_get_num_threads();
      const std::size_t i0 = n * t / team, i1 = n * (t + 1) / team;
      double* __restrict pa = a.data();
      const double* __restrict pb = b.data();
      const double* __restrict pc = c.data();
#pragma omp simd
      for (std::size_t i = i0; i < i1; ++i) pa[i] = pb[i] + s * pc[i];
    }
    benchmark::ClobberMemory();
  }
  state.counters["bytes"] = benchmark::Counter(3.0 * n * sizeof(double), benchmark::Counter::kIsIterationInvariantRate, benchmark::Counter::kIs1024);
}
// 48 KiB: L1 of one core; 1536 KiB: 768 KiB per thread, inside a 1 MiB L2 with 2 threads;
// 12 MiB: L3; 384 MiB: DRAM.
BENCHMARK(BM_Triad)->ArgsProduct({{48, 768, 1536, 12 * 1024, 384 * 1024}, {1, 2}})->UseRealTime();

// Read-only stream: the sum of an array of range(0) KiB on range(1) threads (static slices,
// 8 independent vector accumulators). This is the bound of a single-sequence step, which
// reads W once and writes only n_r values; 2,813 KiB is a 600 x 600 double W.
void BM_ReadStream(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0)) * 1024 / sizeof(double);
  const int threads = static_cast<int>(state.range(1));
  std::vector<double> a(n);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::size_t i = 0; i < n; ++i) a[i] = 1.0 / static_cast<double>(i + 1);
  double total = 0.0;
  for (auto _ : state) {
#pragma omp parallel num_threads(threads) reduction(+ : total)
    {
      const int t = omp_get_thread_num(), team = omp_get_num_threads();
      const std::size_t i0 = n * t / team / 64 * 64, i1 = t + 1 == team ? n : n * (t + 1) / team / 64 * 64;
      typedef double V __attribute__((vector_size(64)));  // 8 doubles; GCC splits it if needed
      V acc[8] = {};
      for (std::size_t i = i0; i + 64 <= i1; i += 64)
        for (int k = 0; k < 8; ++k) {
          V v;
          std::memcpy(&v, a.data() + i + 8 * k, sizeof(v));
          acc[k] += v;
        }
      for (const V& v : acc)
        for (int k = 0; k < 8; ++k) total += v[k];
    }
    benchmark::DoNotOptimize(total);
  }
  state.counters["bytes"] = benchmark::Counter(static_cast<double>(n * sizeof(double)), benchmark::Counter::kIsIterationInvariantRate, benchmark::Counter::kIs1024);
}
BENCHMARK(BM_ReadStream)->ArgsProduct({{288, 2813, 9 * 1024}, {1, 2}})->UseRealTime();

// Register-resident fused multiply-adds (12 independent vector chains per thread): the
// arithmetic peak, counted as 2 FLOP per lane per FMA.
template <class T>
void BM_FmaPeak(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
#if defined(__AVX512F__)
  constexpr int kBytes = 64;
#elif defined(__AVX__)
  constexpr int kBytes = 32;
#else
  constexpr int kBytes = 16;
#endif
  typedef T V __attribute__((vector_size(kBytes)));
  constexpr int kLanes = kBytes / sizeof(T);
  constexpr int kChains = 12;
  constexpr long kRounds = 4096;
  std::vector<T> sink(static_cast<std::size_t>(threads) * kLanes);
  for (auto _ : state) {
#pragma omp parallel num_threads(threads)
    {
      V acc[kChains];
      V x = V{} + T(0.999999), y = V{} + T(1e-7);
      for (int c = 0; c < kChains; ++c) acc[c] = V{} + T(c);
      for (long r = 0; r < kRounds; ++r)
        for (int c = 0; c < kChains; ++c) acc[c] = acc[c] * x + y;
      V sum = V{};
      for (int c = 0; c < kChains; ++c) sum += acc[c];
      std::memcpy(sink.data() + omp_get_thread_num() * kLanes, &sum, sizeof(sum));
    }
    benchmark::DoNotOptimize(sink.data());
  }
  state.counters["FLOPS"] = benchmark::Counter(2.0 * kLanes * kChains * kRounds * threads, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK_TEMPLATE(BM_FmaPeak, double)->Arg(1)->Arg(2)->UseRealTime();
BENCHMARK_TEMPLATE(BM_FmaPeak, float)->Arg(1)->Arg(2)->UseRealTime();

// Square GEMM C = A B with OpenBLAS on range(1) threads, n = range(0).
template <class T>
void BM_PeakGemm(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  openblas_set_num_threads(static_cast<int>(state.range(1)));
  rcnav::Rng rng(1);
  std::vector<T> A(static_cast<std::size_t>(n) * n), B(A.size()), C(A.size());
  for (auto& v : A) v = static_cast<T>(rng.uniform(-1, 1));
  for (auto& v : B) v = static_cast<T>(rng.uniform(-1, 1));
  for (auto _ : state) {
    if constexpr (sizeof(T) == 8)
      cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, n, n, 1.0, A.data(), n, B.data(), n, 0.0, C.data(), n);
    else
      cblas_sgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, n, n, 1.0f, A.data(), n, B.data(), n, 0.0f, C.data(), n);
    benchmark::DoNotOptimize(C.data());
  }
  state.counters["FLOPS"] = benchmark::Counter(2.0 * n * n * double(n), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK_TEMPLATE(BM_PeakGemm, double)->ArgsProduct({{2000}, {1, 2}})->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_PeakGemm, float)->ArgsProduct({{2000}, {1, 2}})->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
