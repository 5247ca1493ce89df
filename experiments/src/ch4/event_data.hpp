#pragma once
// The event-detection dataset of chapter 4 (Sec. 4.3), for either robot of Table 4.2:
//   world.robot = "sinar"   the SINAR explorer in a SINAR map (S3): 17 distance sensors + the
//                           applied direction adjustment (data.turn_input), n_i = 18;
//   world.robot = "epuck"   one run of the e-puck and its data controller (epuck_data.hpp; E1:
//                           the waypoint follower, turning back at the middle with probability
//                           1/2): its 8 infra-red sensors + the 2 applied wheel speeds, n_i = 10.
// Events come from the map's [[event]] areas; targets as in classification_task.hpp.
//
// Config keys read: world.robot, world.map, data.steps, targets.relabel; for SINAR the keys
// of sinar_data.hpp and data.turn_input; for the e-puck those of epuck_data.hpp.
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/classification_task.hpp"
#include "rcnav/experiments/config.hpp"

namespace rcnav::experiments::ch4 {

struct EventData {
  ClassData data;
  std::vector<int> labels;  // event labels, sorted
  std::int64_t steps = 0;
  double simulation_seconds = 0.0;
  nlohmann::json stats;     // collisions (and captures for SINAR) of the recorded run
};

// One recorded run of data.steps steps; all randomness from `seed`.
EventData record_event_data(const Config& config, std::uint64_t seed);

}  // namespace rcnav::experiments::ch4
