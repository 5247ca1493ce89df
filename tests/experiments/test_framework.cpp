// The experiment framework: configs and overrides, result files, sweeps (resume, shards, merge).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>
#include "common/protocol.hpp"
#include "rcnav/experiments/config.hpp"
#include "rcnav/experiments/progress.hpp"
#include "rcnav/experiments/registry.hpp"
#include "rcnav/experiments/reproduce.hpp"
#include "rcnav/experiments/runner.hpp"
#include "rcnav/experiments/sweep.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/threading.hpp"
#include "temp_paths.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_experiments_framework {

using namespace rcnav::experiments;
namespace fs = std::filesystem;

namespace {

// A toy experiment: the "metric" is a seeded random draw scaled by config values, so every
// number is a function of (config, seed) alone.
class ToyExperiment : public Experiment {
 public:
  std::string id() const override { return "test.toy"; }
  int chapter() const override { return 9; }
  std::string measures() const override { return "a seeded toy number"; }
  std::string default_config() const override {
    return R"(
[model]
scale = 2.0
size = 10
name = "plain"
[protocol]
reservoirs = 4
[thesis]
value = 1.0
[report]
calibration = "the toy world was tuned on toy data"
[quick]
protocol.reservoirs = 2
)";
  }
  ExperimentResult run(const RunContext& c) const override {
    const int n = c.reservoirs > 0 ? c.reservoirs : static_cast<int>(c.config.integer("protocol.reservoirs"));
    double s = 0, s2 = 0;
    for (int r = 0; r < n; ++r) {
      rcnav::Rng rng(rcnav::derive_seed(c.seed, {static_cast<std::uint64_t>(r)}));
      const double v = c.config.number("model.scale") * rng.uniform() + static_cast<double>(c.config.integer("model.size"));
      s += v, s2 += v * v;
    }
    ExperimentResult out;
    ResultRow row;
    row.metric = "toy value";
    row.unit = "u";
    row.thesis = c.config.number("thesis.value");
    row.rcnav_mean = s / n;
    row.rcnav_std = std::sqrt(std::max(0.0, s2 / n - row.rcnav_mean * row.rcnav_mean));
    row.n = n;
    out.rows.push_back(row);
    out.claims.push_back({"value exceeds size", row.rcnav_mean > c.config.integer("model.size"), ""});
    return out;
  }
};

fs::path fresh_dir(const std::string& name) { return rcnav::test::unique_temp_path("framework_" + name); }

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("config overrides change known keys and reject unknown ones", "[config]") {
  ToyExperiment toy;
  auto c = make_config(toy, Protocol::Full, {"model.scale=3.5", "model.size=7", "model.name=fancy"});
  REQUIRE(c.number("model.scale") == 3.5);
  REQUIRE(c.integer("model.size") == 7);
  REQUIRE(c.string("model.name") == "fancy");
  REQUIRE(c.integer("protocol.reservoirs") == 4);
  // An integer may stand for a float; the stored value is then a float.
  auto c2 = make_config(toy, Protocol::Full, {"model.scale=3"});
  REQUIRE(c2.number("model.scale") == 3.0);

  REQUIRE_THROWS_WITH(make_config(toy, Protocol::Full, {"model.sise=3"}),
                      Catch::Contains("unknown parameter 'model.sise'"));
  REQUIRE_THROWS_WITH(make_config(toy, Protocol::Full, {"model.size=abc"}),
                      Catch::Contains("model.size=abc") && Catch::Contains("integer"));
  REQUIRE_THROWS_AS(make_config(toy, Protocol::Full, {"noequals"}), rcnav::InvalidArgument);
  REQUIRE_THROWS_WITH(c.number_in("model.scale", 0.0, 1.0), Catch::Contains("outside [0, 1]"));
}

TEST_CASE("the quick protocol applies the quick table", "[config]") {
  ToyExperiment toy;
  REQUIRE(make_config(toy, Protocol::Quick, {}).integer("protocol.reservoirs") == 2);
  REQUIRE(make_config(toy, Protocol::Full, {}).integer("protocol.reservoirs") == 4);
  // Command-line overrides win over the protocol.
  REQUIRE(make_config(toy, Protocol::Quick, {"protocol.reservoirs=9"}).integer("protocol.reservoirs") == 9);
}

TEST_CASE("a malformed config names the file and line", "[config]") {
  REQUIRE_THROWS_WITH(Config::parse("a = 1\nb = = 2\n", "bad.toml"), Catch::StartsWith("bad.toml:2:"));
}

TEST_CASE("a row differs when it is outside the thesis's tolerance, whatever rcnav's spread", "[result]") {
  const auto row = [](double thesis, std::optional<double> thesis_std, double mean, double sd, int n,
                      const char* unit) {
    ResultRow r;
    r.thesis = thesis;
    r.thesis_std = thesis_std;
    r.rcnav_mean = mean;
    r.rcnav_std = sd;
    r.n = n;
    r.unit = unit;
    return r;
  };
  // Thesis 0.025 +- 0.02 against 4.4 +- 6.4: differs over 30 reservoirs and over 2 (the old
  // rule let 2 standard errors of a 2-reservoir mean hide ch4.pose.S4's 6.7 vs 0.025).
  REQUIRE(row(0.025, 0.02, 4.4, 6.4, 30, "NMSE").differs_notably());
  REQUIRE(row(0.025, 0.02, 6.7, 9.0, 2, "NMSE").differs_notably());
  CHECK(*row(0.025, 0.02, 6.7, 9.0, 2, "NMSE").tolerance() == Approx(0.04));
  // Within 2 thesis std, and just outside.
  REQUIRE_FALSE(row(90.7, 0.1, 90.85, 0.05, 30, "%").differs_notably());
  REQUIRE(row(90.7, 0.1, 91.0, 0.05, 30, "%").differs_notably());
  // Percentages without a thesis spread: 5 points.
  REQUIRE_FALSE(row(94.7, std::nullopt, 96.8, 0.4, 30, "%").differs_notably());
  REQUIRE(row(95.6, std::nullopt, 71.8, 10.1, 2, "%").differs_notably());
  CHECK(*row(95.6, std::nullopt, 71.8, 10.1, 2, "%").tolerance() == 5.0);
  // Neither: 20 % of the thesis's value (errors, counts).
  REQUIRE_FALSE(row(12.0, std::nullopt, 10.0, NAN, 1, "captures").differs_notably());
  REQUIRE(row(12.0, std::nullopt, 9.5, NAN, 1, "captures").differs_notably());
  REQUIRE(row(2.0, std::nullopt, 1.0, NAN, 1, "locations").differs_notably());
  // No thesis value: never, and no tolerance.
  ResultRow none;
  none.rcnav_mean = 5;
  REQUIRE_FALSE(none.differs_notably());
  REQUIRE_FALSE(none.tolerance().has_value());
}

TEST_CASE("rcnav's 95 % interval uses Student's t with n - 1 degrees of freedom", "[result]") {
  // Tabulated quantiles (any statistics table) and the normal limit.
  CHECK(student_t_975(1) == Approx(12.706).epsilon(1e-4));
  CHECK(student_t_975(4) == Approx(2.776).epsilon(1e-3));
  CHECK(student_t_975(29) == Approx(2.045).epsilon(1e-3));
  // Beyond the table: t(40) = 2.0211, t(60) = 2.0003, t(120) = 1.9799, and it falls towards z.
  CHECK(student_t_975(40) == Approx(2.0211).margin(2e-4));
  CHECK(student_t_975(60) == Approx(2.0003).margin(2e-4));
  CHECK(student_t_975(120) == Approx(1.9799).margin(2e-4));
  CHECK(student_t_975(31) < student_t_975(30));
  CHECK(student_t_975(100000) == Approx(1.95996).margin(1e-4));
  REQUIRE_THROWS_AS(student_t_975(0), rcnav::InvalidArgument);

  ResultRow r;
  r.rcnav_mean = 10.0;
  r.rcnav_std = 2.0;
  r.n = 5;  // half width t(4) * 2 / sqrt(5) = 2.4830
  const auto ci = r.confidence_interval();
  REQUIRE(ci.has_value());
  CHECK(ci->first == Approx(10.0 - 2.7764 * 2.0 / std::sqrt(5.0)).epsilon(1e-6));
  CHECK(ci->second == Approx(10.0 + 2.7764 * 2.0 / std::sqrt(5.0)).epsilon(1e-6));
  r.n = 1;
  CHECK_FALSE(r.confidence_interval().has_value());
  r.n = 5;
  r.rcnav_std = NAN;
  CHECK_FALSE(r.confidence_interval().has_value());
}

TEST_CASE("run_experiment writes results.json, table.csv and table.md", "[runner]") {
  ToyExperiment toy;
  ExperimentRunOptions o;
  o.protocol = Protocol::Full;
  o.out_dir = fresh_dir("run");
  o.quiet = true;
  const auto s = run_experiment(toy, o);
  REQUIRE(s.result.rows.size() == 1);
  REQUIRE(s.result.rows[0].n == 4);
  REQUIRE(fs::exists(o.out_dir / "results.json"));
  const auto csv = slurp(o.out_dir / "table.csv");
  REQUIRE(csv.rfind(csv_header() + "\n", 0) == 0);
  REQUIRE(csv.find("test.toy,toy value,u,1,") != std::string::npos);
  const auto md = slurp(o.out_dir / "table.md");
  REQUIRE(md.find("PASS") != std::string::npos);
  // The config's calibration text stands above the table; without one there is no line.
  REQUIRE(s.calibration == "the toy world was tuned on toy data");
  REQUIRE(md.find("own data:* the toy world was tuned on toy data") != std::string::npos);
  REQUIRE(calibration_note("").empty());
  // The row differs (any toy mean in [10, 12] is far outside 20 % of the thesis's 1): the CSV
  // says so in its last column, after the 95 % interval of the 4 reservoirs.
  REQUIRE(csv.find(",yes\n") != std::string::npos);
  REQUIRE(s.result.rows[0].confidence_interval().has_value());
  // The mean lies in [size, size + scale] and differs from the thesis value 1 by mean - 1.
  const auto& row = s.result.rows[0];
  REQUIRE(row.rcnav_mean >= 10.0);
  REQUIRE(row.rcnav_mean <= 12.0);
  REQUIRE(row.diff().value() == Approx(row.rcnav_mean - 1.0));
  REQUIRE(row.differs_notably());
  // A quick run's differing row blames the quick protocol, not the map.
  ExperimentRunOptions q = o;
  q.protocol = Protocol::Quick;
  q.out_dir = fresh_dir("run_quick");
  const auto quick = run_experiment(toy, q);
  REQUIRE(quick.result.rows[0].differs_notably());
  CHECK(quick.result.rows[0].note == kQuickProtocolNote);
  CHECK(slurp(q.out_dir / "table.md").find("compare with --full") != std::string::npos);
  // Same seed, same numbers; another seed, other numbers.
  REQUIRE(run_experiment(toy, o).result.rows[0].rcnav_mean == row.rcnav_mean);
  o.seed += 1;
  REQUIRE(run_experiment(toy, o).result.rows[0].rcnav_mean != row.rcnav_mean);
}

TEST_CASE("grid points are the Cartesian product, last axis fastest", "[sweep]") {
  auto g = std::vector<SweepAxis>{SweepAxis::parse("a=1,2"), SweepAxis::parse("b=[1,2],[3]")};
  REQUIRE(g[1].values == std::vector<std::string>{"[1,2]", "[3]"});
  const auto p = grid_points(g);
  REQUIRE(p.size() == 4);
  REQUIRE(p[1] == std::vector<std::string>{"a=1", "b=[3]"});
  REQUIRE_THROWS_AS(SweepAxis::parse("a="), rcnav::InvalidArgument);
  REQUIRE_THROWS_AS(Shard::parse("3/2"), rcnav::InvalidArgument);
  REQUIRE_THROWS_AS(Shard::parse("1/0"), rcnav::InvalidArgument);
}

TEST_CASE("a sweep resumed after an interruption equals an uninterrupted one", "[sweep]") {
  ToyExperiment toy;
  SweepOptions o;
  o.run.protocol = Protocol::Full;
  o.run.quiet = true;
  o.grid = {SweepAxis::parse("model.scale=1,2,3"), SweepAxis::parse("model.size=5,6")};

  o.run.out_dir = fresh_dir("sweep_full");
  REQUIRE(run_sweep(toy, o) == 6);
  const auto full = slurp(o.run.out_dir / "table.csv");
  REQUIRE(std::count(full.begin(), full.end(), '\n') == 7);

  // "Kill" after 2 points (and leave a torn line, as a kill mid-write would), then resume.
  o.run.out_dir = fresh_dir("sweep_resume");
  o.max_new_points = 2;
  REQUIRE(run_sweep(toy, o) == 2);
  { std::ofstream torn(o.run.out_dir / "points.jsonl", std::ios::app); torn << "{\"point\": 5, \"ro"; }
  o.max_new_points = 0;
  REQUIRE(run_sweep(toy, o) == 4);  // only the missing points run
  REQUIRE(slurp(o.run.out_dir / "table.csv") == full);
  REQUIRE(run_sweep(toy, o) == 0);  // nothing left

  // A different sweep in the same folder is refused.
  auto other = o;
  other.grid = {SweepAxis::parse("model.scale=9")};
  REQUIRE_THROWS_WITH(run_sweep(toy, other), Catch::Contains("different sweep"));
}

TEST_CASE("shards are disjoint, cover the grid, and merge into the full table", "[sweep]") {
  ToyExperiment toy;
  SweepOptions o;
  o.run.protocol = Protocol::Full;
  o.run.quiet = true;
  o.grid = {SweepAxis::parse("model.scale=1,2,3"), SweepAxis::parse("model.size=5,6,7")};
  o.run.out_dir = fresh_dir("shard_full");
  run_sweep(toy, o);
  const auto full = slurp(o.run.out_dir / "table.csv");

  std::vector<fs::path> dirs;
  std::size_t total = 0;
  for (int k = 1; k <= 3; ++k) {
    o.shard = Shard::parse(std::to_string(k) + "/3");
    o.run.out_dir = fresh_dir("shard_" + std::to_string(k));
    total += run_sweep(toy, o);
    dirs.push_back(o.run.out_dir);
  }
  REQUIRE(total == 9);
  const auto merged = fresh_dir("shard_merged");
  REQUIRE(merge_sweeps(dirs, merged) == 9);
  REQUIRE(slurp(merged / "table.csv") == full);
}

TEST_CASE("sweep results do not depend on the thread count", "[sweep]") {
  ToyExperiment toy;
  SweepOptions o;
  o.run.protocol = Protocol::Full;
  o.run.quiet = true;
  o.grid = {SweepAxis::parse("model.scale=1,2,3,4")};
  rcnav::set_thread_count(1);
  o.run.out_dir = fresh_dir("threads1");
  run_sweep(toy, o);
  const auto one = slurp(o.run.out_dir / "table.csv");
  rcnav::set_thread_count(2);
  o.run.out_dir = fresh_dir("threads2");
  run_sweep(toy, o);
  REQUIRE(slurp(o.run.out_dir / "table.csv") == one);
}

TEST_CASE("progress counts stages of work without running past its total", "[progress]") {
  rcnav::experiments::Progress p("test", 3, /*quiet=*/true);
  p.advance(3);
  REQUIRE(p.done() == 3);
  REQUIRE(p.total() == 3);
  p.add_stage(2);  // a second stage after the first finished
  REQUIRE(p.total() == 5);
  p.advance(2);
  REQUIRE(p.done() == p.total());

  // Two reservoir loops on one progress (as ch7.sfa.S6dyn and its static comparison run).
  rcnav::experiments::Progress q("test", 0, /*quiet=*/true);
  int calls = 0;
  for_each_reservoir(4, &q, [&](int) {});
  REQUIRE(q.total() == 4);
  for_each_reservoir(4, &q, [&](int) {});
  REQUIRE(q.done() == 8);
  REQUIRE(q.total() == 8);
  for_each_reservoir(0, nullptr, [&](int) { ++calls; });
  REQUIRE(calls == 0);
}

TEST_CASE("unknown experiment IDs fail with a suggestion", "[registry]") {
  register_builtin_experiments();
  REQUIRE_THROWS_WITH(require_experiment("ch3.recan"), Catch::Contains("did you mean 'ch3.recna'"));
  REQUIRE_THROWS_WITH(require_experiment("nonsense.id.xyz"), Catch::Contains("unknown experiment ID"));
  REQUIRE(catalogue().size() >= 39);
}

TEST_CASE("the report lists every run with its rows and claim verdicts", "[reproduce]") {
  ToyExperiment toy;
  ExperimentRunOptions o;
  o.out_dir = fresh_dir("report");
  o.quiet = true;
  const auto s = run_experiment(toy, o);
  const auto md = report_markdown({s}, Protocol::Quick, 1.0);
  REQUIRE(md.find("protocol **quick**") != std::string::npos);
  REQUIRE(md.find("## test.toy") != std::string::npos);
  REQUIRE(md.find("| value exceeds size | PASS |") != std::string::npos);
}

TEST_CASE("claims across experiments: S5 pose harder than S4 where both ran", "[reproduce]") {
  const auto summary = [](const char* id, double mean) {
    RunSummary r;
    r.id = id;
    ResultRow row;
    row.experiment = id;
    row.metric = "test NMSE (mean of x, y, heading)";
    row.rcnav_mean = mean;
    row.n = 2;
    r.result.rows.push_back(row);
    return r;
  };
  const auto passed = cross_experiment_claims({summary("ch4.pose.S4", 0.1), summary("ch4.pose.S5", 0.5)});
  REQUIRE(passed.size() == 1);
  CHECK(passed[0].passed);
  CHECK(passed[0].evidence.find("rule:") != std::string::npos);
  const auto failed = cross_experiment_claims({summary("ch4.pose.S4", 0.9), summary("ch4.pose.S5", 0.5)});
  REQUIRE(failed.size() == 1);
  CHECK_FALSE(failed[0].passed);
  // Only one of the two ran: no claim, and no section in the report.
  CHECK(cross_experiment_claims({summary("ch4.pose.S5", 0.5)}).empty());
  CHECK(report_markdown({summary("ch4.pose.S5", 0.5)}, Protocol::Quick, 1.0).find("Claims across") == std::string::npos);
  CHECK(report_markdown({summary("ch4.pose.S4", 0.9), summary("ch4.pose.S5", 0.5)}, Protocol::Quick, 1.0)
            .find("| S5 pose estimation is harder than S4 (ch4.pose.S5 vs ch4.pose.S4) | FAIL |") != std::string::npos);
}

}  // namespace rcnav_test_experiments_framework
