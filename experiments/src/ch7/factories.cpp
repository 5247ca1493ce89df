// Experiments of this chapter, in catalogue order (the SINAR ones; the e-puck E3 ones need
// the e-puck data of chapter 4 and are not implemented yet).
#include "builtin_factories.hpp"
#include "ch7/experiments.hpp"

namespace rcnav::experiments {

std::vector<ExperimentFactory> ch7_factories() { return {ch7::make_sfa_s6, ch7::make_sfa_s6dyn}; }

}  // namespace rcnav::experiments
