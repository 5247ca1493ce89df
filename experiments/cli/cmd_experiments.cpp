// The experiment verbs: list, run, sweep, merge, reproduce (docs/cli.md).
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <memory>

#include "experiment_commands.hpp"
#include "rcnav/experiments/registry.hpp"
#include "rcnav/experiments/reproduce.hpp"
#include "rcnav/experiments/runner.hpp"
#include "rcnav/experiments/sweep.hpp"

namespace rcnav::cli {
namespace {

using namespace rcnav::experiments;

struct ProtocolFlags {
  bool quick = false, full = false;
  Protocol protocol() const {
    if (quick && full) throw ArgumentError("--quick/--full", "both", "choose one protocol");
    return full ? Protocol::Full : Protocol::Quick;
  }
};

void add_run_flags(CLI::App* cmd, ExperimentRunOptions& run, ProtocolFlags& p, std::string& out) {
  cmd->add_flag("--quick", p.quick, "quick protocol: fewer reservoirs, shorter data (default)");
  cmd->add_flag("--full", p.full, "the thesis's protocol");
  cmd->add_option("--set", run.overrides, "override a config parameter: key=value (repeatable)");
  cmd->add_option("--reservoirs", run.reservoirs, "number of random reservoirs (0 = from the config)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--seed", run.seed, "base seed of every random stream")->check(non_negative_integer())->capture_default_str();
  cmd->add_option("--out", out, "output folder")->capture_default_str();
  cmd->add_flag("--quiet", run.quiet, "no progress output");
}

}  // namespace

Command add_list(CLI::App& root) {
  auto* cmd = root.add_subcommand("list", "list every thesis experiment ID, what it measures, and its status");
  return {cmd, [] {
            register_builtin_experiments();
            fmt::print("{:<26} {:>3}  {:<11}  {}\n", "experiment", "ch", "status", "measures");
            for (const auto& e : catalogue()) {
              const bool ok = find_experiment(e.id) != nullptr;
              fmt::print("{:<26} {:>3}  {:<11}  {}\n", e.id, e.chapter == 0 ? "A" : std::to_string(e.chapter),
                         ok ? "implemented" : "planned", e.measures);
            }
          }};
}

Command add_run(CLI::App& root) {
  auto* cmd = root.add_subcommand("run", "run one experiment: results.json, table.md, table.csv, figures");
  auto id = std::make_shared<std::string>();
  auto run = std::make_shared<ExperimentRunOptions>();
  auto p = std::make_shared<ProtocolFlags>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("id", *id, "experiment ID (see rcnav list)")->required();
  add_run_flags(cmd, *run, *p, *out);
  return {cmd, [=] {
            register_builtin_experiments();
            const auto e = require_experiment(*id);
            run->protocol = p->protocol();
            run->out_dir = out->empty() ? std::filesystem::path("out") / *id : std::filesystem::path(*out);
            const auto s = run_experiment(*e, *run);
            fmt::print("{} ({} protocol): {:.1f} s, peak {:.0f} MB, results in {}\n\n{}", s.id,
                       to_string(run->protocol), s.wall_seconds, s.peak_rss_mb, s.out_dir.string(),
                       to_markdown_table(s.result.rows));
            for (const auto& c : s.result.claims)
              fmt::print("{} {} ({})\n", c.passed ? "PASS" : "FAIL", c.text, c.evidence);
          }};
}

Command add_sweep(CLI::App& root) {
  auto* cmd = root.add_subcommand("sweep", "run a Cartesian grid of config overrides in parallel (resumable)");
  auto id = std::make_shared<std::string>();
  auto o = std::make_shared<SweepOptions>();
  auto p = std::make_shared<ProtocolFlags>();
  auto out = std::make_shared<std::string>();
  auto grid = std::make_shared<std::vector<std::string>>();
  auto shard = std::make_shared<std::string>("1/1");
  cmd->add_option("id", *id, "experiment ID (see rcnav list)")->required();
  cmd->add_option("--grid", *grid, "key=v1,v2,... (repeatable; the grid is their Cartesian product)")->required();
  cmd->add_option("--shard", *shard, "K/N: run only the K-th of N disjoint slices of the grid")->capture_default_str();
  cmd->add_option("--parallel", o->parallel_points, "points run at once (0 = one per thread)")
      ->check(CLI::NonNegativeNumber);
  add_run_flags(cmd, o->run, *p, *out);
  return {cmd, [=] {
            register_builtin_experiments();
            const auto e = require_experiment(*id);
            o->run.protocol = p->protocol();
            o->shard = Shard::parse(*shard);
            o->grid.clear();
            for (const auto& g : *grid) o->grid.push_back(SweepAxis::parse(g));
            o->run.out_dir = out->empty() ? std::filesystem::path("out") / (*id + "-sweep") : std::filesystem::path(*out);
            const auto n = run_sweep(*e, *o);
            std::size_t finished = 0;
            for (const auto& p : read_points(o->run.out_dir / "points.jsonl")) finished += !point_failed(p);
            fmt::print("{} sweep: {} points finished now, {} in {} (table.csv, points.jsonl)\n", *id, n, finished,
                       o->run.out_dir.string());
          }};
}

Command add_merge(CLI::App& root) {
  auto* cmd = root.add_subcommand("merge", "merge the folders of sweep shards into one table");
  auto dirs = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("folders", *dirs, "sweep folders (each with points.jsonl)")->required();
  cmd->add_option("--out", *out, "output folder")->required();
  auto partial = std::make_shared<bool>(false);
  cmd->add_flag("--partial", *partial, "merge even when points of the grid are missing (they are listed)");
  return {cmd, [=] {
            std::vector<std::filesystem::path> paths(dirs->begin(), dirs->end());
            const auto m = merge_sweeps(paths, *out, *partial);
            if (m.points < m.expected) {
              fmt::print(stderr, "rcnav merge: warning: {} of {} points are missing (--partial)\n",
                         m.expected - m.points, m.expected);
              fmt::print("merged {} of {} points into {} ({} missing)\n", m.points, m.expected, *out,
                         m.expected - m.points);
            } else {
              fmt::print("merged {} points into {}\n", m.points, *out);
            }
          }};
}

Command add_reproduce(CLI::App& root) {
  auto* cmd = root.add_subcommand("reproduce", "run every implemented experiment and write REPORT.md");
  auto o = std::make_shared<ReproduceOptions>();
  auto p = std::make_shared<ProtocolFlags>();
  auto out = std::make_shared<std::string>("out/report");
  auto only = std::make_shared<std::string>();
  cmd->add_option("--only", *only, "comma-separated chapters or IDs, e.g. ch3,ch4.loc.S6");
  add_run_flags(cmd, o->run, *p, *out);
  return {cmd, [=] {
            o->run.protocol = p->protocol();
            o->run.out_dir = *out;
            o->only.clear();
            std::string item;
            for (char c : *only + ",") {
              if (c == ',') {
                if (!item.empty()) o->only.push_back(item);
                item.clear();
              } else {
                item += c;
              }
            }
            const auto runs = reproduce(*o);
            double total = 0;
            for (const auto& r : runs) total += r.wall_seconds;
            fmt::print("reproduce ({} protocol): {} experiments in {:.1f} s; report: {}\n",
                       to_string(o->run.protocol), runs.size(), total, (o->run.out_dir / "REPORT.md").string());
          }};
}

}  // namespace rcnav::cli
