#include "rcnav/experiments/sweep.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <fmt/ranges.h>
#include <tbb/parallel_for_each.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <algorithm>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <map>
#include <mutex>
#include <set>

#include "rcnav/kernels/atomic_file.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/threading.hpp"

namespace rcnav::experiments {

SweepAxis SweepAxis::parse(std::string_view text) {
  const auto eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0 || eq + 1 == text.size())
    throw InvalidArgument(fmt::format("--grid {}: expected key=v1,v2,...", text));
  SweepAxis axis;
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

std::vector<std::vector<std::string>> grid_points(const std::vector<SweepAxis>& grid) {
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

namespace {

// A record of points.jsonl: {"point": i, "overrides": [...], "rows": [...]} for a finished
// point, {"point": i, "overrides": [...], "failed": true, "exit": c, "error": "..."} for a
// failed one. Returns the reason it is not one, or "" when it is.
std::string schema_problem(const nlohmann::json& j) {
  if (!j.is_object()) return "not a JSON object";
  if (!j.contains("point") || !j.at("point").is_number_unsigned()) return "no \"point\" index";
  if (!j.contains("overrides") || !j.at("overrides").is_array()) return "no \"overrides\" list";
  for (const auto& o : j.at("overrides"))
    if (!o.is_string() || o.get<std::string>().find('=') == std::string::npos) return "an override is not \"key=value\"";
  if (j.value("failed", false)) return j.contains("error") && j.at("error").is_string() ? "" : "a failure without \"error\"";
  if (!j.contains("rows") || !j.at("rows").is_array()) return "no \"rows\" list";
  for (const auto& r : j.at("rows")) {
    if (!r.is_object()) return "a row is not an object";
    try {
      (void)row_from_json(r);
    } catch (const std::exception&) {
      return "a row has wrong field types";
    }
  }
  return "";
}

}  // namespace

std::vector<nlohmann::json> read_points(const std::filesystem::path& jsonl) {
  std::vector<nlohmann::json> out;
  std::ifstream in(jsonl, std::ios::binary);
  if (!in && std::filesystem::exists(jsonl)) throw IoError(fmt::format("{}: cannot read the file", jsonl.string()));
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::parse_error& e) {
      // A torn line from a kill is a prefix of a record: its parse fails at the end of input.
      if (line.front() == '{' && e.byte >= line.size()) continue;
      throw InvalidArgument(fmt::format("{}:{}: not a JSON record (syntax error at byte {})", jsonl.string(),
                                        number, e.byte));
    }
    if (const auto problem = schema_problem(j); !problem.empty())
      throw InvalidArgument(fmt::format("{}:{}: not a sweep point record ({})", jsonl.string(), number, problem));
    out.push_back(std::move(j));
  }
  return out;
}

bool point_failed(const nlohmann::json& record) { return record.value("failed", false); }

namespace {

nlohmann::json sweep_header(const Experiment& e, const SweepOptions& o) {
  nlohmann::json grid = nlohmann::json::array();
  for (const auto& a : o.grid) grid.push_back({{"key", a.key}, {"values", a.values}});
  return {{"experiment", e.id()}, {"grid", grid}, {"overrides", o.run.overrides},
          {"protocol", to_string(o.run.protocol)}, {"seed", o.run.seed},
          {"reservoirs", o.run.reservoirs}};
}

}  // namespace

namespace {

struct PointFailure {
  std::size_t point = 0;
  int exit_code = 2;
  std::string message;
};

// One line whatever an exception put in its message.
std::string single_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

}  // namespace

std::size_t run_sweep(const Experiment& experiment, const SweepOptions& options) {
  if (options.grid.empty()) throw InvalidArgument("sweep: give at least one --grid key=v1,v2,...");
  std::set<std::string> keys;
  for (const auto& axis : options.grid)
    if (!keys.insert(axis.key).second)
      throw InvalidArgument(fmt::format("--grid {}: the key is given twice; list all its values in one --grid", axis.key));
  const auto points = grid_points(options.grid);
  // Fail early on bad keys or values: build and check every point's config before any work.
  for (const auto& p : points) {
    auto overrides = options.run.overrides;
    overrides.insert(overrides.end(), p.begin(), p.end());
    try {
      (void)make_config(experiment, options.run.protocol, overrides);
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(fmt::format("--grid {}: {}", fmt::join(p, " "), e.what()));
    }
  }

  const auto& dir = options.run.out_dir;
  OutputFolder folder(dir);  // one writer per sweep folder
  const auto header_path = dir / "sweep.json";
  const auto header = sweep_header(experiment, options);
  if (std::filesystem::exists(header_path)) {
    std::ifstream in(header_path);
    const auto old = nlohmann::json::parse(in, nullptr, false);
    if (old != header)
      throw InvalidArgument(fmt::format("sweep: {} holds a different sweep ({}); use another --out",
                                        dir.string(), header_path.string()));
  }

  const auto jsonl = dir / "points.jsonl";
  std::set<std::size_t> done;
  for (const auto& j : read_points(jsonl))
    if (!point_failed(j)) done.insert(j.at("point").get<std::size_t>());  // failed points are retried
  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (options.shard.contains(i) && !done.count(i)) pending.push_back(i);

  if (!std::filesystem::exists(header_path)) write_file_atomically(header_path, header.dump(2) + "\n");
  folder.keep();
  // Created here, not by the first point: a failing point removes only its own folder.
  std::filesystem::create_directories(dir / "points");

  const int parallel = options.parallel_points > 0 ? options.parallel_points : thread_count();
  Progress progress(experiment.id() + " sweep", static_cast<std::int64_t>(pending.size()), options.run.quiet);
  std::mutex append_mutex;
  std::vector<PointFailure> failures;
  std::atomic<std::size_t> started{0}, finished{0};
  tbb::task_arena arena(std::max(1, parallel));
  arena.execute([&] {
    tbb::parallel_for_each(pending.begin(), pending.end(), [&](std::size_t i) {
      if (options.max_new_points && started.fetch_add(1) >= options.max_new_points) return;
      std::optional<SerialKernelScope> serial;
      if (parallel > 1) serial.emplace();
      ExperimentRunOptions run = options.run;
      run.overrides.insert(run.overrides.end(), points[i].begin(), points[i].end());
      run.seed = derive_seed(options.run.seed, {static_cast<std::uint64_t>(i)});
      run.out_dir = dir / "points" / std::to_string(i);
      run.quiet = true;
      // No exception may leave this body: TBB would cancel the whole loop, and the nested
      // parallel loops of the healthy points still running would stop early without an error
      // and hand their callers results never computed (the segfault of issue 15). A failed
      // point is recorded instead, and the others finish.
      nlohmann::json line;
      std::optional<PointFailure> failure;
      try {
        const RunSummary s = run_experiment(experiment, run);
        line = to_json(s.result);
        line.erase("details");  // kept in points/<i>/results.json; the log stays small
        line["wall_seconds"] = s.wall_seconds;
      } catch (const NumericalError& e) {
        failure = PointFailure{i, 3, single_line(e.what())};
      } catch (const InvalidArgument& e) {
        failure = PointFailure{i, 2, single_line(e.what())};
      } catch (const IoError& e) {
        failure = PointFailure{i, 2, single_line(e.what())};
      } catch (const std::exception& e) {
        failure = PointFailure{i, 1, single_line(e.what())};
      } catch (...) {
        failure = PointFailure{i, 1, "unknown exception"};
      }
      if (failure) line = {{"failed", true}, {"exit", failure->exit_code}, {"error", failure->message}};
      line["point"] = i;
      line["overrides"] = points[i];
      line["seed"] = run.seed;
      {
        std::lock_guard lock(append_mutex);
        try {
          append_line_durably(jsonl, line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
        } catch (const std::exception& e) {
          if (!failure) failure = PointFailure{i, 2, single_line(e.what())};
        }
        if (failure) failures.push_back(*failure);
      }
      if (!failure) finished.fetch_add(1);
      progress.advance();
    });
  });
  progress.finish();

  auto all = read_points(jsonl);
  write_file_atomically(dir / "table.csv", sweep_table_csv(all));
  if (!failures.empty()) {
    // The lowest failed point is reported, whatever order the threads finished in.
    const auto first = *std::min_element(failures.begin(), failures.end(),
                                         [](const auto& a, const auto& b) { return a.point < b.point; });
    const auto message = fmt::format(
        "sweep: {} of {} points failed (recorded in {}; run the sweep again to retry them); point {} ({}): {}",
        failures.size(), pending.size(), jsonl.string(), first.point, fmt::join(points[first.point], " "),
        first.message);
    if (first.exit_code == 3) throw NumericalError(message);
    if (first.exit_code == 1) throw std::runtime_error(message);
    throw InvalidArgument(message);
  }
  return finished.load();
}

std::string sweep_table_csv(const std::vector<nlohmann::json>& input) {
  std::vector<nlohmann::json> points;
  for (const auto& p : input)
    if (!point_failed(p)) points.push_back(p);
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

MergeSummary merge_sweeps(const std::vector<std::filesystem::path>& shard_dirs,
                          const std::filesystem::path& out_dir, bool allow_partial) {
  if (shard_dirs.empty()) throw InvalidArgument("merge: give at least one sweep folder");
  std::map<std::size_t, nlohmann::json> merged;
  std::optional<nlohmann::json> header;
  for (const auto& d : shard_dirs) {
    const auto jsonl = d / "points.jsonl", header_path = d / "sweep.json";
    if (!std::filesystem::is_regular_file(jsonl))
      throw InvalidArgument(fmt::format("merge: {} has no points.jsonl", d.string()));
    if (!std::filesystem::is_regular_file(header_path))
      throw InvalidArgument(fmt::format("merge: {} has no sweep.json", d.string()));
    std::ifstream hin(header_path, std::ios::binary);
    const auto h = nlohmann::json::parse(hin, nullptr, false);
    if (h.is_discarded() || !h.is_object() || !h.contains("grid") || !h.at("grid").is_array())
      throw InvalidArgument(fmt::format("merge: {}: not a sweep header", header_path.string()));
    if (!header) header = h;
    else if (*header != h)
      throw InvalidArgument(fmt::format("merge: {} belongs to a different sweep", d.string()));
    for (auto& p : read_points(jsonl)) {
      if (point_failed(p)) continue;  // counts as missing
      const auto i = p.at("point").get<std::size_t>();
      auto [it, inserted] = merged.emplace(i, p);
      if (!inserted && it->second.at("rows") != p.at("rows"))
        throw InvalidArgument(fmt::format("merge: point {} differs between shards", i));
    }
  }
  // The grid size from the header: every point 0..N-1 must be there (or --partial).
  std::size_t expected = 1;
  for (const auto& axis : header->at("grid")) {
    if (!axis.is_object() || !axis.contains("values") || !axis.at("values").is_array())
      throw InvalidArgument("merge: sweep.json: a grid axis without values");
    expected *= axis.at("values").size();
  }
  std::vector<std::size_t> missing;
  for (std::size_t i = 0; i < expected; ++i)
    if (!merged.count(i)) missing.push_back(i);
  for (const auto& [i, p] : merged)
    if (i >= expected)
      throw InvalidArgument(fmt::format("merge: point {} lies outside the grid of {} points", i, expected));
  if (!missing.empty() && !allow_partial) {
    std::vector<std::size_t> shown(missing.begin(), missing.begin() + std::min<std::size_t>(missing.size(), 8));
    throw InvalidArgument(fmt::format(
        "merge: {} of {} points are missing (points {}{}): a shard not given, unfinished or failed; give --partial to merge what is there",
        missing.size(), expected, fmt::join(shown, ", "), missing.size() > shown.size() ? ", ..." : ""));
  }
  OutputFolder folder(out_dir);
  std::string lines;
  std::vector<nlohmann::json> all;
  for (auto& [i, p] : merged) {
    lines += p.dump() + "\n";
    all.push_back(p);
  }
  write_file_atomically(out_dir / "sweep.json", header->dump(2) + "\n");
  write_file_atomically(out_dir / "points.jsonl", lines);
  write_file_atomically(out_dir / "table.csv", sweep_table_csv(all));
  folder.keep();
  return {merged.size(), expected};
}

}  // namespace rcnav::experiments
