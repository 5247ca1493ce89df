// The built-in experiments: the factories listed in builtin_experiments.def, registered once.
#include <fmt/format.h>

#include "rcnav/experiments/registry.hpp"
#include "rcnav/kernels/error.hpp"

#define RCNAV_EXPERIMENT(ns, factory, id) \
  namespace rcnav::experiments::ns {      \
  std::shared_ptr<const Experiment> factory(); \
  }
#include "builtin_experiments.def"
#undef RCNAV_EXPERIMENT

namespace rcnav::experiments {
namespace {

struct BuiltinEntry {
  const char* id;
  std::shared_ptr<const Experiment> (*make)();
};

constexpr BuiltinEntry kBuiltin[] = {
#define RCNAV_EXPERIMENT(ns, factory, id) {id, &ns::factory},
#include "builtin_experiments.def"
#undef RCNAV_EXPERIMENT
};

}  // namespace

void register_builtin_experiments() {
  static const bool done = [] {
    for (const BuiltinEntry& entry : kBuiltin) {
      auto experiment = entry.make();
      if (experiment->id() != entry.id)
        throw InvalidArgument(fmt::format("builtin_experiments.def: the factory of '{}' makes '{}'", entry.id,
                                          experiment->id()));
      register_experiment(std::move(experiment));
    }
    return true;
  }();
  (void)done;
}

}  // namespace rcnav::experiments
