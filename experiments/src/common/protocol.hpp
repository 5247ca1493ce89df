#pragma once
// The protocol toolkit of every chapter's experiments: reservoir specs from a config table,
// the number of reservoirs, the 30-reservoir loop (TBB, thread-count independent), seeds of
// the data streams, statistics and result rows.
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rcnav/engine/grid_search.hpp"
#include "rcnav/engine/reservoir_spec.hpp"
#include "rcnav/experiments/experiment.hpp"

namespace rcnav::experiments {

// Builds a ReservoirSpec from the config table `table` (e.g. "reservoir"): every key of the
// table is a ReservoirSpec field name (engine::set_field); then validates. Unknown fields
// throw InvalidArgument naming "<table>.<field>".
// Keys in `ignore` belong to the experiment (e.g. ch3.recna's list of `sizes`) and are skipped.
engine::ReservoirSpec reservoir_from_config(const Config& config, std::string_view table = "reservoir",
                                            std::initializer_list<std::string_view> ignore = {});

// Number of random reservoirs: context.reservoirs if > 0, else "protocol.reservoirs".
int reservoir_count(const RunContext& context);

// Mean and spread over reservoirs/runs: the engine's Statistic (sample std, NaN when n < 2;
// NaN entries, e.g. a TP rate of an event absent from a test fold, are skipped).
using engine::Statistic;
using engine::make_statistic;

// A result row with the thesis reference value read from the config when the key exists.
ResultRow make_row(const std::string& experiment, const std::string& metric, const std::string& unit,
                   const Statistic& stat, const Config& config, std::string_view thesis_key,
                   std::string_view thesis_std_key = "");
// Adds a note to the row when it differs notably from the thesis.
void note_if_notable(ResultRow& row, const std::string& why);

// engine::for_each_reservoir (TBB, a SerialKernelScope in each task) that advances the
// progress by one per finished reservoir. Results must be written into
// per-r slots by the body, so the outcome does not depend on the schedule.
void for_each_reservoir(int count, Progress* progress, const std::function<void(int)>& body);

// Seed of one of a run's data streams (recordings, test recordings, broken-sensor draws):
// derive_seed(context.seed, {hash_name(context.id), path...}). The runner has already hashed
// the ID into context.seed; the second hash is kept so that every recorded dataset stays the
// one earlier versions recorded (and the tables stay comparable).
enum DataStream : std::uint64_t {
  kRecording = 1,        // the (training) recording
  kSecondRecording = 2,  // a test recording (ch4.kidnap.S6) or a second world (ch7.sfa.S6dyn)
  kFaultDraws = 2,       // ch6.faulttol.S5: which sensors break (it has one recording)
  kSensorNoise = 3,      // added sensor noise (ch7.noise.E3: training and test draws)
};
std::uint64_t data_seed(const RunContext& context, std::initializer_list<std::uint64_t> path);

// Seed of reservoir r of an experiment: derive_seed(context.seed, {r, purpose}).
std::uint64_t reservoir_seed(std::uint64_t base, int r, std::uint64_t purpose = 0);

// "12.3" style formatting for evidence strings.
std::string fixed(double v, int digits = 1);

}  // namespace rcnav::experiments
