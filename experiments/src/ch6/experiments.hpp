#pragma once
// Factories of the chapter 6 (generative reservoir computing) SINAR experiments.
#include <memory>

#include "rcnav/experiments/experiment.hpp"

namespace rcnav::experiments::ch6 {

std::shared_ptr<const Experiment> make_map_s4();        // ch6.map.S4
std::shared_ptr<const Experiment> make_map_s5();        // ch6.map.S5
std::shared_ptr<const Experiment> make_map_s4color();   // ch6.map.S4color
std::shared_ptr<const Experiment> make_path_s4();       // ch6.path.S4
std::shared_ptr<const Experiment> make_faulttol_s5();   // ch6.faulttol.S5

}  // namespace rcnav::experiments::ch6
