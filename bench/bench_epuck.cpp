// e-puck simulation speed: simulated control steps per second for one e-puck 3 (8 rays) in
// E5, driven by the Left Braitenberg attractor, in a single world and in 64 independent
// worlds stepped in parallel (TBB, one ODE world and space each), on ODE physics and in
// kinematic mode. Target (issue #6): >= 50,000 physics steps per second per core. Results
// are in docs/epuck.md. Rates of the single-world runs are per second of the thread's CPU
// time (Google Benchmark's default).
#include <benchmark/benchmark.h>
#include <tbb/parallel_for.h>

#include <memory>
#include <vector>

#include "rcnav/kernels/threading.hpp"
#include "rcnav/sims/epuck/braitenberg.hpp"
#include "rcnav/sims/epuck/sim.hpp"
#include "rcnav/sims/epuck/worlds.hpp"

using namespace rcnav::sims;
using namespace rcnav::sims::epuck;

namespace {

const EpuckWorld& e5() {
  static const EpuckWorld w = load_epuck_world("E5");  // from the source tree's sims/worlds
  return w;
}

EpuckOptions options(Dynamics dyn) {
  EpuckOptions o;
  o.model = epuck_model(Variant::Epuck3);
  o.dynamics = dyn;
  return o;
}

// One sense-act-step iteration of a robot and its controller.
struct Lane {
  EpuckSim sim;
  BraitenbergController controller;
  Lane(Dynamics dyn, std::uint64_t seed)
      : sim(e5().geometry, options(dyn), seed, e5().nav.start(1)->pose),
        controller(sim.options().model, left_attractor(sim.options().model)) {}
  void step() { sim.step(controller.act(sim.sense()), false); }
};

void BM_EpuckSingle(benchmark::State& state) {
  const auto dyn = state.range(0) ? Dynamics::Physics : Dynamics::Kinematic;
  Lane lane(dyn, 1);
  for (auto _ : state) lane.step();
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(dyn == Dynamics::Physics ? "physics" : "kinematic");
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EpuckSingle)->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);

// 64 worlds, each advanced by `block` steps per task (one task per world and round).
void BM_EpuckParallel64(benchmark::State& state) {
  const auto dyn = state.range(0) ? Dynamics::Physics : Dynamics::Kinematic;
  constexpr int kWorlds = 64, kBlock = 50;
  std::vector<std::unique_ptr<Lane>> lanes;
  for (int r = 0; r < kWorlds; ++r) lanes.push_back(std::make_unique<Lane>(dyn, 100 + r));
  for (auto _ : state) {
    tbb::parallel_for(0, kWorlds, [&](int r) {
      const rcnav::SerialKernelScope serial;
      for (int k = 0; k < kBlock; ++k) lanes[static_cast<std::size_t>(r)]->step();
    });
  }
  const double steps = static_cast<double>(state.iterations()) * kWorlds * kBlock;
  state.SetItemsProcessed(static_cast<std::int64_t>(steps));
  state.SetLabel(dyn == Dynamics::Physics ? "physics" : "kinematic");
  state.counters["steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
  state.counters["threads"] = rcnav::thread_count();
}
// Rates per second of wall time, and per second of CPU time summed over all threads (the
// throughput of one core, robust to other processes sharing the machine).
BENCHMARK(BM_EpuckParallel64)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EpuckParallel64)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

}  // namespace
