// Experiments of chapter 3, in catalogue order.
#include "builtin_factories.hpp"
#include "recna_experiment.hpp"
#include "tmaze_experiment.hpp"

namespace rcnav::experiments {

std::vector<ExperimentFactory> ch3_factories() {
  return {[] { return std::make_shared<ch3::RecnaExperiment>(); },
          [] { return std::make_shared<ch3::TmazeExperiment>(); }};
}

}  // namespace rcnav::experiments
