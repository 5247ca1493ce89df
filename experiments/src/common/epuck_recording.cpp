#include "common/epuck_recording.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/sims/epuck/drive.hpp"
#include "rcnav/sims/epuck/sim.hpp"
#include "rcnav/sims/epuck/wall_follower.hpp"
#include "rcnav/sims/epuck/waypoint.hpp"
#include "rcnav/sims/rollout.hpp"

namespace rcnav::experiments {

sims::epuck::EpuckOptions epuck_options_from_config(const Config& config) {
  sims::epuck::EpuckOptions o;
  const std::string variant = config.string("robot.variant");
  const auto v = sims::epuck::parse_variant(variant);
  if (!v) throw InvalidArgument("robot.variant: '" + variant + "' is not an e-puck variant (epuck1 .. epuck4, turretA, real)");
  o.model = sims::epuck::epuck_model(*v);
  const std::string dynamics = config.string("robot.dynamics");
  if (dynamics == "physics")
    o.dynamics = sims::epuck::Dynamics::Physics;
  else if (dynamics == "kinematic")
    o.dynamics = sims::epuck::Dynamics::Kinematic;
  else
    throw InvalidArgument("robot.dynamics: '" + dynamics + "' is not physics or kinematic");
  o.slip_noise = config.number_in("robot.slip_noise", 0.0, 1.0);
  o.validate();
  return o;
}

namespace {

// The wheel inputs are divided by the largest |wheel speed| of the run, so they span [-1, 1]
// like the SINAR turn input (the thesis does not say how it scaled its motor inputs; the motor
// limit of 1,000 steps/s is 4 to 16 times the waypoint follower's speeds, which left those
// inputs near 0).
MatrixXd epuck_inputs(const sims::Recording& rec, const sims::epuck::EpuckModel& model) {
  const Index T = static_cast<Index>(rec.size()), n = rec.n_distance();
  MatrixXd u(T, n + 2);
  const auto& d = rec.distance();
  const auto& a = rec.applied();
  double top = 0.0;
  for (Index t = 0; t < T; ++t) {
    for (Index i = 0; i < n; ++i) u(t, i) = d[static_cast<std::size_t>(t * n + i)];
    const sims::Action act{a[static_cast<std::size_t>(2 * t)], a[static_cast<std::size_t>(2 * t + 1)]};
    const auto w = sims::epuck::action_to_wheels(model, act);
    u(t, n) = w.left;
    u(t, n + 1) = w.right;
    top = std::max({top, std::abs(w.left), std::abs(w.right)});
  }
  if (top > 0.0) u.rightCols(2) /= top;
  return u;
}

}  // namespace

EpuckRun record_epuck_run(const Config& config, std::uint64_t seed, std::int64_t steps) {
  const auto options = epuck_options_from_config(config);
  const std::string kind = config.has("controller.kind") ? config.string("controller.kind") : "waypoint";
  EpuckRun out;
  out.world = sims::epuck::load_epuck_world(config.string("world.map"));
  sims::epuck::EpuckSim sim(out.world.geometry, options, derive_seed(seed, {1}));
  sims::RolloutOptions ro;
  ro.steps = steps;
  if (kind == "waypoint") {
    if (out.world.nav.paths.empty())
      throw InvalidArgument("world.map: '" + config.string("world.map") + "' has no waypoint paths (.nav.toml [paths])");
    sims::epuck::WaypointFollower follower(options.model, out.world.nav.paths);
    follower.reset(derive_seed(seed, {7}));
    out.recording = sims::run_rollout(sim, follower, ro);
    out.stats = {{"collisions", out.recording.collisions()}, {"waypoints_reached", follower.reached()}};
  } else if (kind == "wall_follower") {
    sims::epuck::WallFollowerOptions wo;
    wo.tau = config.number_in("controller.tau", 0.0, 1.0);
    sims::epuck::WallFollower follower(options.model, wo);
    follower.reset(derive_seed(seed, {7}));
    out.recording = sims::run_rollout(sim, follower, ro);
    out.stats = {{"collisions", out.recording.collisions()}, {"side_switches", follower.switches()}};
  } else {
    throw InvalidArgument("controller.kind: '" + kind + "' is not waypoint or wall_follower");
  }
  out.inputs = epuck_inputs(out.recording, options.model);
  if (config.has("data.motor_inputs") && !config.boolean("data.motor_inputs"))
    out.inputs = MatrixXd(out.inputs.leftCols(out.inputs.cols() - 2));
  return out;
}

}  // namespace rcnav::experiments
