#pragma once
// One recorded run of the simulated e-puck of chapter 4 (Sec. 4.2.1.2, 4.2.1.3): the robot
// variant of the config on ODE physics (or kinematic), driven by the data controller
// controller.kind:
//   "waypoint"       the waypoint follower of the world's .nav.toml (the default when the
//                    config has no controller.kind; E1: turning back at the middle with
//                    probability 1/2; E2: equal choices at every branching point);
//   "wall_follower"  the wall follower that switches sides with probability controller.tau
//                    per second (E3, the real e-puck's controller);
// and the reservoir inputs of Tables 4.2, 4.5 and 4.6: the 8 infra-red readings as sensed and,
// unless data.motor_inputs = false (the real e-puck, n_i = 8), the 2 applied wheel speeds /
// the largest |wheel speed| of the run (n_i = 10).
//
// Config keys read: world.map ("E1", "E2", "E3": sims/worlds/<map>.toml + epuck/<map>.nav.toml),
// robot.variant ("epuck1" .. "epuck4", "turretA", "real"), robot.dynamics ("physics" |
// "kinematic"), robot.slip_noise; optional controller.kind, controller.tau, data.motor_inputs.
#include <cstdint>

#include <nlohmann/json.hpp>

#include "rcnav/experiments/config.hpp"
#include "rcnav/kernels/types.hpp"
#include "rcnav/sims/epuck/sim.hpp"
#include "rcnav/sims/epuck/worlds.hpp"
#include "rcnav/sims/recording.hpp"

namespace rcnav::experiments {

struct EpuckRun {
  sims::epuck::EpuckWorld world;
  sims::Recording recording;
  MatrixXd inputs;       // steps x 10 (or x 8 without the motors)
  nlohmann::json stats;  // collisions; waypoints reached or side switches
};

// The robot of robot.variant, robot.dynamics and robot.slip_noise, validated; InvalidArgument
// naming the key for an unknown variant or dynamics.
sims::epuck::EpuckOptions epuck_options_from_config(const Config& config);

// `steps` steps of one run; all randomness from `seed`. Throws InvalidArgument naming the
// config key for an unknown variant, dynamics or controller, or a waypoint follower in a world
// without waypoint paths.
EpuckRun record_epuck_run(const Config& config, std::uint64_t seed, std::int64_t steps);

}  // namespace rcnav::experiments
