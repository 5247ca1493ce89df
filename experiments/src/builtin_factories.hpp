#pragma once
// Factories of the built-in experiments, in catalogue order.
#include <functional>
#include <memory>
#include <vector>

#include "rcnav/experiments/experiment.hpp"

namespace rcnav::experiments {

using ExperimentFactory = std::function<std::shared_ptr<const Experiment>()>;
std::vector<ExperimentFactory> builtin_factories();  // defined in builtin_list.cpp

// One list per chapter, each defined in <chapter folder>/factories.cpp.
std::vector<ExperimentFactory> ch3_factories();
std::vector<ExperimentFactory> ch4_factories();
std::vector<ExperimentFactory> ch5_factories();
std::vector<ExperimentFactory> ch6_factories();
std::vector<ExperimentFactory> ch7_factories();
std::vector<ExperimentFactory> appa_factories();

}  // namespace rcnav::experiments
