// Experiments of this chapter, in catalogue order.
#include "builtin_factories.hpp"
#include "ch4/experiments.hpp"

namespace rcnav::experiments {

std::vector<ExperimentFactory> ch4_factories() {
  return {ch4::make_event_sinar, ch4::make_event_epuck, ch4::make_event_epuck_dtsweep, ch4::make_resample_vs_size, ch4::make_pose_s4,   ch4::make_pose_s5,
          ch4::make_location_s6, ch4::make_location_s6mov,  ch4::make_location_s7, ch4::make_location_e2, ch4::make_location_e3, ch4::make_location_noact, ch4::make_room_e2, ch4::make_room_e3, ch4::make_kidnap_s6};
}

}  // namespace rcnav::experiments
