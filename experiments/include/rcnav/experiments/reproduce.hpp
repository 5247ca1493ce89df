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

// The thesis's claims that compare two experiments, checked where both ran: today "S5 pose
// estimation is harder than S4" (Tables 4.4, 4.5): ch4.pose.S5's mean test NMSE (the row
// "test NMSE (mean of x, y, heading)") above ch4.pose.S4's. Listed in REPORT.md.
std::vector<Claim> cross_experiment_claims(const std::vector<RunSummary>& runs);

// The report text for finished runs (also used by tests).
std::string report_markdown(const std::vector<RunSummary>& runs, Protocol protocol,
                            double total_seconds);

}  // namespace rcnav::experiments
