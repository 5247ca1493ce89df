#pragma once
// Running experiments and writing their outputs (results.json, table.md, table.csv) atomically.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "rcnav/experiments/experiment.hpp"

namespace rcnav::experiments {

struct RunOptions {
  Protocol protocol = Protocol::Quick;
  std::vector<std::string> overrides;   // "key=value"
  int reservoirs = 0;                   // 0 = from the config
  std::uint64_t seed = 20110101;        // base seed of the run
  std::filesystem::path out_dir = "out";
  bool quiet = false;                   // no progress output
};

struct RunSummary {
  std::string id;
  ExperimentResult result;
  double wall_seconds = 0;
  double peak_rss_mb = 0;   // peak resident memory during this experiment
  std::filesystem::path out_dir;
};

// Builds the config (defaults, protocol, overrides) of an experiment; throws InvalidArgument.
Config make_config(const Experiment& experiment, Protocol protocol,
                   const std::vector<std::string>& overrides);

// Runs one experiment into options.out_dir (created) and writes its files.
RunSummary run_experiment(const Experiment& experiment, const RunOptions& options);

// Peak resident set size of this process in MB (VmHWM), and a reset of that peak so the next
// experiment measures its own (Linux clear_refs; a no-op elsewhere).
double peak_rss_mb();
void reset_peak_rss();

}  // namespace rcnav::experiments
