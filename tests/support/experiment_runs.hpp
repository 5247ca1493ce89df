#pragma once
// Helpers shared by the experiment tests: fresh output folders, a full-protocol run of one
// registered experiment with given overrides, and finding a result row by its metric. Include
// after <catch2/catch.hpp>.
#include <filesystem>
#include <string>
#include <vector>

#include "rcnav/experiments/registry.hpp"
#include "rcnav/experiments/runner.hpp"
#include "temp_paths.hpp"

namespace rcnav::test {

// A temporary folder, not yet made, named after the test file's `tag` and the run's `name`,
// unique to this process (temp_paths.hpp) and removed when it exits.
inline std::filesystem::path fresh_dir(const std::string& tag, const std::string& name) {
  return unique_temp_path(tag + "_" + name);
}

// Runs experiment `id` with the full protocol (so the overrides alone set the sizes), quietly.
inline experiments::RunSummary run_with(const std::string& id, std::vector<std::string> overrides,
                                        const std::filesystem::path& out_dir) {
  experiments::register_builtin_experiments();
  const auto e = experiments::require_experiment(id);
  experiments::ExperimentRunOptions o;
  o.protocol = experiments::Protocol::Full;
  o.overrides = std::move(overrides);
  o.out_dir = out_dir;
  o.quiet = true;
  return experiments::run_experiment(*e, o);
}

// The first row whose metric starts with `prefix`; fails the test when there is none.
inline const experiments::ResultRow& row_named(const experiments::RunSummary& s, const std::string& prefix) {
  for (const auto& r : s.result.rows)
    if (r.metric.rfind(prefix, 0) == 0) return r;
  FAIL("no row " << prefix);
  return s.result.rows.front();
}

}  // namespace rcnav::test
