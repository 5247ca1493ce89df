#pragma once
// Parameter sweeps: a Cartesian grid of config overrides, evaluated in parallel (TBB), each
// point with its own seeds derived from (experiment, point), appended to a JSONL file as it
// finishes. A killed sweep resumes without losing or repeating points; --shard K/N runs one of
// N disjoint slices, and merge() combines shard outputs into one table.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "rcnav/experiments/runner.hpp"

namespace rcnav::experiments {

struct SweepAxis {
  std::string key;                  // config key, e.g. "reservoir.size"
  std::vector<std::string> values;  // TOML values as text
  // Parses "key=v1,v2,..." (brackets keep commas: "key=[1,2],[3,4]"); InvalidArgument if bad.
  static SweepAxis parse(std::string_view text);
};

struct Shard {
  int index = 1;  // 1-based
  int count = 1;
  static Shard parse(std::string_view text);  // "K/N"
  bool contains(std::size_t point) const noexcept {
    return static_cast<int>(point % static_cast<std::size_t>(count)) == index - 1;
  }
};

struct SweepOptions {
  ExperimentRunOptions run;                  // protocol, fixed overrides, seed, out_dir
  std::vector<SweepAxis> grid;
  Shard shard;
  int parallel_points = 0;         // 0 = as many as threads
  // Stop after this many newly finished points (0 = no limit); used by tests of resume.
  std::size_t max_new_points = 0;
};

// The grid's points in a fixed order (last axis fastest): each a list of "key=value".
std::vector<std::vector<std::string>> grid_points(const std::vector<SweepAxis>& grid);

// Runs the sweep; points already in <out_dir>/points.jsonl are skipped. Returns the number of
// points finished by this call. Writes <out_dir>/table.csv (all finished points) at the end.
// Every point's config is built and checked first (check_config), so a bad grid value or a
// repeated --grid key fails before any output. The folder is locked (OutputFolder). A point
// that fails at run time does not stop the others: it is recorded in points.jsonl as
// {"point", "overrides", "failed": true, "exit", "error"}, retried by the next run, and the
// call throws at the end (the lowest failed point's error, with its exit code's type).
std::size_t run_sweep(const Experiment& experiment, const SweepOptions& options);

// Reads the records of a JSONL file (a missing file has none). A torn line (a prefix of a
// record, left by a kill mid-write) is skipped; any other line that is not a point record
// (bad JSON, binary bytes, wrong schema) -> InvalidArgument "<file>:<line>: ...".
std::vector<nlohmann::json> read_points(const std::filesystem::path& jsonl);
// True for the record of a point that failed (it has no rows; a resumed sweep retries it).
bool point_failed(const nlohmann::json& record);

struct MergeSummary {
  std::size_t points = 0;    // finished points merged
  std::size_t expected = 0;  // points of the grid (from sweep.json)
  bool operator==(std::size_t n) const noexcept { return points == n; }
};

// Merges shard folders (each with sweep.json and points.jsonl) into out_dir/sweep.json,
// points.jsonl and table.csv, ordered by point index; duplicate points must agree, else
// InvalidArgument. Points of the grid that no shard finished -> InvalidArgument listing them,
// unless allow_partial. out_dir is locked and written only when the merge succeeded.
MergeSummary merge_sweeps(const std::vector<std::filesystem::path>& shard_dirs,
                          const std::filesystem::path& out_dir, bool allow_partial = false);

// CSV of sweep points: point,<grid keys...>,metric,unit,thesis,rcnav_mean,rcnav_std,n,diff
std::string sweep_table_csv(const std::vector<nlohmann::json>& points);

}  // namespace rcnav::experiments
