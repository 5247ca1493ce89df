// ch3.recna end to end on a tiny configuration: rows, claims and figures are all there, values
// are finite and in range, and bad settings fail naming the key.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>
#include "rcnav/experiments/registry.hpp"
#include "rcnav/experiments/runner.hpp"
#include "rcnav/kernels/error.hpp"
#include "temp_paths.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_experiments_ch3_recna {

using namespace rcnav::experiments;
namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kTiny = {
    "reservoir.sizes=[12, 24]", "data.steps_per_behaviour=500", "reservoir.warmup=20", "test.steps=600",
    "test.switch_every=200", "test.hold_steps=15", "protocol.runs=2", "figures.size=24", "figures.pca_stride=4",
    "figures.turning_steps=100", "world.generalisation=S1"};

ExperimentResult run_tiny(const fs::path& dir, std::vector<std::string> extra = {}) {
  register_builtin_experiments();
  const Experiment& e = *require_experiment("ch3.recna");
  auto overrides = kTiny;
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  const Config c = make_config(e, Protocol::Full, overrides);
  fs::remove_all(dir);
  fs::create_directories(dir);
  RunContext ctx{c, Protocol::Full, dir, 7, 0, nullptr, "ch3.recna"};
  return e.run(ctx);
}

const ResultRow* find_row(const ExperimentResult& r, const std::string& metric) {
  for (const auto& row : r.rows)
    if (row.metric == metric) return &row;
  return nullptr;
}

}  // namespace

TEST_CASE("ch3.recna runs end to end on a tiny configuration", "[ch3][recna]") {
  const fs::path dir = rcnav::test::unique_temp_path("ch3_recna");
  const auto r = run_tiny(dir);

  // Table 3.3: five rows per size, three generalisation rows per size, four baseline rows, two
  // teacher-reference rows (one world: the tiny run "generalises" to S1 itself).
  REQUIRE(r.rows.size() == 2 * 5 + 2 * 3 + 4 + 2);
  for (int n : {12, 24}) {
    const auto* nmse = find_row(r, "training NMSE (n_r=" + std::to_string(n) + ")");
    REQUIRE(nmse != nullptr);
    REQUIRE(nmse->n == 2);
    REQUIRE(std::isfinite(nmse->rcnav_mean));
    REQUIRE(nmse->rcnav_mean >= 0.0);
    REQUIRE(nmse->rcnav_mean < 1.5);
    const auto* correct = find_row(r, "correct behaviour (n_r=" + std::to_string(n) + ")");
    REQUIRE(correct != nullptr);
    REQUIRE(correct->rcnav_mean >= 0.0);
    REQUIRE(correct->rcnav_mean <= 100.0);
    const auto* col = find_row(r, "collisions (n_r=" + std::to_string(n) + ")");
    REQUIRE(col != nullptr);
    REQUIRE(col->rcnav_mean >= 0.0);
    REQUIRE(col->rcnav_mean <= 600.0);
  }
  // Sizes not in the thesis table have no reference value; the thesis's rows keep theirs.
  REQUIRE_FALSE(find_row(r, "training NMSE (n_r=12)")->thesis.has_value());
  REQUIRE(find_row(r, "memoryless baseline: collisions") != nullptr);
  REQUIRE(find_row(r, "S1 correct behaviour (n_r=24)") != nullptr);
  const auto* teachers = find_row(r, "teachers (reference): S1 correct behaviour");  // same criterion
  REQUIRE(teachers != nullptr);
  REQUIRE(teachers->n == 2);
  REQUIRE(teachers->rcnav_mean >= 0.0);
  REQUIRE(teachers->rcnav_mean <= 100.0);
  REQUIRE(r.details()["teacher_reference"]["S1"].size() == 2);

  // Claims: collisions, baseline, generalisation, sub-spaces, smoothness.
  REQUIRE(r.claims.size() >= 4);
  for (const auto& claim : r.claims) REQUIRE_FALSE(claim.evidence.empty());

  // Figures exist on disk and are SVG.
  REQUIRE(r.figures.size() >= 8);
  for (const auto& f : r.figures) {
    REQUIRE(fs::exists(dir / f.file));
    REQUIRE(fs::file_size(dir / f.file) > 100);
  }
  // Per-run details, with three judged periods per run (switches at 200 and 400 -> 2 periods).
  REQUIRE(r.details()["runs"].size() == 4);
  REQUIRE(r.details()["runs"][0]["S1"]["periods"].size() == 2);
}

TEST_CASE("ch3.recna gives the same numbers for the same seed", "[ch3][recna]") {
  const fs::path dir = rcnav::test::unique_temp_path("ch3_recna_repeat");
  const std::vector<std::string> small = {"reservoir.sizes=[12]", "figures.size=12", "protocol.runs=1",
                                          "protocol.baseline=false", "world.generalisation=\"\""};
  const auto a = run_tiny(dir, small);
  const auto b = run_tiny(dir, small);
  REQUIRE(a.rows.size() == 5 + 2);  // Table 3.3 rows + teacher reference
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    if (a.rows[i].unit == "s") continue;  // wall time
    REQUIRE(a.rows[i].rcnav_mean == b.rows[i].rcnav_mean);
  }
}

TEST_CASE("ch3.recna rejects bad settings with the key in the message", "[ch3][recna]") {
  register_builtin_experiments();
  const Experiment& e = *require_experiment("ch3.recna");
  const auto fails = [&](const std::string& set, const std::string& key) {
    const Config c = make_config(e, Protocol::Full, {set});
    RunContext ctx{c, Protocol::Full, "", 1, 0, nullptr, "ch3.recna"};
    REQUIRE_THROWS_WITH(e.run(ctx), Catch::Contains(key));
  };
  fails("figures.size=123", "figures.size");
  fails("test.hold_steps=6000", "test.hold_steps");
  fails("reservoir.sizes=[]", "reservoir.sizes");
  fails("robot.distance_noise=-1", "robot.distance_noise");
  fails("world.train=nowhere", "nowhere");
  REQUIRE_THROWS_AS(make_config(e, Protocol::Full, {"reservoir.sise=3"}), rcnav::InvalidArgument);
}

}  // namespace rcnav_test_experiments_ch3_recna
