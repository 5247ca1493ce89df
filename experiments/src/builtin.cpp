// The built-in experiments. Each experiment file defines a make_<id>() factory; add it here.
#include "rcnav/experiments/registry.hpp"
#include "builtin_factories.hpp"

namespace rcnav::experiments {

void register_builtin_experiments() {
  static const bool done = [] {
    for (auto& make : builtin_factories()) register_experiment(make());
    return true;
  }();
  (void)done;
}

}  // namespace rcnav::experiments
