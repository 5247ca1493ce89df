#pragma once
// One recorded run of the simulated e-puck of chapter 4 (Sec. 4.2.1.2): the robot variant of
// the config on ODE physics (or kinematic), driven by the waypoint follower of the world's
// .nav.toml (E1: turning back at the middle with probability 1/2; E2: equal choices at every
// branching point), and the reservoir inputs of Tables 4.2, 4.5 and 4.6: the 8 infra-red
// readings as sensed and the 2 applied wheel speeds / the largest |wheel speed| of the run,
// n_i = 10.
//
// Config keys read: world.map ("E1", "E2": sims/worlds/<map>.toml + epuck/<map>.nav.toml),
// robot.variant ("epuck1" .. "epuck4", "turretA", "real"), robot.dynamics ("physics" |
// "kinematic"), robot.slip_noise.
#include <cstdint>

#include <nlohmann/json.hpp>

#include "rcnav/experiments/config.hpp"
#include "rcnav/kernels/types.hpp"
#include "rcnav/sims/epuck/worlds.hpp"
#include "rcnav/sims/recording.hpp"

namespace rcnav::experiments::ch4 {

struct EpuckRun {
  sims::epuck::EpuckWorld world;
  sims::Recording recording;
  MatrixXd inputs;       // steps x 10
  nlohmann::json stats;  // collisions, waypoints reached
};

// `steps` steps of one run; all randomness from `seed`. Throws InvalidArgument naming the
// config key for an unknown variant or dynamics, or a world without waypoint paths.
EpuckRun record_epuck_run(const Config& config, std::uint64_t seed, std::int64_t steps);

}  // namespace rcnav::experiments::ch4
