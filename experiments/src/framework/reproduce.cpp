#include "rcnav/experiments/reproduce.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>

#include "rcnav/engine/version.hpp"
#include "rcnav/experiments/registry.hpp"
#include "rcnav/kernels/atomic_file.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/threading.hpp"

namespace rcnav::experiments {

namespace {

bool selected(const std::string& id, const std::vector<std::string>& only) {
  if (only.empty()) return true;
  for (const auto& f : only)
    if (id == f || id.rfind(f + ".", 0) == 0) return true;
  return false;
}

}  // namespace

namespace {

const ResultRow* find_row(const std::vector<RunSummary>& runs, const std::string& id, const std::string& metric) {
  for (const auto& r : runs)
    if (r.id == id)
      for (const auto& row : r.result.rows)
        if (row.metric == metric) return &row;
  return nullptr;
}

}  // namespace

std::vector<Claim> cross_experiment_claims(const std::vector<RunSummary>& runs) {
  std::vector<Claim> claims;
  const std::string metric = "test NMSE (mean of x, y, heading)";
  const ResultRow* s4 = find_row(runs, "ch4.pose.S4", metric);
  const ResultRow* s5 = find_row(runs, "ch4.pose.S5", metric);
  if (s4 && s5) {
    std::string evidence = fmt::format("rule: S5's mean test NMSE above S4's; S5 {:.4g} (n = {}), S4 {:.4g} (n = {})",
                                       s5->rcnav_mean, s5->n, s4->rcnav_mean, s4->n);
    if (s5->thesis && s4->thesis) evidence += fmt::format("; thesis {:.4g} vs {:.4g}", *s5->thesis, *s4->thesis);
    claims.push_back({"S5 pose estimation is harder than S4 (ch4.pose.S5 vs ch4.pose.S4)",
                      s5->rcnav_mean > s4->rcnav_mean, evidence});
  }
  return claims;
}

std::string report_markdown(const std::vector<RunSummary>& runs, Protocol protocol, double total_seconds) {
  std::string md = "# rcnav reproduction report\n\n";
  md += fmt::format(
      "rcnav {} — protocol **{}** ({}). {} experiments, total wall time {:.1f} s on {} threads.\n\n",
      version(), to_string(protocol),
      protocol == Protocol::Quick ? "fewer reservoirs and shorter data than the thesis; run `rcnav reproduce --full` for the thesis's protocol"
                                  : "the thesis's protocol: reservoirs, runs, folds and data lengths as in its tables",
      runs.size(), total_seconds, thread_count());
  md += "Every rcnav number below is computed by this run. The thesis's values come from the experiment "
        "configs (experiments/configs/), printed beside ours with the difference. Rows marked "
        "**differs** are outside the thesis's tolerance (2 of its std where it gives one, else 5 points for "
        "percentages and 20 % of the value for errors, NMSE and counts); the note says the likely reason. "
        "rcnav's 95 % confidence interval (Student's t over its reservoirs or runs) is shown beside its mean. "
        "Experiments whose world or controller was revised on their own data say so above their table. "
        "Worlds, teachers and robots are rcnav's own re-creations "
        "(the thesis shows its maps only as figures), see docs/sims.md.\n\n";
  md += "| experiment | wall time (s) | peak memory (MB) | rows | claims passed |\n|---|---|---|---|---|\n";
  for (const auto& r : runs) {
    int passed = 0;
    for (const auto& c : r.result.claims) passed += c.passed;
    md += fmt::format("| [{}](#{}) | {:.1f} | {:.0f} | {} | {}/{} |\n", r.id, r.id, r.wall_seconds,
                      r.peak_rss_mb, r.result.rows.size(), passed, r.result.claims.size());
  }
  if (const auto cross = cross_experiment_claims(runs); !cross.empty()) {
    md += "\n## Claims across experiments\n\n| thesis claim | verdict | evidence |\n|---|---|---|\n";
    for (const auto& c : cross) md += fmt::format("| {} | {} | {} |\n", c.text, c.passed ? "PASS" : "FAIL", c.evidence);
  }
  for (const auto& r : runs) {
    md += fmt::format("\n## {}\n\n", r.id);
    md += calibration_note(r.calibration);
    md += to_markdown_table(r.result.rows);
    if (!r.result.claims.empty()) {
      md += "\n| thesis claim | verdict | evidence |\n|---|---|---|\n";
      for (const auto& c : r.result.claims)
        md += fmt::format("| {} | {} | {} |\n", c.text, c.passed ? "PASS" : "FAIL", c.evidence);
    }
    // Per-stage wall times, where the experiment reports them (details.seconds: name -> s).
    if (const auto it = r.result.details().find("seconds"); it != r.result.details().end() && it->is_object()) {
      std::string stages;
      for (const auto& [name, v] : it->items())
        if (v.is_number()) stages += fmt::format("{}{} {:.1f}", stages.empty() ? "" : ", ", name, v.get<double>());
      if (!stages.empty()) md += "\nStage times (s): " + stages + ".\n";
    }
    for (const auto& f : r.result.figures)
      md += fmt::format("\n![{}]({}/{})\n*{}*\n", f.caption, r.id, f.file, f.caption);
  }
  return md;
}

std::vector<RunSummary> reproduce(const ReproduceOptions& options) {
  register_builtin_experiments();
  std::vector<std::shared_ptr<const Experiment>> chosen;
  for (const auto& e : registered_experiments())
    if (selected(e->id(), options.only)) chosen.push_back(e);
  if (chosen.empty())
    throw InvalidArgument(fmt::format("--only {}: selects no implemented experiment (see `rcnav list`)",
                                      fmt::join(options.only, ",")));
  // Every config is built and checked before anything runs or is written.
  for (const auto& e : chosen) {
    try {
      (void)make_config(*e, options.run.protocol, options.run.overrides);
    } catch (const InvalidArgument& ex) {
      throw InvalidArgument(fmt::format("{}: {}", e->id(), ex.what()));
    }
  }
  if (options.run.reservoirs < 0)
    throw InvalidArgument(fmt::format("--reservoirs {}: must be positive", options.run.reservoirs));
  OutputFolder folder(options.run.out_dir);  // one writer per report folder
  const auto start = std::chrono::steady_clock::now();
  std::vector<RunSummary> runs;
  std::string csv = csv_header() + "\n";
  nlohmann::json report = nlohmann::json::array();
  for (const auto& e : chosen) {
    ExperimentRunOptions run = options.run;
    run.out_dir = options.run.out_dir / e->id();
    // The run's log goes to stdout, so that a failure leaves one line on stderr: the error,
    // which names the experiment.
    if (!run.quiet) fmt::print("== {} ({})\n", e->id(), e->measures());
    std::fflush(stdout);
    try {
      runs.push_back(run_experiment(*e, run));
    } catch (const InvalidArgument& ex) {
      throw InvalidArgument(fmt::format("{}: {}", e->id(), ex.what()));
    } catch (const NumericalError& ex) {
      throw NumericalError(fmt::format("{}: {}", e->id(), ex.what()));
    } catch (const IoError& ex) {
      throw IoError(fmt::format("{}: {}", e->id(), ex.what()));
    }
    folder.keep();  // an interrupted run keeps what finished
    if (!run.quiet)
      fmt::print("   done in {:.1f} s, peak {:.0f} MB\n", runs.back().wall_seconds, runs.back().peak_rss_mb);
    for (const auto& r : runs.back().result.rows) csv += to_csv_line(r) + "\n";
    report.push_back({{"experiment", e->id()}, {"wall_seconds", runs.back().wall_seconds},
                      {"peak_rss_mb", runs.back().peak_rss_mb}, {"result", to_json(runs.back().result)}});
    // Rewrite the combined files after each experiment: an interrupted run keeps what finished.
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    write_file_atomically(options.run.out_dir / "table.csv", csv);
    write_file_atomically(options.run.out_dir / "report.json", report.dump(2) + "\n");
    write_file_atomically(options.run.out_dir / "REPORT.md", report_markdown(runs, options.run.protocol, total));
  }
  return runs;
}

}  // namespace rcnav::experiments
