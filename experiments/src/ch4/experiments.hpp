#pragma once
// Factories of the chapter 4 experiments.
#include <memory>

#include "rcnav/experiments/experiment.hpp"

namespace rcnav::experiments::ch4 {

std::shared_ptr<const Experiment> make_event_sinar();        // ch4.event.sinar
std::shared_ptr<const Experiment> make_event_epuck();        // ch4.event.epuck
std::shared_ptr<const Experiment> make_resample_vs_size();   // ch4.resample-vs-size
std::shared_ptr<const Experiment> make_event_epuck_dtsweep();  // ch4.event.epuck.dtsweep
std::shared_ptr<const Experiment> make_pose_s4();            // ch4.pose.S4
std::shared_ptr<const Experiment> make_pose_s5();            // ch4.pose.S5
std::shared_ptr<const Experiment> make_location_s6();        // ch4.loc.S6
std::shared_ptr<const Experiment> make_location_s6mov();     // ch4.loc.S6mov
std::shared_ptr<const Experiment> make_location_s7();        // ch4.loc.S7
std::shared_ptr<const Experiment> make_location_e2();        // ch4.loc.E2
std::shared_ptr<const Experiment> make_location_e3();        // ch4.loc.E3
std::shared_ptr<const Experiment> make_location_noact();     // ch4.loc.noact
std::shared_ptr<const Experiment> make_room_e2();            // ch4.room.E2
std::shared_ptr<const Experiment> make_room_e3();            // ch4.room.E3
std::shared_ptr<const Experiment> make_kidnap_s6();          // ch4.kidnap.S6

}  // namespace rcnav::experiments::ch4
