// Reservoir step benchmarks: the fused step (single sequence and batched) over reservoir sizes,
// densities and both precisions; the dense/CSR crossover; baselines (OpenBLAS, Eigen, std::tanh).
// Numbers and the command lines to rerun them: docs/bench_step.md.
#include <benchmark/benchmark.h>
#include <cblas.h>
#include <omp.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <span>
#include <vector>

#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/reservoir_step.hpp"
#include "rcnav/kernels/threading.hpp"

namespace {

using rcnav::Index;
using rcnav::MatrixX;
using rcnav::MatrixXd;
using namespace rcnav::kernels;

constexpr Index kInputs = 8;  // e-puck-like input count (distance sensors)

MatrixXd random_matrix(Index rows, Index cols, double density, std::uint64_t seed) {
  rcnav::Rng rng(seed);
  MatrixXd W = MatrixXd::Zero(rows, cols);
  for (Index i = 0; i < rows; ++i)
    for (Index j = 0; j < cols; ++j)
      if (density >= 1.0 || rng.uniform() < density) W(i, j) = rng.uniform(-1.0, 1.0);
  return W;
}

template <class T>
ReservoirOperator<T> make_operator(Index n, double density, Storage storage) {
  ReservoirOperator<T> op;
  // Spectral radius about 0.9 for a random matrix with uniform(-1, 1) entries.
  const double scale = 0.9 / std::sqrt(std::max(1.0, density * n) / 3.0);
  op.W = ReservoirMatrix<T>::from_dense(random_matrix(n, n, density, 1) * scale, storage);
  op.Win = ReservoirMatrix<T>::from_dense(random_matrix(n, kInputs, 1.0, 2), Storage::Dense);
  op.bias = MatrixXd(random_matrix(n, 1, 1.0, 3) * 0.1).col(0).cast<T>();
  op.leak = rcnav::VectorX<T>::Constant(1, T(0.5));
  op.validate();
  return op;
}

template <class T>
Index stored_entries(const ReservoirMatrix<T>& A) {
  return A.is_sparse() ? A.nonzeros() : A.rows() * A.cols();
}
template <class T>
double matrix_bytes(const ReservoirMatrix<T>& A) {
  return A.is_sparse() ? A.nonzeros() * (sizeof(T) + sizeof(int)) + (A.rows() + 1) * sizeof(int)
                       : static_cast<double>(A.rows()) * A.cols() * sizeof(T);
}

// Args: n_r, density in permille, batch B, storage (0 = the crossover for this n and B,
// 1 = dense, 2 = CSR).
template <class T>
void BM_Step(benchmark::State& state) {
  const Index n = state.range(0);
  const double density = state.range(1) / 1000.0;
  const Index B = state.range(2);
  Storage storage = state.range(3) == 1 ? Storage::Dense : Storage::Sparse;
  if (state.range(3) == 0)
    storage = density <= ReservoirMatrix<T>::sparse_crossover_density(n, B) ? Storage::Sparse
                                                                           : Storage::Dense;
  const auto op = make_operator<T>(n, density, storage);
  MatrixX<T> X = MatrixXd(random_matrix(n, B, 1.0, 4) * 0.5).cast<T>();
  MatrixX<T> Xn(n, B);
  const MatrixX<T> U = random_matrix(kInputs, B, 1.0, 5).cast<T>();
  const MatrixX<T> Y(0, B);
  StepWorkspace<T> ws;
  for (auto _ : state) {
    reservoir_step<T>(op, X, U, Y, Xn, ws);
    X.swap(Xn);
    benchmark::ClobberMemory();
  }
  const double fma = static_cast<double>(stored_entries(op.W) + stored_entries(op.Win)) * B;
  const double bytes = matrix_bytes(op.W) + matrix_bytes(op.Win) + 4.0 * n * B * sizeof(T);
  using C = benchmark::Counter;
  // Rates print with a /s suffix: FLOPS=98G/s, bytes=1.2Gi/s, neuron_updates=2.1M/s;
  // seq_step is the time per sequence-step (step time / B).
  state.counters["FLOPS"] = C(2.0 * fma, C::kIsIterationInvariantRate);
  state.counters["bytes"] = C(bytes, C::kIsIterationInvariantRate, C::kIs1024);
  state.counters["neuron_updates"] = C(static_cast<double>(n * B), C::kIsIterationInvariantRate);
  state.counters["seq_step"] = C(static_cast<double>(B), C::kIsIterationInvariantRate | C::kInvert);
  state.SetLabel(op.W.is_sparse() ? "csr" : "dense");
}

void step_grid(benchmark::internal::Benchmark* b) {
  for (int n : {100, 400, 600, 800, 1200})
    for (int permille : {1000, 200, 100, 20})
      for (int B : {1, 8, 32, 128}) b->Args({n, permille, B, 0});
}
void crossover_grid(benchmark::internal::Benchmark* b) {
  for (int n : {100, 600, 1200})
    for (int permille : {10, 20, 50, 100, 150, 200, 300, 500})
      for (int B : {1, 8, 32, 128})
        for (int storage : {1, 2}) b->Args({n, permille, B, storage});
}
BENCHMARK_TEMPLATE(BM_Step, double)->Apply(step_grid)->UseRealTime();
BENCHMARK_TEMPLATE(BM_Step, float)->Apply(step_grid)->UseRealTime();
// Named separately so that the default run can skip it: --benchmark_filter=Crossover
template <class T>
void BM_Crossover(benchmark::State& state) {
  BM_Step<T>(state);
}
BENCHMARK_TEMPLATE(BM_Crossover, double)->Apply(crossover_grid)->UseRealTime();
BENCHMARK_TEMPLATE(BM_Crossover, float)->Apply(crossover_grid)->UseRealTime();

// Harvest: B sequences of 512 steps through a 600-unit reservoir, per sequence-step (long
// enough that the once-per-call validation of W, 2.9 MB read, is not a tenth of the time).
template <class T>
void BM_Harvest(benchmark::State& state) {
  const Index n = 600, steps = 512;
  const auto B = static_cast<std::size_t>(state.range(0));
  const double density = state.range(1) / 1000.0;
  const auto op = make_operator<T>(n, density, density <= ReservoirMatrix<T>::sparse_crossover_density(n, B) ? Storage::Sparse : Storage::Dense);
  std::vector<MatrixX<T>> inputs;
  for (std::size_t b = 0; b < B; ++b) inputs.push_back(random_matrix(steps, kInputs, 1.0, 10 + b).cast<T>());
  std::vector<MatrixX<T>> states(B);
  HarvestNoise options;
  options.noise_std = state.range(2) ? 0.001 : 0.0;
  for (auto _ : state) {
    harvest<T>(op, inputs, {}, states, options);
    benchmark::DoNotOptimize(states[0].data());
  }
  using C = benchmark::Counter;
  state.counters["seq_step"] = C(static_cast<double>(B * steps), C::kIsIterationInvariantRate | C::kInvert);
}
BENCHMARK_TEMPLATE(BM_Harvest, double)->ArgsProduct({{1, 32}, {1000, 100}, {0, 1}})->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_Harvest, float)->ArgsProduct({{1, 32}, {1000, 100}, {0}})->UseRealTime()->Unit(benchmark::kMillisecond);

// Baselines for the dense product W X (n = 600): rcnav's kernel, OpenBLAS (rows split
// between the OpenMP threads, one OpenBLAS thread each; or OpenBLAS threading the whole
// product), Eigen (rows split). Arg: B.
constexpr Index kBaseN = 600;

void set_gemm_counters(benchmark::State& state, Index B) {
  using C = benchmark::Counter;
  state.counters["FLOPS"] = C(2.0 * kBaseN * kBaseN * B, C::kIsIterationInvariantRate);
}

void BM_ProductRcnav(benchmark::State& state) {
  const Index B = state.range(0);
  const auto W = ReservoirMatrix<double>::from_dense(random_matrix(kBaseN, kBaseN, 1.0, 1), Storage::Dense);
  const MatrixXd X = random_matrix(kBaseN, B, 1.0, 2);
  MatrixXd Y(kBaseN, B);
  for (auto _ : state) {
    W.apply(X, Y);
    benchmark::ClobberMemory();
  }
  set_gemm_counters(state, B);
}

void BM_ProductOpenBLASRowSplit(benchmark::State& state) {
  const Index B = state.range(0);
  const rcnav::RowMajorMatrixX<double> W = random_matrix(kBaseN, kBaseN, 1.0, 1);
  const MatrixXd X = random_matrix(kBaseN, B, 1.0, 2);
  MatrixXd Y(kBaseN, B);
  openblas_set_num_threads(1);
  const int nt = rcnav::kernel_threads();
  for (auto _ : state) {
#pragma omp parallel num_threads(nt)
    {
      const int t = omp_get_thread_num(), team = omp_get_num_threads();
      const Index r0 = kBaseN * t / team, r1 = kBaseN * (t + 1) / team;
      // row-major W rows [r0, r1) are a column-major (n x rows) matrix: use its transpose
      cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, static_cast<int>(r1 - r0), static_cast<int>(B),
                  static_cast<int>(kBaseN), 1.0, W.data() + r0 * kBaseN, static_cast<int>(kBaseN), X.data(),
                  static_cast<int>(kBaseN), 0.0, Y.data() + r0, static_cast<int>(kBaseN));
    }
    benchmark::ClobberMemory();
  }
  set_gemm_counters(state, B);
}

void BM_ProductOpenBLASThreaded(benchmark::State& state) {
  const Index B = state.range(0);
  const rcnav::RowMajorMatrixX<double> W = random_matrix(kBaseN, kBaseN, 1.0, 1);
  const MatrixXd X = random_matrix(kBaseN, B, 1.0, 2);
  MatrixXd Y(kBaseN, B);
  openblas_set_num_threads(rcnav::kernel_threads());
  for (auto _ : state) {
    cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, static_cast<int>(kBaseN), static_cast<int>(B),
                static_cast<int>(kBaseN), 1.0, W.data(), static_cast<int>(kBaseN), X.data(),
                static_cast<int>(kBaseN), 0.0, Y.data(), static_cast<int>(kBaseN));
    benchmark::ClobberMemory();
  }
  openblas_set_num_threads(1);
  set_gemm_counters(state, B);
}

void BM_ProductEigenRowSplit(benchmark::State& state) {
  const Index B = state.range(0);
  const rcnav::RowMajorMatrixX<double> W = random_matrix(kBaseN, kBaseN, 1.0, 1);
  const MatrixXd X = random_matrix(kBaseN, B, 1.0, 2);
  MatrixXd Y(kBaseN, B);
  const int nt = rcnav::kernel_threads();
  for (auto _ : state) {
#pragma omp parallel num_threads(nt)
    {
      const int t = omp_get_thread_num(), team = omp_get_num_threads();
      const Index r0 = kBaseN * t / team, r1 = kBaseN * (t + 1) / team;
      Y.middleRows(r0, r1 - r0).noalias() = W.middleRows(r0, r1 - r0) * X;
    }
    benchmark::ClobberMemory();
  }
  set_gemm_counters(state, B);
}

BENCHMARK(BM_ProductRcnav)->Arg(1)->Arg(8)->Arg(32)->Arg(128)->UseRealTime();
BENCHMARK(BM_ProductOpenBLASRowSplit)->Arg(1)->Arg(8)->Arg(32)->Arg(128)->UseRealTime();
BENCHMARK(BM_ProductOpenBLASThreaded)->Arg(1)->Arg(8)->Arg(32)->Arg(128)->UseRealTime();
BENCHMARK(BM_ProductEigenRowSplit)->Arg(1)->Arg(8)->Arg(32)->Arg(128)->UseRealTime();

// tanh throughput on one thread, per element: rcnav's vector_tanh against std::tanh.
template <class T>
void BM_VectorTanh(benchmark::State& state) {
  std::vector<T> in(4096), x(4096);
  for (std::size_t i = 0; i < in.size(); ++i) in[i] = static_cast<T>(-4.0 + 8.0 * i / in.size());
  for (auto _ : state) {
    std::copy(in.begin(), in.end(), x.begin());  // same inputs every round (both benchmarks)
    vector_tanh<T>(x);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["element"] = benchmark::Counter(static_cast<double>(x.size()), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
template <class T>
void BM_StdTanh(benchmark::State& state) {
  std::vector<T> in(4096), x(4096);
  for (std::size_t i = 0; i < in.size(); ++i) in[i] = static_cast<T>(-4.0 + 8.0 * i / in.size());
  for (auto _ : state) {
    std::copy(in.begin(), in.end(), x.begin());
    for (auto& v : x) v = std::tanh(v);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["element"] = benchmark::Counter(static_cast<double>(x.size()), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK_TEMPLATE(BM_VectorTanh, double);
BENCHMARK_TEMPLATE(BM_VectorTanh, float);
BENCHMARK_TEMPLATE(BM_StdTanh, double);
BENCHMARK_TEMPLATE(BM_StdTanh, float);

}  // namespace
