// Ridge readouts at the thesis sizes, against the plain BLAS Gram product + Cholesky, and the
// measurements behind the choices in kernels/src/ridge.cpp (docs/bench_ridge.md):
//   Gram:      rcnav tiles of Eigen products | OpenBLAS dsyrk (2 threads / 1) | Eigen rankUpdate
//   Cholesky:  Eigen LLT | LAPACK dpotrf (OpenBLAS) | CHOLMOD supernodal
//   RidgePath: LAPACK dsyevd | Eigen SelfAdjointEigenSolver
// Sizes (rows x features): 45,000 x 636, 168,000 x 1,209, 50,000 x 409, with 4 outputs.
#include <benchmark/benchmark.h>
#include <cblas.h>
#include <suitesparse/cholmod.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include <cstring>
#include <map>
#include <memory>
#include <utility>

#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/ridge.hpp"
#include "rcnav/kernels/threading.hpp"

extern "C" void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info,
                        std::size_t uplo_len);

using namespace rcnav;
using namespace rcnav::kernels;

namespace {

constexpr Index kOutputs = 4;

struct Data {
  MatrixXd X, Y;
};

// Uniform [-1, 1) features with a bias column; one data set per size, made once.
const Data& data(Index rows, Index features) {
  static std::map<std::pair<Index, Index>, std::unique_ptr<Data>> cache;
  auto& slot = cache[{rows, features}];
  if (!slot) {
    slot = std::make_unique<Data>();
    Rng rng(derive_seed(7, {static_cast<std::uint64_t>(rows), static_cast<std::uint64_t>(features)}));
    slot->X.resize(rows, features);
    for (Index j = 0; j < features; ++j)
      for (Index i = 0; i < rows; ++i) slot->X(i, j) = rng.uniform(-1.0, 1.0);
    slot->X.col(features - 1).setOnes();
    slot->Y.resize(rows, kOutputs);
    for (Index j = 0; j < kOutputs; ++j)
      for (Index i = 0; i < rows; ++i) slot->Y(i, j) = rng.uniform(-1.0, 1.0);
  }
  return *slot;
}

MatrixXd spd(Index n) {
  const Data& d = data(3 * n, n);
  MatrixXd A = d.X.transpose() * d.X;
  A.diagonal().array() += 1.0;
  return A;
}

// Multiply-adds of X'X (upper half, as SYRK counts it) and X'Y, as flops (2 per multiply-add).
double gram_flops(Index rows, Index n) {
  return static_cast<double>(rows) * n * (n + 1) + 2.0 * rows * n * kOutputs;
}
double cholesky_flops(Index n) { return static_cast<double>(n) * n * n / 3.0; }

void set_rate(benchmark::State& state, double flops_per_iteration) {
  state.counters["GFLOP/s"] = benchmark::Counter(flops_per_iteration * 1e-9 *
                                                     static_cast<double>(state.iterations()),
                                                 benchmark::Counter::kIsRate);
}

// --- Full rcnav ridge: GramAccumulator (whole X, or blocks of rows) + ridge_solve ---------------
void BM_RcnavRidge(benchmark::State& state) {
  const Index rows = state.range(0), n = state.range(1), block = state.range(2);
  const int threads = static_cast<int>(state.range(3));
  const Data& d = data(rows, n);
  set_thread_count(threads);
  RidgeOptions o;
  o.lambda = 1e-4;
  o.unpenalized = {n - 1};
  for (auto _ : state) {
    GramAccumulator g(n, kOutputs);
    for (Index r = 0; r < rows; r += block) {
      const Index b = std::min(block, rows - r);
      g.add(d.X.middleRows(r, b), d.Y.middleRows(r, b));
    }
    MatrixXd W = ridge_solve(g, o);
    benchmark::DoNotOptimize(W.data());
  }
  set_rate(state, gram_flops(rows, n) + cholesky_flops(n));
  set_thread_count(0);
}

// --- Baseline: what numpy does for X.T @ X: OpenBLAS dsyrk + dgemm on all threads, dpotrf ---------
void BM_BlasGramCholesky(benchmark::State& state) {
  const Index rows = state.range(0), n = state.range(1);
  const int threads = static_cast<int>(state.range(2));
  const Data& d = data(rows, n);
  openblas_set_num_threads(threads);
  MatrixXd G(n, n), C(n, kOutputs);
  const int ni = static_cast<int>(n), ri = static_cast<int>(rows);
  for (auto _ : state) {
    cblas_dsyrk(CblasColMajor, CblasUpper, CblasTrans, ni, ri, 1.0, d.X.data(), ri, 0.0, G.data(), ni);
    cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, ni, static_cast<int>(kOutputs), ri, 1.0,
                d.X.data(), ri, d.Y.data(), ri, 0.0, C.data(), ni);
    int info = 0;
    dpotrf_("U", &ni, G.data(), &ni, &info, 1);
    benchmark::DoNotOptimize(G.data());
  }
  set_rate(state, gram_flops(rows, n) + cholesky_flops(n));
  openblas_set_num_threads(1);
}

// --- Gram kernels alone, one thread (the building block of the tiles) --------------------------
void BM_GramEigenRankUpdate1(benchmark::State& state) {
  const Index rows = state.range(0), n = state.range(1);
  const Data& d = data(rows, n);
  MatrixXd G(n, n);
  set_thread_count(1);
  for (auto _ : state) {
    G.setZero();
    G.selfadjointView<Eigen::Upper>().rankUpdate(d.X.transpose());
    benchmark::DoNotOptimize(G.data());
  }
  set_rate(state, static_cast<double>(rows) * n * (n + 1));
  set_thread_count(0);
}

void BM_GramBlasSyrk1(benchmark::State& state) {
  const Index rows = state.range(0), n = state.range(1);
  const Data& d = data(rows, n);
  openblas_set_num_threads(1);
  MatrixXd G(n, n);
  const int ni = static_cast<int>(n), ri = static_cast<int>(rows);
  for (auto _ : state) {
    cblas_dsyrk(CblasColMajor, CblasUpper, CblasTrans, ni, ri, 1.0, d.X.data(), ri, 0.0, G.data(), ni);
    benchmark::DoNotOptimize(G.data());
  }
  set_rate(state, static_cast<double>(rows) * n * (n + 1));
}

// --- Cholesky of a dense SPD Gram matrix ---------------------------------------------------------
void BM_CholeskyEigenLLT(benchmark::State& state) {
  const Index n = state.range(0);
  const MatrixXd A = spd(n);
  MatrixXd B(n, n);
  for (auto _ : state) {
    B = A;
    Eigen::LLT<Eigen::Ref<MatrixXd>> llt(B);
    benchmark::DoNotOptimize(B.data());
  }
  set_rate(state, cholesky_flops(n));
}

void BM_CholeskyLapackDpotrf(benchmark::State& state) {
  const Index n = state.range(0);
  const MatrixXd A = spd(n);
  MatrixXd B(n, n);
  openblas_set_num_threads(1);
  const int ni = static_cast<int>(n);
  for (auto _ : state) {
    B = A;
    int info = 0;
    dpotrf_("U", &ni, B.data(), &ni, &info, 1);
    benchmark::DoNotOptimize(B.data());
  }
  set_rate(state, cholesky_flops(n));
}

// CHOLMOD's supernodal factorisation (BLAS inside) of the same matrix stored as sparse.
// range(1) = 0: factorisation only (analysis done once); 1: conversion + analysis + factorisation.
void BM_CholeskyCholmod(benchmark::State& state) {
  const Index n = state.range(0);
  const bool full = state.range(1) != 0;
  const MatrixXd A = spd(n);
  openblas_set_num_threads(1);
  cholmod_common c;
  cholmod_start(&c);
  c.supernodal = CHOLMOD_SUPERNODAL;
  cholmod_dense* Ad = cholmod_allocate_dense(n, n, n, CHOLMOD_REAL, &c);
  std::memcpy(Ad->x, A.data(), sizeof(double) * static_cast<std::size_t>(n * n));
  cholmod_sparse* As = cholmod_dense_to_sparse(Ad, 1, &c);
  As->stype = 1;
  cholmod_factor* L = cholmod_analyze(As, &c);
  for (auto _ : state) {
    if (full) {
      cholmod_sparse* S = cholmod_dense_to_sparse(Ad, 1, &c);
      S->stype = 1;
      cholmod_factor* F = cholmod_analyze(S, &c);
      cholmod_factorize(S, F, &c);
      cholmod_free_factor(&F, &c);
      cholmod_free_sparse(&S, &c);
    } else {
      cholmod_factorize(As, L, &c);
    }
  }
  if (c.status != CHOLMOD_OK) state.SkipWithError("CHOLMOD failed");
  set_rate(state, cholesky_flops(n));
  cholmod_free_factor(&L, &c);
  cholmod_free_sparse(&As, &c);
  cholmod_free_dense(&Ad, &c);
  cholmod_finish(&c);
}

// --- RidgePath: one eigendecomposition, then one solve per lambda -------------------------------
void BM_RidgePathBuild(benchmark::State& state) {
  const Index n = state.range(0);
  const Data& d = data(3 * n, n);
  GramAccumulator g(n, kOutputs);
  g.add(d.X, d.Y);
  for (auto _ : state) {
    RidgePath path(g, {n - 1});
    benchmark::DoNotOptimize(&path);
  }
}

void BM_RidgePathSolve(benchmark::State& state) {
  const Index n = state.range(0);
  const Data& d = data(3 * n, n);
  GramAccumulator g(n, kOutputs);
  g.add(d.X, d.Y);
  const RidgePath path(g, {n - 1});
  double lambda = 1e-6;
  for (auto _ : state) {
    MatrixXd W = path.solve(lambda);
    benchmark::DoNotOptimize(W.data());
    lambda *= 1.01;
  }
}

void BM_RidgeSolveOnly(benchmark::State& state) {
  const Index n = state.range(0);
  const Data& d = data(3 * n, n);
  GramAccumulator g(n, kOutputs);
  g.add(d.X, d.Y);
  RidgeOptions o;
  o.lambda = 1e-4;
  o.unpenalized = {n - 1};
  for (auto _ : state) {
    MatrixXd W = ridge_solve(g, o);
    benchmark::DoNotOptimize(W.data());
  }
}

void BM_EigenSelfAdjointEigen(benchmark::State& state) {
  const Index n = state.range(0);
  const MatrixXd A = spd(n);
  for (auto _ : state) {
    Eigen::SelfAdjointEigenSolver<MatrixXd> es(A);
    benchmark::DoNotOptimize(es.eigenvalues().data());
  }
}

void sizes(benchmark::internal::Benchmark* b, int extra) {
  for (auto [rows, n] : {std::pair{45000, 636}, std::pair{168000, 1209}, std::pair{50000, 409}})
    for (int t : {1, 2}) {
      if (extra < 0)
        b->Args({rows, n, t});
      else
        b->Args({rows, n, extra, t});
    }
}

}  // namespace

BENCHMARK(BM_RcnavRidge)
    ->Apply([](benchmark::internal::Benchmark* b) {
      sizes(b, 1 << 30);  // X added as one block
      sizes(b, 2048);     // blocks of 2,048 rows, as engine::TrainOptions::block_rows
    })
    ->ArgNames({"rows", "features", "block", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);
BENCHMARK(BM_BlasGramCholesky)
    ->Apply([](benchmark::internal::Benchmark* b) { sizes(b, -1); })
    ->ArgNames({"rows", "features", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);
BENCHMARK(BM_GramEigenRankUpdate1)->Args({45000, 636})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GramBlasSyrk1)->Args({45000, 636})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_CholeskyEigenLLT)->Arg(409)->Arg(636)->Arg(1209)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CholeskyLapackDpotrf)->Arg(409)->Arg(636)->Arg(1209)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CholeskyCholmod)
    ->ArgsProduct({{409, 636, 1209}, {0, 1}})
    ->ArgNames({"n", "with_analysis"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RidgeSolveOnly)->Arg(409)->Arg(636)->Arg(1209)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RidgePathBuild)->Arg(409)->Arg(636)->Arg(1209)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EigenSelfAdjointEigen)->Arg(409)->Arg(636)->Arg(1209)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RidgePathSolve)->Arg(409)->Arg(636)->Arg(1209)->Unit(benchmark::kMicrosecond);
