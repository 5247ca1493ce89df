#pragma once
// Parameter sweeps: a Cartesian grid of config overrides, evaluated in parallel (TBB), each
// point with its own seeds derived from (experiment, point), appended to a JSONL file as it
// finishes. A killed sweep resumes without losing or repeating points; --shard K/N runs one of
// N disjoint slices, and merge() combines shard outputs into one table.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rcnav/experiments/runner.hpp"

namespace rcnav::experiments {

struct GridAxis {
  std::string key;                  // config key, e.g. "reservoir.size"
  std::vector<std::string> values;  // TOML values as text
  // Parses "key=v1,v2,..." (brackets keep commas: "key=[1,2],[3,4]"); InvalidArgument if bad.
  static GridAxis parse(std::string_view text);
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
  RunOptions run;                  // protocol, fixed overrides, seed, out_dir
  std::vector<GridAxis> grid;
  Shard shard;
  int parallel_points = 0;         // 0 = as many as threads
  // Stop after this many newly finished points (0 = no limit); used by tests of resume.
  std::size_t max_new_points = 0;
};

// The grid's points in a fixed order (last axis fastest): each a list of "key=value".
std::vector<std::vector<std::string>> grid_points(const std::vector<GridAxis>& grid);

// Runs the sweep; points already in <out_dir>/points.jsonl are skipped. Returns the number of
// points finished by this call. Writes <out_dir>/table.csv (all finished points) at the end.
std::size_t run_sweep(const Experiment& experiment, const SweepOptions& options);

// Reads finished points of a JSONL file (a torn last line is ignored).
std::vector<nlohmann::json> read_points(const std::filesystem::path& jsonl);

// Merges shard folders (each with points.jsonl) into out_dir/points.jsonl and table.csv,
// ordered by point index; duplicate points must agree, else InvalidArgument.
std::size_t merge_sweeps(const std::vector<std::filesystem::path>& shard_dirs,
                         const std::filesystem::path& out_dir);

// CSV of sweep points: point,<grid keys...>,metric,unit,thesis,rcnav_mean,rcnav_std,n,diff
std::string sweep_table_csv(const std::vector<nlohmann::json>& points);

}  // namespace rcnav::experiments
