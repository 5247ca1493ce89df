// Chapter 7 SINAR experiments (RC-SFA-ICA): a tiny configuration runs end to end on the ring
// world of tests/support/ring_world.hpp; its numbers are finite and sane (the decoded
// positions beat guessing the arena's centre), the same seed gives the same numbers, and bad
// configs fail with errors naming the field.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include "ch7/rc_sfa.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/experiments/registry.hpp"
#include "rcnav/experiments/runner.hpp"
#include "rcnav/kernels/error.hpp"
#include "experiment_runs.hpp"
#include "ring_world.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_experiments_ch7 {

using namespace rcnav::experiments;
namespace fs = std::filesystem;
using rcnav::test::row_named;

namespace {

fs::path fresh_dir(const std::string& name) { return rcnav::test::fresh_dir("ch7", name); }

std::vector<std::string> tiny(std::vector<std::string> extra) {
  std::vector<std::string> o = {"world.map=\"" + rcnav::test::ring_world_file("ch7").string() + "\"",
                                "robot.speed=2.0",       "data.steps=24000",   "reservoir.size=40",
                                "reservoir.downsample=10", "reservoir.warmup=10", "sfa.units=16",
                                "ica.units=8",           "protocol.reservoirs=2"};
  o.insert(o.end(), extra.begin(), extra.end());
  return o;
}

RunSummary run_tiny(const std::string& id, const std::vector<std::string>& extra, const std::string& dir) {
  return rcnav::test::run_with(id, tiny(extra), fresh_dir(dir));
}

}  // namespace

TEST_CASE("both chapter 7 SINAR experiments are registered with valid configs", "[ch7]") {
  register_builtin_experiments();
  for (const char* id : {"ch7.sfa.S6", "ch7.sfa.S6dyn"}) {
    INFO(id);
    const auto e = find_experiment(id);
    REQUIRE(e != nullptr);
    REQUIRE(e->chapter() == 7);
    const auto full = make_config(*e, Protocol::Full, {});
    REQUIRE(full.integer("protocol.reservoirs") == 15);
    REQUIRE(full.integer("reservoir.size") == 300);     // Table 7.2
    REQUIRE(full.integer("reservoir.downsample") == 50);
    REQUIRE(make_config(*e, Protocol::Quick, {}).integer("protocol.reservoirs") >= 1);
  }
}

TEST_CASE("ch7.sfa.S6 decodes positions from ICA place cells on a tiny configuration", "[ch7]") {
  const auto s = run_tiny("ch7.sfa.S6", {}, "run");
  const auto& ica = row_named(s, "test position error (ICA");
  const auto& sfa = row_named(s, "test position error (SFA");
  REQUIRE(ica.n == 2);
  REQUIRE(ica.thesis.value() == Approx(17.2));
  REQUIRE(std::isfinite(ica.rcnav_mean));
  REQUIRE(std::isfinite(sfa.rcnav_mean));
  // The ring's corridor looks the same all round to distance sensors, so only sanity is
  // checked here (the pipeline's ability to localise is checked on synthetic inputs below).
  REQUIRE(ica.rcnav_mean > 0.0);
  REQUIRE(ica.rcnav_mean < std::hypot(300.0, 200.0));
  const auto& sel = row_named(s, "median place selectivity of ICA");
  REQUIRE(sel.rcnav_mean > 0.0);
  REQUIRE(sel.rcnav_mean <= 1.0);
  REQUIRE(s.result.claims.size() == 2);
  REQUIRE(s.result.figures.size() >= 8);
  for (const auto& f : s.result.figures) REQUIRE(fs::file_size(s.out_dir / f.file) > 200);
  // The last sixth of 24,000 steps, plus the d_t / 2 = 5 rows before it whose nearest
  // reservoir-rate sample is the first test sample.
  REQUIRE(s.result.details()["test_rows"] == 4005);
  // The cross-validated row (first 2 reservoirs, 6 blocks) and, switched off, no such row.
  const auto& cv = row_named(s, "test position error over all 6 blocks");
  REQUIRE(cv.n == 2);
  REQUIRE(std::isfinite(cv.rcnav_mean));
  REQUIRE(cv.rcnav_mean != ica.rcnav_mean);
  const auto off = run_tiny("ch7.sfa.S6", {"protocol.cv_reservoirs=0"}, "nocv");
  for (const auto& r : off.result.rows) REQUIRE(r.metric.find("over all") == std::string::npos);
  // Same seed, same numbers.
  REQUIRE(run_tiny("ch7.sfa.S6", {}, "run2").result.rows[0].rcnav_mean == ica.rcnav_mean);
}

TEST_CASE("ch7.sfa.S6dyn compares the moving-obstacle world with the static one", "[ch7]") {
  const std::string ring = rcnav::test::ring_world_file("ch7").string();
  const auto s = run_tiny("ch7.sfa.S6dyn", {"protocol.reservoirs=1", "compare.map=\"" + ring + "\""}, "dyn");
  REQUIRE(row_named(s, "test position error in the static").n == 1);
  REQUIRE(s.result.claims.size() == 3);
}

TEST_CASE("bad chapter 7 configs fail naming the field", "[ch7]") {
  REQUIRE_THROWS_WITH(run_tiny("ch7.sfa.S6", {"ica.units=32"}, "bad1"), Catch::Contains("ica.units"));
  REQUIRE_THROWS_WITH(run_tiny("ch7.sfa.S6", {"ica.fun=\"cube\""}, "bad2"), Catch::Contains("cube"));
  REQUIRE_THROWS_WITH(run_tiny("ch7.sfa.S6", {"decoder.cell_size=0"}, "bad3"), Catch::Contains("decoder.cell_size"));
}

TEST_CASE("run_rc_sfa rejects positions that do not match the inputs", "[ch7]") {
  rcnav::experiments::ch7::RcSfaSettings s;
  s.grid.x_max = 10.0, s.grid.y_max = 10.0;
  REQUIRE_THROWS_AS(rcnav::experiments::ch7::run_rc_sfa(s, rcnav::MatrixXd::Zero(100, 3), rcnav::MatrixXd::Zero(99, 2), 1),
                    rcnav::InvalidArgument);
}

TEST_CASE("the RC-SFA-ICA pipeline localises from inputs that depend smoothly on position", "[ch7]") {
  // A bounded random walk in [0, 100] x [0, 80] seen through 17 broad Gaussian "sensors" of
  // the position (width 25) with a little noise: position is recoverable from the inputs, so
  // the decoded test positions must be far better than the 40 d.u. of guessing the centre.
  using rcnav::MatrixXd;
  rcnav::Rng rng(11);
  const rcnav::Index T = 30000;
  MatrixXd pos(T, 2), u(T, 17);
  double x = 50, y = 40;
  for (rcnav::Index t = 0; t < T; ++t) {
    x = std::clamp(x + 1.5 * rng.normal(), 0.0, 100.0);
    y = std::clamp(y + 1.5 * rng.normal(), 0.0, 80.0);
    pos(t, 0) = x, pos(t, 1) = y;
    for (int i = 0; i < 17; ++i) {
      const double cx = 100.0 * ((i * 7) % 17) / 16.0, cy = 80.0 * i / 16.0;
      u(t, i) = std::exp(-((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (2 * 625.0)) + 0.01 * rng.normal();
    }
  }
  rcnav::experiments::ch7::RcSfaSettings s;
  s.reservoir.size = 60, s.reservoir.input_scaling = 0.9, s.reservoir.leak = 0.4, s.reservoir.downsample = 5;
  s.reservoir.warmup = 10, s.reservoir.bias = false;
  s.sfa.out_dim = 24;
  s.ica.components = 24;
  s.ica.decorrelation = rcnav::kernels::IcaDecorrelation::deflation;
  s.grid.x_max = 100, s.grid.y_max = 80, s.grid.cell_size = 10;
  const auto o = rcnav::experiments::ch7::run_rc_sfa(s, u, pos, 5);
  INFO("ICA error " << o.ica_error << ", SFA error " << o.sfa_error);
  // 5/6 of 6,000 samples train; each sample stands for the 5 original rows nearest to it, so
  // the test rows start d_t / 2 = 2 rows before step 25,000.
  REQUIRE(o.decoded.rows() == T - 25000 + 2);
  CHECK(o.ica_error < 15.0);
  CHECK(o.sfa_error < 15.0);
  REQUIRE(o.ica_fields.cols() == 24);
  REQUIRE(o.test_first_row == 25000 - 2);

  // Cross-validation folds: the last fold is the default split (same numbers); an inner fold
  // tests its own block and also localises (its training data lie on both sides of it).
  using rcnav::experiments::ch7::TestFold;
  const auto last = rcnav::experiments::ch7::run_rc_sfa(s, u, pos, 5, TestFold{5, 6});
  REQUIRE(last.ica_error == o.ica_error);
  REQUIRE(last.sfa_error == o.sfa_error);
  const auto inner = rcnav::experiments::ch7::run_rc_sfa(s, u, pos, 5, TestFold{2, 6});
  // Block [2000, 3000) of the 6,000 samples: original rows from 2000 * 5 - 2 to 3000 * 5 - 2.
  REQUIRE(inner.test_first_row == 9998);
  REQUIRE(inner.decoded.rows() == 5000);
  CHECK(inner.ica_error < 15.0);
  // The first fold's test block starts inside the warm-up, whose rows are not scored.
  const auto front = rcnav::experiments::ch7::run_rc_sfa(s, u, pos, 5, TestFold{0, 6});
  REQUIRE(front.test_first_row == 10 * 5 - 2);
  REQUIRE_THROWS_AS(rcnav::experiments::ch7::run_rc_sfa(s, u, pos, 5, TestFold{6, 6}), rcnav::InvalidArgument);

  // Share of test rows in cells no training row visited: move the last 5,000 steps to x = 95,
  // where the walk (kept to x <= 60 before) never went; only the 2 test rows before step
  // 25,000 stay in visited cells.
  CHECK(o.test_unvisited < 0.05);
  MatrixXd moved = pos;
  for (rcnav::Index t = 0; t < T; ++t) moved(t, 0) = t >= 25000 ? 95.0 : std::min(pos(t, 0), 60.0);
  const auto away = rcnav::experiments::ch7::run_rc_sfa(s, u, moved, 5);
  CHECK(away.test_unvisited == Approx(5000.0 / 5002.0));
}

}  // namespace rcnav_test_experiments_ch7
