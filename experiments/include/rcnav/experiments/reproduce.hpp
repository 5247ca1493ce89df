#pragma once
// `rcnav reproduce`: every implemented experiment, one output folder, one REPORT.md.
#include <filesystem>
#include <string>
#include <vector>

#include "rcnav/experiments/runner.hpp"

namespace rcnav::experiments {

struct ReproduceOptions {
  ExperimentRunOptions run;                      // protocol, seed, out_dir (the report folder)
  std::vector<std::string> only;       // chapter filters like "ch3" or full IDs; empty = all
};

// Runs the selected experiments (each in out_dir/<id>/), writes out_dir/table.csv (all rows),
// out_dir/REPORT.md and out_dir/report.json. Returns the summaries.
std::vector<RunSummary> reproduce(const ReproduceOptions& options);

// The report text for finished runs (also used by tests).
std::string report_markdown(const std::vector<RunSummary>& runs, Protocol protocol,
                            double total_seconds);

}  // namespace rcnav::experiments
