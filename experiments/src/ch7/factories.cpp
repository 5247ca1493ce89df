// Experiments of this chapter, in catalogue order (none implemented yet).
#include "builtin_factories.hpp"

namespace rcnav::experiments {

std::vector<ExperimentFactory> ch7_factories() { return {}; }

}  // namespace rcnav::experiments
