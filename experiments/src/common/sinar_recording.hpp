#pragma once
// Data generation for the chapter 4 SINAR experiments: the world, robot and explorer from
// the config's [world], [robot] and [controller] tables, a recorded closed-loop run, and the
// network inputs and labels cut from the recording.
//
// Config keys read (all required in the experiment's config file):
//   world.map                 "S6" (a map of sims/worlds) or a path to a map .toml file
//   robot.sensors, robot.distance_noise, robot.radius, robot.speed, robot.turn_noise_deg
//   controller.*              sims::sinar::ExplorerOptions fields (rcnav/sims/sinar/explorer.hpp)
// Optional:
//   controller.kind           "explorer" (default) or "navigator": sims' shortest-path target
//                             seeker (rcnav/sims/sinar/navigator.hpp), which drives to the one
//                             visible target along shortest paths; its trajectories repeat
//                             (a few routes between targets), the explorer's wander varies them
//   controller.navigator_noise_deg  the navigator's turn noise (default NavigatorOptions's 2)
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "rcnav/sims/sinar/explorer.hpp"
#include "rcnav/experiments/config.hpp"
#include "rcnav/kernels/types.hpp"
#include "rcnav/sims/recording.hpp"
#include "rcnav/sims/sinar/navigator.hpp"
#include "rcnav/sims/sinar/robot.hpp"
#include "rcnav/sims/world.hpp"

namespace rcnav::experiments {

// Loads "world.map" (a world name or a path ending in .toml) once per call.
std::shared_ptr<const sims::WorldGeometry> load_geometry(const Config& config);

// The [robot] table over `base` (a SINAR variant: sinar1() for chapter 3, sinar_ch4() for
// chapters 4-7), the one reader of RobotOptions: robot.sensors, robot.distance_noise,
// robot.colour_noise (default: the distance noise), robot.radius, robot.speed,
// robot.turn_noise_deg and robot.speed_noise, each where the config has it. The ranges are
// RobotOptions::validate()'s alone; its error comes back naming the config, the key and the value.
sims::sinar::RobotOptions robot_options_from_config(const Config& config, sims::sinar::RobotOptions base);
// Chapters 4-7: sinar_ch4() under the [robot] table, distance sensors only.
sims::sinar::RobotOptions robot_from_config(const Config& config);
sims::sinar::ExplorerOptions explorer_from_config(const Config& config);
std::string controller_kind(const Config& config);  // validated "explorer" or "navigator"
sims::sinar::NavigatorOptions navigator_from_config(const Config& config);

// Called at the start of step t (before sensing); may teleport the robot (kidnapping).
using StepHook = std::function<void(std::int64_t step, sims::RobotSim& robot)>;

// A recorded run of `steps` steps of the explorer from the map's start pose. All randomness
// from `seed`: world and robot noise (SinarSim streams), controller ({seed, 7}).
sims::Recording record_run(const Config& config, const std::shared_ptr<const sims::WorldGeometry>& geometry,
                           std::uint64_t seed, std::int64_t steps, const StepHook& hook = {});

// The same run with the robot given explicitly (e.g. with colour sensors added); the
// controller still comes from config. Colour readings are recorded when the robot has them.
sims::Recording record_run_with(const sims::sinar::RobotOptions& robot_options, const Config& config,
                                const std::shared_ptr<const sims::WorldGeometry>& geometry,
                                std::uint64_t seed, std::int64_t steps, const StepHook& hook = {});

// Network inputs, one row per step: the distance readings (as the robot sensed them, noisy),
// and with `with_turn` the applied direction adjustment divided by the robot's maximum turn
// (in [-1, 1]): n_i = 17 + 1 for SINAR (Tables 4.2, 4.5), 17 (Table 4.4).
MatrixXd sensor_inputs(const sims::Recording& rec, bool with_turn, double max_turn_deg);

// Pose targets (Sec. 4.4.4.1, normalisation unspecified in the thesis): x / width, y / height,
// and the heading mapped to [0, 1) by (wrap(heading - cut) + pi) / (2 pi), so the jump of the
// wrap-around sits at the heading `cut_deg` (rcnav's choice; documented in docs/ch4.md).
MatrixXd pose_targets(const sims::Recording& rec, double width, double height, double cut_deg);

// Class index per step from labels: label -> index of the label in `classes` (sorted label
// values), kNoClass (-1) for a label not in it (e.g. 0 = no event).
std::vector<int> class_indices(const std::vector<int>& labels, const std::vector<int>& classes);

// The location, event and room labels of a map, each sorted.
std::vector<int> location_labels(const sims::MapSpec& spec);
std::vector<int> event_labels(const sims::MapSpec& spec);
std::vector<int> room_labels(const sims::MapSpec& spec);

}  // namespace rcnav::experiments
