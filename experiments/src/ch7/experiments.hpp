#pragma once
// Factories of the chapter 7 SINAR experiments.
#include <memory>

#include "rcnav/experiments/experiment.hpp"

namespace rcnav::experiments::ch7 {

std::shared_ptr<const Experiment> make_sfa_s6();     // ch7.sfa.S6
std::shared_ptr<const Experiment> make_sfa_s6dyn();  // ch7.sfa.S6dyn

}  // namespace rcnav::experiments::ch7
