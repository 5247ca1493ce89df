#pragma once
// Shared plumbing of the chapter 4 experiments: reservoir specs from a config table, the
// 30-reservoir loop (TBB, thread-count independent), mean/std statistics and result rows.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rcnav/engine/reservoir_spec.hpp"
#include "rcnav/experiments/experiment.hpp"

namespace rcnav::experiments::ch4 {

// Builds a ReservoirSpec from the config table `table` (e.g. "reservoir"): every key of the
// table is a ReservoirSpec field name (engine::set_field); then validates. Unknown fields
// throw InvalidArgument naming "<table>.<field>".
engine::ReservoirSpec reservoir_from_config(const Config& config, std::string_view table = "reservoir");

// Number of random reservoirs: context.reservoirs if > 0, else "protocol.reservoirs".
int reservoir_count(const RunContext& context);

// Mean and spread over reservoirs/runs; std is the sample std (n - 1), NaN when n < 2.
// NaN entries are skipped (e.g. a TP rate of an event absent from a test fold).
struct Stat {
  double mean = 0.0;
  double std = 0.0;
  int n = 0;
};
Stat stat_of(const std::vector<double>& values);

// A result row with the thesis reference value read from the config when the key exists.
ResultRow make_row(const std::string& experiment, const std::string& metric, const std::string& unit,
                   const Stat& stat, const Config& config, std::string_view thesis_key,
                   std::string_view thesis_std_key = "");
// Adds a note to the row when it differs notably from the thesis.
void note_if_notable(ResultRow& row, const std::string& why);

// Runs body(r) for r = 0..count-1 in parallel (TBB, a SerialKernelScope in each task) and
// advances the progress by one per finished reservoir. Results must be written into
// per-r slots by the body, so the outcome does not depend on the schedule.
void for_each_reservoir(int count, Progress* progress, const std::function<void(int)>& body);

// Seed of reservoir r of an experiment: derive_seed(context.seed, {r, purpose}).
std::uint64_t reservoir_seed(std::uint64_t base, int r, std::uint64_t purpose = 0);

// "12.3" style formatting for evidence strings.
std::string fixed(double v, int digits = 1);

}  // namespace rcnav::experiments::ch4
