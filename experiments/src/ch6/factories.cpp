// Experiments of this chapter, in catalogue order.
#include "builtin_factories.hpp"
#include "ch6/experiments.hpp"

namespace rcnav::experiments {

std::vector<ExperimentFactory> ch6_factories() {
  return {ch6::make_map_s4, ch6::make_map_s5, ch6::make_map_s4color, ch6::make_path_s4, ch6::make_faulttol_s5};
}

}  // namespace rcnav::experiments
