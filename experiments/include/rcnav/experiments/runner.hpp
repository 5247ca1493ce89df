#pragma once
// Running experiments and writing their outputs (results.json, table.md, table.csv) atomically.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "rcnav/experiments/experiment.hpp"

namespace rcnav::experiments {

struct ExperimentRunOptions {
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
  // Where a world, robot or controller was revised on this experiment's own data (the config's
  // report.calibration text; empty when nothing was): calibrated numbers are not independent.
  std::string calibration;
};

// The reason a quick run gives on every row outside the thesis's tolerance.
inline constexpr const char* kQuickProtocolNote =
    "quick protocol: fewer reservoirs and shorter data than the thesis's; compare with --full";

// Builds the config (defaults, protocol, overrides) of an experiment; throws InvalidArgument.
Config make_config(const Experiment& experiment, Protocol protocol,
                   const std::vector<std::string>& overrides);

// Range checks of a built config that need no work: every number finite, and the
// [reservoir] table (its keys that are ReservoirSpec fields) a valid spec. InvalidArgument
// naming the key. make_config() calls it, so run, sweep and reproduce refuse a bad value
// before any output is written.
void check_config(const Config& config);

// An output folder owned by one writer. The constructor creates `dir` if missing and takes an
// advisory lock (flock) on `dir/.rcnav.lock`; a second process asking for the same folder gets
// InvalidArgument "<argument> <dir>: another rcnav process (pid N) is writing this folder". The
// kernel drops the lock when the process exits or is killed, so a stale lock file never blocks.
// A folder this object created is removed again by the destructor unless keep() was called,
// so a failed command leaves nothing behind. Folder errors (a file in the way, no permission,
// /proc) -> IoError naming the argument and the path.
class OutputFolder {
 public:
  explicit OutputFolder(const std::filesystem::path& dir, std::string argument = "--out");
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  void keep() noexcept { keep_ = true; }
  bool created() const noexcept { return created_; }

 private:
  std::filesystem::path dir_, top_;
  int fd_ = -1;
  bool created_ = false, keep_ = false;
};

// Runs one experiment into options.out_dir (created and locked, see OutputFolder; removed again
// if the run fails and the folder was new) and writes its files.
RunSummary run_experiment(const Experiment& experiment, const ExperimentRunOptions& options);

// Peak resident set size of this process in MB (VmHWM), and a reset of that peak so the next
// experiment measures its own (Linux clear_refs; a no-op elsewhere).
double peak_rss_mb();
void reset_peak_rss();

}  // namespace rcnav::experiments
