#include "common/sinar_recording.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "rcnav/engine/classification.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/sims/events.hpp"
#include "rcnav/sims/map.hpp"
#include "rcnav/sims/sinar/navigator.hpp"

namespace rcnav::experiments {

std::shared_ptr<const sims::WorldGeometry> load_geometry(const Config& config) {
  const std::string map = config.string("world.map");
  const bool is_path = map.size() > 5 && map.substr(map.size() - 5) == ".toml";
  sims::MapSpec spec = is_path ? sims::load_map(map) : sims::load_world(map);
  return std::make_shared<const sims::WorldGeometry>(std::move(spec));
}

sims::sinar::RobotOptions robot_options_from_config(const Config& config, sims::sinar::RobotOptions o) {
  o.validate();  // the base
  // Each key is applied and validated in turn, so that a refused value is named by its key
  // (the ranges stay in RobotOptions::validate()).
  const auto apply = [&](const char* key, auto set) {
    if (!config.has(key)) return;
    const double value = config.number(key);
    set(value);
    try {
      o.validate();
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(fmt::format("{}: parameter '{}' = {}: {}", config.origin(), key, value, e.what()));
    }
  };
  apply("robot.sensors", [&](double) { o.sensors = static_cast<int>(config.integer_in("robot.sensors", 0, 1 << 20)); });
  apply("robot.distance_noise", [&](double v) { o.noise.distance_std = v; });
  o.noise.colour_std = o.noise.distance_std;
  apply("robot.colour_noise", [&](double v) { o.noise.colour_std = v; });
  apply("robot.radius", [&](double v) { o.radius = v; });
  apply("robot.speed", [&](double v) { o.constant_speed = v; });
  apply("robot.turn_noise_deg", [&](double v) { o.turn_noise_deg = v; });
  apply("robot.speed_noise", [&](double v) { o.speed_noise = v; });
  return o;
}

sims::sinar::RobotOptions robot_from_config(const Config& config) {
  auto o = robot_options_from_config(config, sims::sinar::sinar_ch4());
  o.colour_sensors = false;  // chapter 4 networks see distance sensors only
  return o;
}

sims::sinar::ExplorerOptions explorer_from_config(const Config& config) {
  sims::sinar::ExplorerOptions o;
  o.safe_distance = config.number("controller.safe_distance");
  o.avoid_gain_deg = config.number("controller.avoid_gain_deg");
  o.target_gain = config.number("controller.target_gain");
  o.seek_targets = config.boolean("controller.seek_targets");
  o.wander_std_deg = config.number("controller.wander_std_deg");
  o.wander_corr = config.number("controller.wander_corr");
  o.validate();
  return o;
}

std::string controller_kind(const Config& config) {
  const std::string kind = config.has("controller.kind") ? config.string("controller.kind") : "explorer";
  if (kind != "explorer" && kind != "navigator")
    throw InvalidArgument("controller.kind: \"" + kind + "\" is not one of explorer, navigator");
  return kind;
}

sims::sinar::NavigatorOptions navigator_from_config(const Config& config) {
  sims::sinar::NavigatorOptions o;
  if (config.has("controller.navigator_noise_deg"))
    o.noise_deg = config.number_in("controller.navigator_noise_deg", 0.0, 90.0);
  o.validate();
  return o;
}

sims::Recording record_run(const Config& config, const std::shared_ptr<const sims::WorldGeometry>& geometry,
                           std::uint64_t seed, std::int64_t steps, const StepHook& hook) {
  return record_run_with(robot_from_config(config), config, geometry, seed, steps, hook);
}

sims::Recording record_run_with(const sims::sinar::RobotOptions& robot_options, const Config& config,
                                const std::shared_ptr<const sims::WorldGeometry>& geometry,
                                std::uint64_t seed, std::int64_t steps, const StepHook& hook) {
  if (steps < 1) throw InvalidArgument("data.steps: " + std::to_string(steps) + " must be >= 1");
  sims::sinar::SinarSim sim(geometry, robot_options, seed);
  std::unique_ptr<sims::Controller> teacher;
  if (controller_kind(config) == "navigator") {
    teacher = std::make_unique<sims::sinar::NavigatorController>(sim.world(), sim.body_radius(), sim.sensors(),
                                                                 navigator_from_config(config));
  } else {
    auto controller_options = explorer_from_config(config);
    controller_options.max_turn_deg = robot_options.max_turn_deg;
    teacher = std::make_unique<sims::sinar::ExplorerController>(sim, controller_options);
  }
  sims::Controller& controller = *teacher;
  controller.reset(derive_seed(seed, {7}));
  sims::EventTracker events(geometry->spec());
  sims::Recording rec(robot_options.sensors, robot_options.colour_sensors ? robot_options.sensors : 0);
  rec.reserve(static_cast<std::size_t>(steps));
  for (std::int64_t t = 0; t < steps; ++t) {
    if (hook) hook(t, sim);
    const sims::Observation& obs = sim.sense();
    const sims::Pose pose = obs.pose;
    sims::Labels labels;
    labels.location = geometry->location_at(pose.position());
    labels.room = geometry->room_at(pose.position());
    labels.event = events.update(pose);
    const sims::Action action = controller.act(obs);
    const sims::StepOutcome outcome = sim.step(action, false);
    rec.append(obs, action, sim.last_applied(), labels, outcome);
  }
  return rec;
}

MatrixXd sensor_inputs(const sims::Recording& rec, bool with_turn, double max_turn_deg) {
  const Index T = static_cast<Index>(rec.size());
  const Index n = rec.n_distance();
  MatrixXd u(T, n + (with_turn ? 1 : 0));
  const auto& d = rec.distance();
  const auto& a = rec.applied();
  for (Index t = 0; t < T; ++t) {
    for (Index i = 0; i < n; ++i) u(t, i) = d[static_cast<std::size_t>(t * n + i)];
    if (with_turn) u(t, n) = a[static_cast<std::size_t>(2 * t)] / max_turn_deg;
  }
  return u;
}

MatrixXd pose_targets(const sims::Recording& rec, double width, double height, double cut_deg) {
  const Index T = static_cast<Index>(rec.size());
  MatrixXd y(T, 3);
  const double cut = cut_deg * std::numbers::pi / 180.0;
  for (Index t = 0; t < T; ++t) {
    const auto p = rec.pose_at(static_cast<std::size_t>(t));
    y(t, 0) = p.x / width;
    y(t, 1) = p.y / height;
    y(t, 2) = (sims::wrap_angle(p.heading - cut) + std::numbers::pi) / (2.0 * std::numbers::pi);
  }
  return y;
}

std::vector<int> class_indices(const std::vector<int>& labels, const std::vector<int>& classes) {
  std::vector<int> out(labels.size(), engine::kNoClass);
  for (std::size_t t = 0; t < labels.size(); ++t) {
    const auto it = std::lower_bound(classes.begin(), classes.end(), labels[t]);
    if (it != classes.end() && *it == labels[t]) out[t] = static_cast<int>(it - classes.begin());
  }
  return out;
}

namespace {
template <class Items>
std::vector<int> sorted_labels(const Items& items) {
  std::vector<int> l;
  for (const auto& item : items) l.push_back(item.label);
  std::sort(l.begin(), l.end());
  return l;
}
}  // namespace

std::vector<int> location_labels(const sims::MapSpec& spec) { return sorted_labels(spec.locations); }
std::vector<int> event_labels(const sims::MapSpec& spec) { return sorted_labels(spec.events); }
std::vector<int> room_labels(const sims::MapSpec& spec) { return sorted_labels(spec.rooms); }

}  // namespace rcnav::experiments
