// SINAR simulator speed: robot-steps per second with 17 sensors in S6 (800 x 600 d.u. maze),
// Table 4.1 sensor noise. Target (issue #3): >= 200,000 robot-steps/s per core, i.e. the
// 180,000-step dataset of ch4.loc.S6 in under a second.
//   SimStep        sense + move only, a trivial controller: the simulator's own cost
//   Dataset        the ch4.loc.S6 data generator: navigator controller + recording
//   Batch/R/T      R worlds in lockstep (run_batch, navigators), T TBB threads
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <memory>
#include <vector>

#include "rcnav/kernels/random.hpp"
#include "rcnav/sims/map.hpp"
#include "rcnav/sims/rollout.hpp"
#include "rcnav/sims/sinar/navigator.hpp"
#include "rcnav/sims/sinar/robot.hpp"

using namespace rcnav::sims;

namespace {

std::shared_ptr<const WorldGeometry> s6() {
  static const auto g = std::make_shared<const WorldGeometry>(load_world("S6"));
  return g;
}

void SimStep(benchmark::State& state) {
  sinar::SinarSim sim(s6(), sinar::sinar_ch4(), 1);
  std::int64_t t = 0;
  for (auto _ : state) {
    const Observation& o = sim.sense();
    // Turn toward the more open side: keeps the robot moving through the maze cheaply.
    const double turn = 10.0 * (o.distance[16] - o.distance[0]) + ((t++ / 500) % 2 ? 1.0 : -1.0);
    benchmark::DoNotOptimize(sim.step({turn, 0.0}, false));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(SimStep);

void Dataset(benchmark::State& state) {
  const std::int64_t steps = state.range(0);
  for (auto _ : state) {
    sinar::SinarSim sim(s6(), sinar::sinar_ch4(), 1);
    sinar::NavigatorController nav(sim.world(), sim.body_radius(), sim.sensors());
    nav.reset(2);
    RolloutOptions ro;
    ro.steps = steps;
    const Recording rec = run_rollout(sim, nav, ro);
    benchmark::DoNotOptimize(rec.size());
  }
  state.SetItemsProcessed(state.iterations() * steps);
}
BENCHMARK(Dataset)->Arg(20000)->Unit(benchmark::kMillisecond);

void Batch(benchmark::State& state) {
  const auto R = static_cast<std::size_t>(state.range(0));
  const auto threads = static_cast<std::size_t>(state.range(1));
  const std::int64_t steps = 1000;
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  for (auto _ : state) {
    state.PauseTiming();
    std::vector<std::unique_ptr<sinar::SinarSim>> sims;
    std::vector<RobotSim*> ptrs;
    std::vector<std::unique_ptr<Controller>> navs;
    std::vector<std::uint64_t> seeds;
    // One set of distance fields for all R navigators (same map, same robot).
    auto cache = std::make_shared<sinar::NavigationCache>(s6(), sinar::sinar_ch4().radius, sinar::NavigatorOptions{});
    for (std::size_t r = 0; r < R; ++r) {
      sims.push_back(std::make_unique<sinar::SinarSim>(s6(), sinar::sinar_ch4(), rcnav::derive_seed(1, {r})));
      ptrs.push_back(sims.back().get());
      navs.push_back(std::make_unique<sinar::NavigatorController>(sims.back()->world(), sims.back()->body_radius(),
                                                                  sims.back()->sensors(), sinar::NavigatorOptions{}, cache));
      seeds.push_back(rcnav::derive_seed(2, {r}));
    }
    ControllerBatch batch(std::move(navs));
    batch.reset(seeds);
    RolloutOptions ro;
    ro.steps = steps;
    state.ResumeTiming();
    const auto recs = run_batch(ptrs, batch, ro);
    benchmark::DoNotOptimize(recs.size());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(R) * steps);
  state.counters["threads"] = static_cast<double>(threads);
}
BENCHMARK(Batch)->Args({64, 1})->Args({64, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
