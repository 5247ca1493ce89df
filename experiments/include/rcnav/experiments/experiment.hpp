#pragma once
// One unit per thesis experiment ID. An experiment generates its data with the simulators,
// trains, tests, and returns an ExperimentResult. Experiments register themselves in the
// registry (registry.hpp) and are run by `rcnav run`, `sweep` and `reproduce`.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "rcnav/experiments/config.hpp"
#include "rcnav/experiments/progress.hpp"
#include "rcnav/experiments/result.hpp"

namespace rcnav::experiments {

// What a run needs; owned by the caller, read-only for the experiment except `progress`.
struct RunContext {
  const Config& config;                   // defaults + protocol + overrides
  Protocol protocol = Protocol::Quick;
  std::filesystem::path out_dir;          // figures and extra files go here
  std::uint64_t seed = 0;                 // base of every random stream of this run
  int reservoirs = 0;                     // 0 = take from config ("protocol.reservoirs")
  Progress* progress = nullptr;           // may be null
  std::string id;                         // the experiment's ID (set by the runner)
};

class Experiment {
 public:
  virtual ~Experiment() = default;
  virtual std::string id() const = 0;           // e.g. "ch3.recna"
  virtual int chapter() const = 0;              // 3..7, or 0 for Appendix A
  virtual std::string measures() const = 0;     // one line: what it measures
  virtual std::string default_config() const = 0;  // TOML text
  virtual ExperimentResult run(const RunContext& context) const = 0;
};

}  // namespace rcnav::experiments
