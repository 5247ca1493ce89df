#include "rcnav/sims/rollout.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/threading.hpp"

namespace rcnav::sims {
namespace {

// Per-robot state of a run: script position, event labels, the last observation.
struct Lane {
  RobotSim* sim = nullptr;
  ScriptCursor cursor{nullptr};
  EventTracker events;
  Recording rec;
  Observation obs;
  Labels labels;
  bool done = false;

  Lane(RobotSim* s, const Script* script, bool record, std::int64_t steps)
      : sim(s), cursor(script), events(s->world().spec()),
        rec(s->sensors().size(), s->has_colour() ? s->sensors().size() : 0) {
    if (record) rec.reserve(static_cast<std::size_t>(steps));
  }

  // Stages 1-2 of a step.
  void begin(std::int64_t t) {
    const bool held = cursor.apply(t, *sim);
    obs = sim->sense();
    obs.held = held;
    const Pose p = sim->pose();
    const WorldGeometry& g = sim->world().geometry();
    labels.location = g.location_at(p.position());
    labels.room = g.room_at(p.position());
    labels.event = events.update(p);
  }
  // Stage 4.
  void finish(const Action& a, const RolloutOptions& o) {
    const StepOutcome out = sim->step(a, obs.held);
    if (o.record) rec.append(obs, obs.held ? Action{} : a, sim->last_applied(), labels, out);
    if (o.stop && o.stop(*sim, obs)) done = true;
  }
};

}  // namespace

void RolloutOptions::validate() const {
  if (steps < 0) throw InvalidArgument(fmt::format("rollout steps must be >= 0, got {}", steps));
}

Recording run_rollout(RobotSim& sim, Controller& controller, const RolloutOptions& options, const Script& script) {
  options.validate();
  Lane lane(&sim, &script, options.record, options.steps);
  for (std::int64_t t = 0; t < options.steps && !lane.done; ++t) {
    lane.begin(t);
    const Action a = controller.act(lane.obs);
    lane.finish(a, options);
  }
  return std::move(lane.rec);
}

std::vector<Recording> run_batch(std::span<RobotSim* const> sims, BatchController& controller, const RolloutOptions& options,
                                 std::span<const Script> scripts) {
  options.validate();
  if (!scripts.empty() && scripts.size() != sims.size())
    throw InvalidArgument(fmt::format("run_batch: {} scripts for {} robots", scripts.size(), sims.size()));
  std::vector<Lane> lanes;
  lanes.reserve(sims.size());
  for (std::size_t r = 0; r < sims.size(); ++r) {
    if (!sims[r]) throw InvalidArgument(fmt::format("run_batch: robot {} is null", r));
    lanes.emplace_back(sims[r], scripts.empty() ? nullptr : &scripts[r], options.record, options.steps);
  }
  const std::size_t R = lanes.size();
  std::vector<Observation> obs(R);
  std::vector<Action> actions(R);
  const auto parallel = [&](auto&& body) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, R), [&](const tbb::blocked_range<std::size_t>& range) {
      const SerialKernelScope serial;
      for (std::size_t r = range.begin(); r != range.end(); ++r) body(r);
    });
  };
  for (std::int64_t t = 0; t < options.steps; ++t) {
    bool any = false;
    for (const auto& l : lanes) any = any || !l.done;
    if (!any) break;
    parallel([&](std::size_t r) {
      if (!lanes[r].done) lanes[r].begin(t);
      obs[r] = lanes[r].obs;
      obs[r].held = obs[r].held || lanes[r].done;
    });
    controller.act(obs, actions);
    parallel([&](std::size_t r) {
      if (!lanes[r].done) lanes[r].finish(actions[r], options);
    });
  }
  std::vector<Recording> out;
  out.reserve(R);
  for (auto& l : lanes) out.push_back(std::move(l.rec));
  return out;
}

}  // namespace rcnav::sims
