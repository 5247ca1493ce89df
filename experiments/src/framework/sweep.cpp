#include "rcnav/experiments/sweep.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for_each.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <fstream>
#include <map>
#include <mutex>
#include <set>

#include "rcnav/kernels/atomic_file.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/threading.hpp"

namespace rcnav::experiments {

GridAxis GridAxis::parse(std::string_view text) {
  const auto eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0 || eq + 1 == text.size())
    throw InvalidArgument(fmt::format("--grid {}: expected key=v1,v2,...", text));
  GridAxis axis;
  axis.key = std::string(text.substr(0, eq));
  std::string current;
  int depth = 0;
  for (char c : text.substr(eq + 1)) {
    if (c == '[') ++depth;
    if (c == ']') --depth;
    if (c == ',' && depth == 0) {
      axis.values.push_back(current);
      current.clear();
    } else {
      current += c;
    }
  }
  axis.values.push_back(current);
  for (const auto& v : axis.values)
    if (v.empty()) throw InvalidArgument(fmt::format("--grid {}: empty value", text));
  return axis;
}

Shard Shard::parse(std::string_view text) {
  Shard s;
  int k = 0, n = 0;
  char slash = 0, extra = 0;
  const std::string t(text);
  if (std::sscanf(t.c_str(), "%d%c%d%c", &k, &slash, &n, &extra) != 3 || slash != '/' || n < 1 || k < 1 || k > n)
    throw InvalidArgument(fmt::format("--shard {}: expected K/N with 1 <= K <= N", text));
  s.index = k;
  s.count = n;
  return s;
}

std::vector<std::vector<std::string>> grid_points(const std::vector<GridAxis>& grid) {
  std::vector<std::vector<std::string>> points{{}};
  for (const auto& axis : grid) {
    std::vector<std::vector<std::string>> next;
    for (const auto& p : points)
      for (const auto& v : axis.values) {
        auto q = p;
        q.push_back(axis.key + "=" + v);
        next.push_back(std::move(q));
      }
    points = std::move(next);
  }
  return points;
}

std::vector<nlohmann::json> read_points(const std::filesystem::path& jsonl) {
  std::vector<nlohmann::json> out;
  std::ifstream in(jsonl);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    auto j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded() || !j.contains("point")) continue;  // a torn last line from a kill
    out.push_back(std::move(j));
  }
  return out;
}

namespace {

nlohmann::json sweep_header(const Experiment& e, const SweepOptions& o) {
  nlohmann::json grid = nlohmann::json::array();
  for (const auto& a : o.grid) grid.push_back({{"key", a.key}, {"values", a.values}});
  return {{"experiment", e.id()}, {"grid", grid}, {"overrides", o.run.overrides},
          {"protocol", to_string(o.run.protocol)}, {"seed", o.run.seed},
          {"reservoirs", o.run.reservoirs}};
}

}  // namespace

std::size_t run_sweep(const Experiment& experiment, const SweepOptions& options) {
  if (options.grid.empty()) throw InvalidArgument("sweep: give at least one --grid key=v1,v2,...");
  const auto points = grid_points(options.grid);
  // Fail early on bad keys or values: build every point's config once.
  for (const auto& p : points) {
    auto overrides = options.run.overrides;
    overrides.insert(overrides.end(), p.begin(), p.end());
    (void)make_config(experiment, options.run.protocol, overrides);
  }

  const auto& dir = options.run.out_dir;
  std::filesystem::create_directories(dir);
  const auto header_path = dir / "sweep.json";
  const auto header = sweep_header(experiment, options);
  if (std::filesystem::exists(header_path)) {
    std::ifstream in(header_path);
    const auto old = nlohmann::json::parse(in, nullptr, false);
    if (old != header)
      throw InvalidArgument(fmt::format("sweep: {} holds a different sweep ({}); use another --out",
                                        dir.string(), header_path.string()));
  } else {
    write_file_atomically(header_path, header.dump(2) + "\n");
  }

  const auto jsonl = dir / "points.jsonl";
  std::set<std::size_t> done;
  for (const auto& j : read_points(jsonl)) done.insert(j.at("point").get<std::size_t>());
  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (options.shard.contains(i) && !done.count(i)) pending.push_back(i);

  const int parallel = options.parallel_points > 0 ? options.parallel_points : thread_count();
  Progress progress(experiment.id() + " sweep", static_cast<std::int64_t>(pending.size()), options.run.quiet);
  std::mutex append_mutex;
  std::atomic<std::size_t> started{0}, finished{0};
  tbb::task_arena arena(std::max(1, parallel));
  arena.execute([&] {
    tbb::parallel_for_each(pending.begin(), pending.end(), [&](std::size_t i) {
      if (options.max_new_points && started.fetch_add(1) >= options.max_new_points) return;
      std::optional<SerialKernelScope> serial;
      if (parallel > 1) serial.emplace();
      RunOptions run = options.run;
      run.overrides.insert(run.overrides.end(), points[i].begin(), points[i].end());
      run.seed = derive_seed(options.run.seed, {static_cast<std::uint64_t>(i)});
      run.out_dir = dir / "points" / std::to_string(i);
      run.quiet = true;
      const RunSummary s = run_experiment(experiment, run);
      nlohmann::json line = to_json(s.result);
      line.erase("details");  // kept in points/<i>/results.json; the log stays small
      line["point"] = i;
      line["overrides"] = points[i];
      line["seed"] = run.seed;
      line["wall_seconds"] = s.wall_seconds;
      {
        std::lock_guard lock(append_mutex);
        append_line_durably(jsonl, line.dump());
      }
      finished.fetch_add(1);
      progress.advance();
    });
  });
  progress.finish();

  auto all = read_points(jsonl);
  write_file_atomically(dir / "table.csv", sweep_table_csv(all));
  return finished.load();
}

std::string sweep_table_csv(const std::vector<nlohmann::json>& input) {
  std::vector<nlohmann::json> points = input;
  std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) {
    return a.at("point").template get<std::size_t>() < b.at("point").template get<std::size_t>();
  });
  std::vector<std::string> keys;
  if (!points.empty())
    for (const auto& o : points.front().at("overrides")) {
      const auto s = o.get<std::string>();
      keys.push_back(s.substr(0, s.find('=')));
    }
  std::string out = "point";
  for (const auto& k : keys) out += "," + k;
  out += "," + csv_header() .substr(csv_header().find(',') + 1) + "\n";
  for (const auto& p : points) {
    std::string prefix = std::to_string(p.at("point").get<std::size_t>());
    for (const auto& o : p.at("overrides")) {
      const auto s = o.get<std::string>();
      std::string v = s.substr(s.find('=') + 1);
      if (v.find(',') != std::string::npos) v = "\"" + v + "\"";
      prefix += "," + v;
    }
    for (const auto& r : p.value("rows", nlohmann::json::array())) {
      const auto line = to_csv_line(row_from_json(r));
      out += prefix + "," + line.substr(line.find(',') + 1) + "\n";
    }
  }
  return out;
}

std::size_t merge_sweeps(const std::vector<std::filesystem::path>& shard_dirs,
                         const std::filesystem::path& out_dir) {
  if (shard_dirs.empty()) throw InvalidArgument("merge: give at least one sweep folder");
  std::map<std::size_t, nlohmann::json> merged;
  std::optional<nlohmann::json> header;
  for (const auto& d : shard_dirs) {
    if (!std::filesystem::exists(d / "points.jsonl"))
      throw InvalidArgument(fmt::format("merge: {} has no points.jsonl", d.string()));
    std::ifstream hin(d / "sweep.json");
    const auto h = nlohmann::json::parse(hin, nullptr, false);
    if (!header) header = h;
    else if (*header != h)
      throw InvalidArgument(fmt::format("merge: {} belongs to a different sweep", d.string()));
    for (auto& p : read_points(d / "points.jsonl")) {
      const auto i = p.at("point").get<std::size_t>();
      auto [it, inserted] = merged.emplace(i, p);
      if (!inserted && it->second.at("rows") != p.at("rows"))
        throw InvalidArgument(fmt::format("merge: point {} differs between shards", i));
    }
  }
  std::filesystem::create_directories(out_dir);
  std::string lines;
  std::vector<nlohmann::json> all;
  for (auto& [i, p] : merged) {
    lines += p.dump() + "\n";
    all.push_back(p);
  }
  if (header) write_file_atomically(out_dir / "sweep.json", header->dump(2) + "\n");
  write_file_atomically(out_dir / "points.jsonl", lines);
  write_file_atomically(out_dir / "table.csv", sweep_table_csv(all));
  return merged.size();
}

}  // namespace rcnav::experiments
