#include "rcnav/experiments/runner.hpp"

#include <fmt/format.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>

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

Config make_config(const Experiment& experiment, Protocol protocol,
                   const std::vector<std::string>& overrides) {
  Config config = Config::parse(experiment.default_config(), experiment.id() + ".toml");
  config.apply_protocol(protocol);
  for (const auto& o : overrides) config.set(o);
  return config;
}

RunSummary run_experiment(const Experiment& experiment, const RunOptions& options) {
  if (options.reservoirs < 0)
    throw InvalidArgument(fmt::format("--reservoirs {}: must be positive", options.reservoirs));
  const Config config = make_config(experiment, options.protocol, options.overrides);
  std::filesystem::create_directories(options.out_dir);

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
  for (auto& row : summary.result.rows)
    if (row.experiment.empty()) row.experiment = experiment.id();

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
  md += to_markdown_table(summary.result.rows);
  if (!summary.result.claims.empty()) {
    md += "\n| thesis claim | verdict | evidence |\n|---|---|---|\n";
    for (const auto& c : summary.result.claims)
      md += fmt::format("| {} | {} | {} |\n", c.text, c.passed ? "PASS" : "FAIL", c.evidence);
  }
  for (const auto& f : summary.result.figures) md += fmt::format("\n![{}]({})\n", f.caption, f.file);
  write_file_atomically(options.out_dir / "table.md", md);
  return summary;
}

}  // namespace rcnav::experiments
