#include "rcnav/experiments/runner.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "rcnav/engine/reservoir_spec.hpp"
#include "rcnav/kernels/atomic_file.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"

namespace rcnav::experiments {

double peak_rss_mb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return 0;
}

void reset_peak_rss() {
  std::ofstream clear("/proc/self/clear_refs");
  if (clear) clear << "5";  // resets VmHWM to the current RSS (Linux >= 4.0)
}

void check_config(const Config& config) {
  config.require_finite_numbers();
  const auto reservoir = config.table_entries("reservoir");
  if (!reservoir) return;
  // The keys that are spec fields, as the chapters read them; other keys are the chapter's own
  // (and a value a field cannot take is left for the chapter to name).
  const auto& fields = engine::spec_field_names();
  engine::ReservoirSpec spec;
  for (const auto& [key, text] : *reservoir) {
    if (std::find(fields.begin(), fields.end(), key) == fields.end()) continue;
    try {
      engine::set_field(spec, key, text);
    } catch (const InvalidArgument&) {
      continue;
    }
  }
  try {
    spec.validate();
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(fmt::format("[reservoir] {}", e.what()));
  }
  // Data that downsampling and the warm-up leave empty: named here, not later by the folds.
  if (config.has("data.steps") && config.has("reservoir.downsample") && config.has("reservoir.warmup")) {
    const std::int64_t steps = config.integer("data.steps");
    const std::int64_t rows = steps / std::max<std::int64_t>(1, spec.downsample);
    if (rows <= spec.warmup)
      throw InvalidArgument(fmt::format(
          "reservoir.downsample={} and reservoir.warmup={}: data.steps = {} leaves {} rows at the reservoir rate, "
          "none after the warm-up",
          spec.downsample, spec.warmup, steps, rows));
  }
}

Config make_config(const Experiment& experiment, Protocol protocol,
                   const std::vector<std::string>& overrides) {
  Config config = Config::parse(experiment.default_config(), experiment.id() + ".toml");
  config.apply_protocol(protocol);
  for (const auto& o : overrides) config.set(o);
  check_config(config);
  return config;
}

OutputFolder::OutputFolder(const std::filesystem::path& dir, std::string argument) : dir_(dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto status = fs::status(dir, ec);
  if (fs::exists(status) && !fs::is_directory(status))
    throw IoError(fmt::format("{} {}: is a file, not a folder", argument, dir.string()));
  // The outermost folder this call creates, removed again if the command fails.
  fs::path top;
  for (fs::path p = dir; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    top = p;
    if (p == p.parent_path()) break;
  }
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw IoError(fmt::format("{} {}: cannot create the folder ({})", argument, dir.string(),
                              ec ? ec.message() : "not a folder"));
  created_ = !top.empty();
  const auto lock_path = dir / ".rcnav.lock";
  fd_ = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    const int err = errno;
    if (created_) fs::remove_all(top, ec);
    throw IoError(fmt::format("{} {}: cannot write in the folder ({})", argument, dir.string(), std::strerror(err)));
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char pid[32] = {};
    const auto n = ::pread(fd_, pid, sizeof pid - 1, 0);
    std::string holder;  // the digits the holder wrote (the file is anyone's to scribble on)
    for (ssize_t i = 0; i < n && pid[i] >= '0' && pid[i] <= '9'; ++i) holder += pid[i];
    ::close(fd_);
    fd_ = -1;
    throw InvalidArgument(fmt::format("{} {}: another rcnav process{} is writing this folder; wait for it or use another {}",
                                      argument, dir.string(), holder.empty() ? "" : " (pid " + holder + ")", argument));
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) == 0) (void)!::pwrite(fd_, pid.data(), pid.size(), 0);
  top_ = top;
}

OutputFolder::~OutputFolder() {
  if (!keep_ && created_) {
    std::error_code ec;
    std::filesystem::remove_all(top_, ec);
  }
  if (fd_ >= 0) ::close(fd_);
}

RunSummary run_experiment(const Experiment& experiment, const ExperimentRunOptions& options) {
  if (options.reservoirs < 0)
    throw InvalidArgument(fmt::format("--reservoirs {}: must be positive", options.reservoirs));
  const Config config = make_config(experiment, options.protocol, options.overrides);
  OutputFolder folder(options.out_dir);

  RunSummary summary;
  summary.id = experiment.id();
  summary.out_dir = options.out_dir;
  reset_peak_rss();
  const auto start = std::chrono::steady_clock::now();
  Progress progress(experiment.id(), 1, options.quiet);
  RunContext context{config, options.protocol, options.out_dir,
                     derive_seed(options.seed, {hash_name(experiment.id())}), options.reservoirs,
                     &progress, experiment.id()};
  summary.result = experiment.run(context);
  progress.finish();
  summary.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.peak_rss_mb = peak_rss_mb();
  if (config.has("report.calibration")) summary.calibration = config.string("report.calibration");
  for (auto& row : summary.result.rows) {
    if (row.experiment.empty()) row.experiment = experiment.id();
    // A quick run's gap is first the quick protocol's (E3 location: 53.9 % quick, 83.5 % full),
    // so its reason says that instead of blaming maps or models.
    if (options.protocol == Protocol::Quick && row.differs_notably()) row.note = kQuickProtocolNote;
  }

  nlohmann::json j = to_json(summary.result);
  j["experiment"] = experiment.id();
  j["protocol"] = to_string(options.protocol);
  j["seed"] = options.seed;
  j["overrides"] = options.overrides;
  j["config"] = config.to_toml();
  j["wall_seconds"] = summary.wall_seconds;
  j["peak_rss_mb"] = summary.peak_rss_mb;
  write_file_atomically(options.out_dir / "results.json", j.dump(2) + "\n");

  std::string csv = csv_header() + "\n";
  for (const auto& r : summary.result.rows) csv += to_csv_line(r) + "\n";
  write_file_atomically(options.out_dir / "table.csv", csv);

  std::string md = fmt::format("# {}\n\nProtocol: {}. Wall time {:.1f} s, peak memory {:.0f} MB.\n\n",
                               experiment.id(), to_string(options.protocol), summary.wall_seconds,
                               summary.peak_rss_mb);
  md += calibration_note(summary.calibration);
  md += to_markdown_table(summary.result.rows);
  if (!summary.result.claims.empty()) {
    md += "\n| thesis claim | verdict | evidence |\n|---|---|---|\n";
    for (const auto& c : summary.result.claims)
      md += fmt::format("| {} | {} | {} |\n", c.text, c.passed ? "PASS" : "FAIL", c.evidence);
  }
  for (const auto& f : summary.result.figures) md += fmt::format("\n![{}]({})\n", f.caption, f.file);
  write_file_atomically(options.out_dir / "table.md", md);
  folder.keep();
  return summary;
}

}  // namespace rcnav::experiments
