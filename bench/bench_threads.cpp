// Threads on a loaded machine (issue 21): the 600-unit harvest of bench_step (dense W, one
// sequence of 512 steps, OpenMP row split with a barrier per step) with 1 or 2 rcnav threads,
// on an idle machine or with one core kept busy by another process (a forked child spinning
// for the whole measurement). Args: threads, busy (0/1).
//
// The OpenMP wait policy is fixed when the process starts; compare
//   build/release/bench/bench_threads                          (rcnav's default: short spin)
//   RCNAV_OMP_WAIT=keep build/release/bench/bench_threads      (libgomp's default, before)
//   OMP_WAIT_POLICY=passive build/release/bench/bench_threads
// Wanted (issue 21): with one core busy, 2 threads at most 10 % slower than 1. Numbers and
// the machine: docs/bench_threads.md.
#include <benchmark/benchmark.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/reservoir_step.hpp"
#include "rcnav/kernels/threading.hpp"

namespace {

using rcnav::Index;
using rcnav::MatrixXd;
using namespace rcnav::kernels;

MatrixXd uniform(Index rows, Index cols, std::uint64_t seed, double scale) {
  rcnav::Rng rng(seed);
  MatrixXd m(rows, cols);
  for (Index i = 0; i < rows; ++i)
    for (Index j = 0; j < cols; ++j) m(i, j) = scale * rng.uniform(-1.0, 1.0);
  return m;
}

// A child process that spins until killed: "another program" keeping one core busy.
class BusyCore {
 public:
  explicit BusyCore(bool on) {
    if (!on) return;
    pid_ = ::fork();
    if (pid_ == 0) {
      volatile unsigned long x = 0;
      for (;;) x = x + 1;
    }
  }
  ~BusyCore() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  BusyCore(const BusyCore&) = delete;
  BusyCore& operator=(const BusyCore&) = delete;

 private:
  pid_t pid_ = -1;
};

void BM_HarvestLoaded(benchmark::State& state) {
  const Index n = 600, steps = 512, inputs = 8;
  const int threads = static_cast<int>(state.range(0));
  ReservoirOperator<double> op;
  op.W = ReservoirMatrix<double>::from_dense(uniform(n, n, 1, 0.9 / std::sqrt(n / 3.0)), Storage::Dense);
  op.Win = ReservoirMatrix<double>::from_dense(uniform(n, inputs, 2, 1.0), Storage::Dense);
  op.bias = uniform(n, 1, 3, 0.1).col(0);
  op.leak = rcnav::VectorXd::Constant(1, 0.5);
  op.validate();
  const std::vector<MatrixXd> u{uniform(steps, inputs, 10, 1.0)};
  std::vector<MatrixXd> states(1);
  rcnav::set_thread_count(threads);
  BusyCore busy(state.range(1) != 0);
  for (auto _ : state) {
    harvest<double>(op, u, {}, states, HarvestNoise{});
    benchmark::DoNotOptimize(states[0].data());
  }
  rcnav::set_thread_count(0);
  const char* spin = std::getenv("GOMP_SPINCOUNT");
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  state.SetLabel(std::string("GOMP_SPINCOUNT=") + (spin ? spin : "unset") +
                 " OMP_WAIT_POLICY=" + (policy ? policy : "unset"));
  using C = benchmark::Counter;
  state.counters["step"] = C(static_cast<double>(steps), C::kIsIterationInvariantRate | C::kInvert);
}

}  // namespace

BENCHMARK(BM_HarvestLoaded)->ArgsProduct({{1, 2}, {0, 1}})->ArgNames({"threads", "busy"})
    ->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(1.0);
