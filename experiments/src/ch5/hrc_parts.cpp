#include "ch5/hrc_parts.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include <fmt/format.h>

#include "common/epuck_recording.hpp"
#include "common/graph_controller.hpp"
#include "common/sinar_recording.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/sims/epuck/drive.hpp"
#include "rcnav/sims/epuck/export.hpp"
#include "rcnav/sims/epuck/route_supervisor.hpp"
#include "rcnav/sims/rollout.hpp"

namespace rcnav::experiments::ch5 {
namespace {

using sims::epuck::EpuckSim;

const sims::Pose& start_pose(const HrcWorld& w, int room) {
  const auto* s = w.world.nav.start(room);
  if (s == nullptr) throw InvalidArgument(fmt::format("world.map: '{}' lists no [[start]] for room {}", w.world.map().name, room));
  return s->pose;
}

int area_index(const HrcWorld& w, int room) {
  const auto it = std::find(w.areas.begin(), w.areas.end(), room);
  return it == w.areas.end() ? -1 : static_cast<int>(it - w.areas.begin());
}

// Rooms passed through: label 0 skipped, repeats merged.
std::vector<int> room_sequence(const std::vector<int>& rooms, std::size_t begin, std::size_t end) {
  std::vector<int> seq;
  for (std::size_t t = begin; t < end; ++t)
    if (rooms[t] > 0 && (seq.empty() || seq.back() != rooms[t])) seq.push_back(rooms[t]);
  return seq;
}

GraphCodec hrc_codec(const HrcWorld& w) {
  GraphCodec c;
  c.inputs = w.external_inputs();
  c.encode = [&w](const sims::Observation& obs, double* u) { encode_external(w, obs.distance, obs.behaviour, u); };
  c.module = "nav";
  const auto model = w.robot.model;
  c.decode = [model](const double* y, Index) {
    const sims::epuck::WheelSpeeds ws{y[0] * model.max_wheel_speed, y[1] * model.max_wheel_speed};
    return sims::epuck::wheels_to_action(model, sims::epuck::limit_wheels(model, ws));
  };
  return c;
}

}  // namespace

HrcWorld load_hrc_world(const Config& config) {
  HrcWorld w;
  w.robot = epuck_options_from_config(config);
  w.world = sims::epuck::load_epuck_world(config.string("world.map"));
  w.areas = room_labels(w.world.map());
  w.goals = w.world.nav.goal_rooms;
  if (w.areas.size() < 2 || w.goals.size() < 2 || w.world.nav.doors.empty())
    throw InvalidArgument("world.map: '" + config.string("world.map") +
                          "' needs [[room]]s, [[door]]s and at least 2 goal_rooms (E4, E5)");
  if (w.robot.model.sensors.size() != 8)
    throw InvalidArgument(fmt::format("robot.variant: the HRC reads 8 distance sensors, the robot has {}",
                                      w.robot.model.sensors.size()));
  return w;
}

void encode_external(const HrcWorld& w, std::span<const double> distance, double goal, double* u) {
  for (std::size_t i = 0; i < 8; ++i) u[i] = distance[i];
  const int g = static_cast<int>(std::lround(goal));
  for (std::size_t k = 0; k < w.goals.size(); ++k) u[8 + k] = w.goals[k] == g ? 1.0 : -1.0;
}

SupervisedData record_supervised(const HrcWorld& w, std::uint64_t seed, std::int64_t steps) {
  Rng pick(derive_seed(seed, {2}));
  const int from = w.goals[pick.below(w.goals.size())];
  std::vector<int> others;
  for (int g : w.goals)
    if (g != from) others.push_back(g);
  const int goal = others[pick.below(others.size())];
  EpuckSim sim(w.world.geometry, w.robot, derive_seed(seed, {1}), start_pose(w, from));
  sim.set_behaviour(goal);
  sims::epuck::RouteOptions ro;
  ro.goal = goal;
  ro.next_goal_on_arrival = true;
  ro.goal_sink = [&sim](int g) { sim.set_behaviour(g); };
  sims::epuck::RouteSupervisor teacher(w.robot.model, w.world.geometry, w.world.nav, ro);
  teacher.reset(derive_seed(seed, {3}));
  sims::RolloutOptions run;
  run.steps = steps;
  SupervisedData d;
  d.recording = sims::run_rollout(sim, teacher, run);
  d.routes = 1 + teacher.arrivals();
  const auto& rec = d.recording;
  const Index T = static_cast<Index>(rec.size()), A = static_cast<Index>(w.areas.size());
  d.external.resize(T, w.external_inputs());
  VectorXd u(w.external_inputs());  // MatrixXd is column-major: a row is strided
  for (Index t = 0; t < T; ++t) {
    encode_external(w, std::span<const double>(rec.distance()).subspan(static_cast<std::size_t>(8 * t), 8),
                    rec.behaviour()[static_cast<std::size_t>(t)], u.data());
    d.external.row(t) = u.transpose();
  }
  d.current = rec.room();
  int last = 0;
  for (int r : d.current)
    if (r > 0) { last = r; break; }
  for (auto& r : d.current) r = r > 0 ? (last = r) : last;
  d.previous = sims::epuck::previous_rooms(rec.room());
  d.rooms = MatrixXd::Constant(T, 2 * A, -1.0);
  for (Index t = 0; t < T; ++t) {
    const int c = area_index(w, d.current[static_cast<std::size_t>(t)]);
    const int p = area_index(w, d.previous[static_cast<std::size_t>(t)]);
    if (c >= 0) d.rooms(t, c) = 1.0;
    if (p >= 0) d.rooms(t, A + p) = 1.0;
  }
  const auto wheels = sims::epuck::wheel_columns(rec, w.robot.model);
  d.wheels.resize(T, 2);
  for (Index t = 0; t < T; ++t)
    for (Index j = 0; j < 2; ++j) d.wheels(t, j) = wheels[static_cast<std::size_t>(2 * t + j)] / w.robot.model.max_wheel_speed;
  return d;
}

namespace {
engine::InputSampling sampling_from(const Config& config, std::string_view key) {
  const std::string s = config.string(key);
  if (s == "mean") return engine::InputSampling::Mean;
  if (s == "last") return engine::InputSampling::Last;
  throw InvalidArgument(fmt::format("{}: '{}' is not mean or last", key, s));
}
}  // namespace

HrcOptions hrc_options_from_config(const Config& config) {
  HrcOptions o;
  o.loc_rate = static_cast<int>(config.integer_in("model.loc_rate", 1, 1000));
  o.nav_rate = static_cast<int>(config.integer_in("model.nav_rate", 1, 1000));
  o.loc_sampling = sampling_from(config, "model.loc_sampling");
  o.nav_sampling = sampling_from(config, "model.nav_sampling");
  return o;
}

engine::GraphSpec hrc_spec(const HrcWorld& w, engine::ReservoirSpec loc, engine::ReservoirSpec nav, const HrcOptions& o) {
  using engine::InputSource;
  const Index A = static_cast<Index>(w.areas.size()), G = static_cast<Index>(w.goals.size());
  engine::GraphSpec g;
  g.external_inputs = w.external_inputs();
  engine::ModuleSpec l;
  l.name = "loc";
  l.reservoir = std::move(loc);
  l.rate = o.loc_rate;
  l.sampling = o.loc_sampling;
  l.inputs = {InputSource::external(0, 8)};
  l.readouts = {{"current", A, engine::OutputFunction::Wta, 0.0}, {"previous", A, engine::OutputFunction::Wta, 0.0}};
  l.expected_inputs = 8;
  engine::ModuleSpec n;
  n.name = "nav";
  n.reservoir = std::move(nav);
  n.rate = o.nav_rate;
  n.sampling = o.nav_sampling;
  n.inputs = {InputSource::external(0, 8), InputSource::outputs("loc", "current")};
  if (o.previous_room) n.inputs.push_back(InputSource::outputs("loc", "previous"));
  n.inputs.push_back(InputSource::external(8, G));
  n.readouts = {{"wheels", 2, engine::OutputFunction::Identity, 0.0}};
  n.expected_inputs = 8 + A * (o.previous_room ? 2 : 1) + G;  // Tables 5.1/5.2: 19 (E4), 30 (E5)
  g.modules = {l, n};
  return g;
}

std::vector<RouteTask> route_tasks(const HrcWorld& w, int count, double jitter_cm, double jitter_deg,
                                   std::uint64_t seed) {
  std::vector<std::pair<int, int>> pairs;
  for (int a : w.goals)
    for (int b : w.goals)
      if (a != b) pairs.emplace_back(a, b);
  std::vector<RouteTask> tasks;
  for (int i = 0; i < count; ++i) {
    const auto [from, to] = pairs[static_cast<std::size_t>(i) % pairs.size()];
    Rng rng(derive_seed(seed, {static_cast<std::uint64_t>(i)}));
    RouteTask t;
    t.from = from;
    t.to = to;
    t.start = start_pose(w, from);
    t.start.x += rng.uniform(-jitter_cm, jitter_cm);
    t.start.y += rng.uniform(-jitter_cm, jitter_cm);
    t.start.heading += rng.uniform(-jitter_deg, jitter_deg) * M_PI / 180.0;
    t.seed = derive_seed(seed, {static_cast<std::uint64_t>(i), 1});
    tasks.push_back(t);
  }
  return tasks;
}

std::vector<sims::Recording> run_routes(const engine::ReservoirGraph& g, const HrcWorld& w,
                                        std::span<const RouteTask> tasks, const RouteRunOptions& o) {
  const auto geometry = w.world.geometry;
  sims::RolloutOptions run;
  run.steps = o.warmup_steps + o.max_steps;
  const std::int64_t warm = o.warmup_steps;
  // Stops after the first recorded step in the goal room (obs.pose: where that step was sensed).
  run.stop = [geometry, warm](const sims::RobotSim&, const sims::Observation& obs) {
    return obs.step >= warm && geometry->room_at(obs.pose.position()) == static_cast<int>(std::lround(obs.behaviour));
  };
  auto run_some = [&](std::span<const RouteTask> some) {
    std::vector<std::unique_ptr<EpuckSim>> sims_;
    std::vector<sims::RobotSim*> ptrs;
    std::vector<sims::Script> scripts;
    for (const auto& t : some) {
      sims_.push_back(std::make_unique<EpuckSim>(geometry, w.robot, t.seed, t.start));
      sims_.back()->set_behaviour(t.to);
      ptrs.push_back(sims_.back().get());
      sims::Script s;
      if (warm > 0) s.hold(0, static_cast<int>(warm));
      scripts.push_back(std::move(s));
    }
    GraphBatchController controller(g, hrc_codec(w), static_cast<Index>(some.size()));
    std::vector<std::uint64_t> seeds(some.size(), 0);
    controller.reset(seeds);
    return sims::run_batch(ptrs, controller, run, scripts);
  };
  if (o.batched) return run_some(tasks);
  std::vector<sims::Recording> out;
  for (std::size_t i = 0; i < tasks.size(); ++i) out.push_back(std::move(run_some(tasks.subspan(i, 1)).front()));
  return out;
}

RouteOutcome judge_route(const HrcWorld& w, const sims::Recording& rec, int from, int to, std::int64_t warmup_steps) {
  RouteOutcome r;
  const auto& rooms = rec.room();
  const std::size_t begin = std::min(rooms.size(), static_cast<std::size_t>(std::max<std::int64_t>(0, warmup_steps)));
  std::size_t end = rooms.size();
  for (std::size_t t = begin; t < rooms.size(); ++t)
    if (rooms[t] == to) {
      end = t + 1;
      r.completed = true;
      break;
    }
  r.steps = static_cast<std::int64_t>(end - begin);
  r.rooms = room_sequence(rooms, begin, end);
  for (std::size_t t = begin; t < end; ++t) r.collision_steps += rec.collision()[t] != 0;
  const auto plan = sims::epuck::plan_route(w.world.nav, from, to);
  r.shortest = r.completed && !plan.empty() && r.rooms.size() == plan.size() && r.rooms.front() == from;
  return r;
}

KidnapOutcome run_kidnap(const engine::ReservoirGraph& g, const HrcWorld& w, const KidnapTask& t,
                         const RouteRunOptions& o) {
  const auto geometry = w.world.geometry;
  EpuckSim sim(geometry, w.robot, t.seed, t.start);
  sims::RobotSim* ptr = &sim;
  GraphBatchController controller(g, hrc_codec(w), 1);
  const std::uint64_t seeds[1] = {0};
  controller.reset(seeds);
  KidnapOutcome out;
  // 1. from -> via (after the warm-up), 2. goal back to `from` for `delay` steps, 3. kidnap.
  sim.set_behaviour(t.via);
  sims::RolloutOptions run;
  run.steps = o.warmup_steps + o.max_steps;
  const std::int64_t warm = o.warmup_steps;
  run.stop = [geometry, warm](const sims::RobotSim&, const sims::Observation& obs) {
    return obs.step >= warm && geometry->room_at(obs.pose.position()) == static_cast<int>(std::lround(obs.behaviour));
  };
  sims::Script hold;
  if (warm > 0) hold.hold(0, static_cast<int>(warm));
  std::vector<sims::Script> scripts{hold};
  out.before = std::move(sims::run_batch(std::span(&ptr, 1), controller, run, scripts).front());
  out.reached_via = !out.before.room().empty() && out.before.room().back() == t.via;
  if (!out.reached_via) return out;
  sim.set_behaviour(t.from);
  sims::RolloutOptions drive;
  drive.steps = t.delay;
  const auto between = std::move(sims::run_batch(std::span(&ptr, 1), controller, drive).front());
  out.before.append(between);
  sim.teleport(t.kidnap);
  sims::RolloutOptions back;
  back.steps = o.max_steps;
  back.stop = [geometry, from = t.from](const sims::RobotSim&, const sims::Observation& obs) {
    return geometry->room_at(obs.pose.position()) == from;
  };
  out.after = std::move(sims::run_batch(std::span(&ptr, 1), controller, back).front());
  const int kidnap_room = geometry->room_at(t.kidnap.position());
  const auto r = judge_route(w, out.after, kidnap_room, t.from, 0);
  out.recovered = r.completed;
  out.direct = r.shortest;
  out.steps_after = r.steps;
  return out;
}

}  // namespace rcnav::experiments::ch5
