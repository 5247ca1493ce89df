// The built-in experiments: the chapter lists in thesis order.
#include "builtin_factories.hpp"

namespace rcnav::experiments {

std::vector<ExperimentFactory> builtin_factories() {
  std::vector<ExperimentFactory> all;
  for (auto list : {ch3_factories(), ch4_factories(), ch5_factories(), ch6_factories(),
                    ch7_factories(), appa_factories()})
    all.insert(all.end(), list.begin(), list.end());
  return all;
}

}  // namespace rcnav::experiments
