// Engine benchmarks: streaming readout training on a long series (memory must stay flat),
// batched harvesting, closed-loop steps and closed-loop training passes. Results are in docs/engine.md.
//
// BM_TrainStreaming runs first: its peak_rss_mb counter is the process high-water mark
// (VmHWM) after training on T = 500,000 steps, n_r = 400, 8 inputs, 4 outputs; the states
// alone would take 500,000 x 409 x 8 bytes = 1.6 GB if held in memory.
#include <benchmark/benchmark.h>

#include <fstream>
#include <string>

#include "rcnav/engine/closed_loop_training.hpp"
#include "rcnav/engine/esn.hpp"
#include "rcnav/engine/readout.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/threading.hpp"

using namespace rcnav;
using namespace rcnav::engine;

namespace {

// Peak resident set size of this process in MiB (VmHWM of /proc/self/status).
double peak_rss_mb() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmHWM:") {
      double kb = 0;
      status >> kb;
      return kb / 1024.0;
    }
    std::getline(status, key);
  }
  return -1.0;
}

MatrixXd uniform(Index rows, Index cols, std::uint64_t seed) {
  Rng rng(seed);
  MatrixXd m(rows, cols);
  for (Index j = 0; j < cols; ++j)
    for (Index i = 0; i < rows; ++i) m(i, j) = rng.uniform(-1.0, 1.0);
  return m;
}

// Arguments: T, n_r, threads (OpenMP threads inside the reservoir step and Gram products).
void BM_TrainStreaming(benchmark::State& state) {
  const Index T = state.range(0), n_r = state.range(1);
  set_thread_count(static_cast<int>(state.range(2)));
  ReservoirSpec spec;
  spec.size = n_r;
  spec.input_fraction = 0.3;
  spec.spectral_radius = 0.9;
  spec.leak = 0.8;
  const Esn esn = Esn::generate(spec, 8, 4);
  const MatrixXd U = uniform(T, 8, 1), Y = uniform(T, 4, 2);
  const double rss_before = peak_rss_mb();
  TrainReport report;
  for (auto _ : state) {
    const Readout r = train_readout(esn, std::span<const MatrixXd>(&U, 1),
                                    std::span<const MatrixXd>(&Y, 1), {}, &report);
    benchmark::DoNotOptimize(r.weights.data());
  }
  state.counters["peak_rss_mb"] = peak_rss_mb();
  state.counters["data_rss_mb"] = rss_before;  // inputs + targets + model, before training
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(T), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["samples"] = static_cast<double>(report.samples);
}
BENCHMARK(BM_TrainStreaming)
    ->Args({500000, 400, 1})
    ->Args({500000, 400, 2})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

// B sequences of 5,000 steps through one 500-unit reservoir, as one batch (peer figure:
// 64 x 5,000 x 500 units in 1.4 s in a vectorised Python library).
// Arguments: B, float (0/1), threads.
void BM_HarvestBatch(benchmark::State& state) {
  const Index B = state.range(0), T = 5000;
  set_thread_count(static_cast<int>(state.range(2)));
  ReservoirSpec spec;
  spec.size = 500;
  spec.precision = state.range(1) ? Precision::Float : Precision::Double;
  const Esn esn = Esn::generate(spec, 8, 1);
  std::vector<MatrixXd> inputs;
  for (Index b = 0; b < B; ++b) inputs.push_back(uniform(T, 8, 10 + static_cast<std::uint64_t>(b)));
  for (auto _ : state) {
    const auto states = harvest(esn, inputs);
    benchmark::DoNotOptimize(states.back().data());
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(B * T), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_HarvestBatch)
    ->Args({64, 0, 1})
    ->Args({64, 1, 1})
    ->Args({64, 0, 2})
    ->Args({64, 1, 2})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

// One closed-loop step (feedback and readout) of a 400-unit model, as a controller would.
// Arguments: n_r, threads.
void BM_ClosedLoopStep(benchmark::State& state) {
  set_thread_count(static_cast<int>(state.range(1)));
  ReservoirSpec spec;
  spec.size = state.range(0);
  spec.feedback = true;
  spec.warmup = 10;
  Esn esn = Esn::generate(spec, 8, 3);
  const MatrixXd U = uniform(200, 8, 3), Y = uniform(200, 3, 4);
  train(esn, U, Y);
  EsnRunner runner(esn);
  const MatrixXd u = uniform(8, 1, 5);
  for (auto _ : state) benchmark::DoNotOptimize(runner.step(u).data());
  state.counters["steps_per_s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ClosedLoopStep)
    ->Args({400, 1})
    ->Args({400, 2})
    ->Args({800, 1})
    ->Args({800, 2})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

// Closed-loop training (engine::train_closed_loop) at ch4.pose.S4's size: 2,400 rows, 17
// inputs, 3 fed-back outputs, a dense reservoir. Arguments: n_r, passes. A pass is 2,400 serial
// steps plus the Gram update and a ridge solve.
void BM_ClosedLoopTraining(benchmark::State& state) {
  set_thread_count(1);
  ReservoirSpec spec;
  spec.size = state.range(0);
  spec.reservoir_fraction = 1.0;
  spec.feedback = true;
  spec.feedback_fraction = 0.4;
  spec.feedback_scaling = 0.4;
  spec.noise_variance = 0.001;
  spec.warmup = 50;
  const MatrixXd U = uniform(2400, 17, 6), Y = uniform(2400, 3, 7);
  for (auto _ : state) {
    state.PauseTiming();
    Esn esn = Esn::generate(spec, 17, 3);
    TrainingSums sums = accumulate_training_sums(esn, std::span<const MatrixXd>(&U, 1), std::span<const MatrixXd>(&Y, 1));
    esn.set_readout(solve_readout(esn, sums));
    ClosedLoopOptions o;
    o.passes = static_cast<int>(state.range(1));
    state.ResumeTiming();
    benchmark::DoNotOptimize(train_closed_loop(esn, sums, U, Y, o).samples);
  }
  state.counters["s_per_pass"] = benchmark::Counter(static_cast<double>(state.range(1)),
                                                     benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
}
BENCHMARK(BM_ClosedLoopTraining)->Args({400, 8})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
