// Chapter 7 e-puck experiments (ch7.sfa.E3, ch7.noise.E3) on short runs of E3 itself with tiny
// reservoirs: the pipeline's pieces agree with each other (the batched harvest with single
// harvests, the features path with the one-call path, the cross-validation's last block with
// the held-out run), the numbers are sane, noise of twice the sensor range hurts, the same seed
// gives the same numbers, and bad configs fail naming the key.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include "ch7/rc_sfa.hpp"
#include "experiment_runs.hpp"
#include "rcnav/experiments/registry.hpp"
#include "rcnav/experiments/runner.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_experiments_ch7_e3 {

using namespace rcnav::experiments;
namespace fs = std::filesystem;
using rcnav::Index;
using rcnav::MatrixXd;
using rcnav::test::row_named;

namespace {

const std::vector<std::string> kTiny = {"data.steps=4000",       "reservoir.size=40",   "reservoir.warmup=100",
                                        "sfa.units=12",          "ica.units=6",         "protocol.reservoirs=2"};

RunSummary run_tiny(const std::string& id, std::vector<std::string> extra = {}, const std::string& tag = "run") {
  auto o = kTiny;
  o.insert(o.end(), extra.begin(), extra.end());
  return rcnav::test::run_with(id, o, rcnav::test::fresh_dir("ch7_e3", id + "_" + tag));
}

MatrixXd random_inputs(Index rows, Index cols, std::uint64_t seed) {
  rcnav::Rng rng(seed);
  MatrixXd u(rows, cols);
  for (Index j = 0; j < cols; ++j)
    for (Index i = 0; i < rows; ++i) u(i, j) = rng.uniform();
  return u;
}

ch7::RcSfaSettings small_settings() {
  ch7::RcSfaSettings s;
  s.reservoir.size = 30;
  s.reservoir.input_scaling = 2.0;
  s.reservoir.leak = 0.1;
  s.reservoir.bias = false;
  s.reservoir.warmup = 20;
  s.sfa.out_dim = 8;
  s.ica.components = 4;
  s.grid.x_min = 0, s.grid.x_max = 10, s.grid.y_min = 0, s.grid.y_max = 10, s.grid.cell_size = 2.5;
  s.train_fraction = 0.8;
  return s;
}

}  // namespace

TEST_CASE("a batch of input sequences gives the features of separate harvests", "[ch7][e3]") {
  const auto s = small_settings();
  const std::vector<MatrixXd> seqs{random_inputs(300, 8, 1), random_inputs(300, 8, 2), random_inputs(200, 8, 3)};
  const auto batch = ch7::rc_sfa_features(s, seqs, 42);
  REQUIRE(batch.size() == 3);
  for (std::size_t k = 0; k < seqs.size(); ++k) {
    const MatrixXd one = ch7::rc_sfa_features(s, seqs[k], 42);
    REQUIRE(batch[k].rows() == seqs[k].rows());
    REQUIRE(batch[k].cols() == 8 + 30);
    REQUIRE(batch[k].leftCols(8) == seqs[k]);  // [u; x]: the inputs first
    REQUIRE((batch[k] - one).cwiseAbs().maxCoeff() <= 1e-12 * (1.0 + one.cwiseAbs().maxCoeff()));
  }
}

TEST_CASE("the features path gives the one-call pipeline's numbers", "[ch7][e3]") {
  const auto s = small_settings();
  const Index T = 1200;
  const MatrixXd u = random_inputs(T, 8, 5);
  MatrixXd pos(T, 2);
  for (Index t = 0; t < T; ++t) pos(t, 0) = 5 + 4 * std::sin(0.01 * t), pos(t, 1) = 5 + 4 * std::cos(0.013 * t);
  const auto a = ch7::run_rc_sfa(s, u, pos, 9);
  std::optional<ch7::RcSfaModels> models;
  const auto b = ch7::run_rc_sfa_on(s, ch7::rc_sfa_features(s, u, 9), pos, 9, {}, &models);
  REQUIRE(a.ica_error == b.ica_error);
  REQUIRE(a.decoded == b.decoded);
  REQUIRE(models.has_value());
  // The kept models reproduce the test decoding from the features.
  const MatrixXd x = ch7::rc_sfa_features(s, u, 9);
  const MatrixXd y = models->ica.transform(models->sfa.transform(x.bottomRows(T - b.test_first_row)));
  REQUIRE(models->decoder.decode(y) == b.decoded);
  REQUIRE_THROWS_AS(ch7::run_rc_sfa_on(s, x.topRows(T - 1), pos, 9), rcnav::InvalidArgument);
}

TEST_CASE("ch7.sfa.E3 runs end to end in E3 with cross-validation over blocks and recordings", "[ch7][e3]") {
  register_builtin_experiments();
  const auto e = find_experiment("ch7.sfa.E3");
  REQUIRE(e != nullptr);
  const auto full = make_config(*e, Protocol::Full, {});
  REQUIRE(full.integer("reservoir.size") == 600);  // Table 7.2, e-puck column
  REQUIRE(full.integer("reservoir.downsample") == 1);
  REQUIRE(full.integer("data.steps") == 192000);
  REQUIRE(full.integer("protocol.reservoirs") == 10);
  REQUIRE(full.integer("protocol.recordings") >= 3);
  REQUIRE(full.string("ica.fun") == "gauss");

  const auto s = run_tiny("ch7.sfa.E3", {"protocol.cv_reservoirs=1", "protocol.cv_folds=3", "protocol.recordings=2"});
  const auto& held = row_named(s, "test position error (ICA units");
  REQUIRE(held.n == 2);
  REQUIRE(held.thesis.value() == Approx(11.0));
  REQUIRE(held.rcnav_mean > 0.0);
  REQUIRE(held.rcnav_mean < std::hypot(120.0, 90.0));  // E3 is 120 x 90 cm
  const auto& cv = row_named(s, "test position error over all 3 blocks and 2 recordings");
  REQUIRE(cv.n == 2);
  REQUIRE(std::isfinite(cv.rcnav_mean));
  // The last block of recording 1 is the held-out tenth: reservoir 1's error there equals the
  // held-out run's, although one comes from a fold of once-harvested features and the other
  // from the one-call pipeline.
  const auto& d = s.result.details();
  REQUIRE(d["cv_per_recording_held_out"][0].get<double>() == Approx(d["ica_error_per_reservoir"][0].get<double>()).epsilon(1e-12));
  REQUIRE(d["cv_blocks"].size() == 2);
  REQUIRE(d["cv_blocks"][0]["block_errors"].size() == 3);
  for (const auto& u : d["cv_blocks"][0]["block_unvisited"]) REQUIRE((u.get<double>() >= 0.0 && u.get<double>() <= 1.0));
  // Pooled over blocks: between the best and the worst block.
  double lo = 1e300, hi = 0;
  for (const auto& b : d["cv_blocks"][0]["block_errors"]) lo = std::min(lo, b.get<double>()), hi = std::max(hi, b.get<double>());
  REQUIRE(d["cv_per_recording_pooled"][0].get<double>() >= lo - 1e-9);
  REQUIRE(d["cv_per_recording_pooled"][0].get<double>() <= hi + 1e-9);
  REQUIRE(d["test_rows"].get<int>() == 400);  // the last tenth of 4,000 steps
  REQUIRE(s.result.claims.size() >= 2);
  REQUIRE(s.result.figures.size() >= 8);
  for (const auto& f : s.result.figures) REQUIRE(fs::file_size(s.out_dir / f.file) > 200);

  // The same seed gives the same numbers.
  const auto again = run_tiny("ch7.sfa.E3", {"protocol.cv_reservoirs=0"}, "again");
  REQUIRE(row_named(again, "test position error (ICA units").rcnav_mean == held.rcnav_mean);
}

TEST_CASE("ch7.noise.E3 scores one trained model per run on noisy copies of the test block", "[ch7][e3]") {
  const auto s = run_tiny("ch7.noise.E3", {"noise.levels=[1e-9, 0.05, 2.0]", "reservoir.warmup=300"});
  REQUIRE(s.result.rows.size() == 4);
  const auto& clean = row_named(s, "test position error, noise-free test");
  const auto& none = row_named(s, "test position error at 1e-07 % sensor noise");
  const auto& huge = row_named(s, "test position error at 200 % sensor noise");
  REQUIRE(none.n == 2);
  REQUIRE(std::isfinite(huge.rcnav_mean));
  // The noisy test block is run from x = 0 after 300 warm-up rows instead of inside the whole
  // recording; with (almost) no noise the leaky reservoir has forgotten its start by then, so
  // the decoded positions are (almost) those of the noise-free test.
  REQUIRE(none.rcnav_mean == Approx(clean.rcnav_mean).epsilon(0.02));
  REQUIRE(huge.rcnav_mean != Approx(clean.rcnav_mean).epsilon(0.001));
  REQUIRE(s.result.claims.size() == 2);
  REQUIRE(s.result.figures.size() == 1);
  REQUIRE(fs::file_size(s.out_dir / s.result.figures.front().file) > 200);
}

TEST_CASE("ch7.leak.E3 and ch7.grid-scaling-sr.E3 score every cell with the same reservoir seeds", "[ch7][e3]") {
  const auto leak = run_tiny("ch7.leak.E3", {"sweep.x_values=[0.05, 1.0]", "protocol.reservoirs=2"});
  REQUIRE(row_named(leak, "test position error at leak = 0.05").n == 2);
  const auto& best = row_named(leak, "best cell's leak");
  REQUIRE(best.thesis.value() == Approx(0.07));
  const double e05 = row_named(leak, "test position error at leak = 0.05").rcnav_mean;
  const double e1 = row_named(leak, "test position error at leak = 1").rcnav_mean;
  REQUIRE(best.rcnav_mean == (e05 <= e1 ? 0.05 : 1.0));  // the best cell is the lowest error
  REQUIRE(leak.result.claims.size() == 2);
  REQUIRE(leak.result.claims[1].passed == (e05 < 0.95 * e1));  // claims.margin = 5 %
  // Run r has the same reservoir seed in every cell: two cells with the same value give the
  // same error.
  const auto twice = run_tiny("ch7.leak.E3", {"sweep.x_values=[0.3, 0.3]", "protocol.reservoirs=1"}, "twice");
  REQUIRE(twice.result.rows[0].rcnav_mean == twice.result.rows[1].rcnav_mean);

  const auto grid = run_tiny("ch7.grid-scaling-sr.E3",
                             {"sweep.x_values=[0.5, 2.5]", "sweep.y_values=[0.9, 1.3]", "protocol.reservoirs=1"});
  REQUIRE(row_named(grid, "test position error at input_scaling = 2.5, spectral_radius = 1.3").n == 1);
  REQUIRE(row_named(grid, "best cell's spectral_radius").thesis.value() == Approx(0.9));
  REQUIRE(grid.result.claims.size() == 4);
  REQUIRE(grid.result.details()["errors_cell_major"].size() == 4);
  REQUIRE(fs::file_size(grid.out_dir / "fig7_13_grid.svg") > 200);
  REQUIRE_THROWS_WITH(run_tiny("ch7.leak.E3", {"sweep.x=\"leek\""}), Catch::Contains("leek"));
}

TEST_CASE("ch7.tau.E3 records one run per tau and checks the randomness claim", "[ch7][e3]") {
  const auto s = run_tiny("ch7.tau.E3", {"protocol.reservoirs=1"});
  REQUIRE(s.result.rows.size() == 3);
  const double e0 = row_named(s, "test position error at tau = 0").rcnav_mean;
  const double e2 = row_named(s, "test position error at tau = 0.02").rcnav_mean;
  const double e3 = row_named(s, "test position error at tau = 0.03").rcnav_mean;
  REQUIRE(s.result.claims.size() == 1);
  REQUIRE(s.result.claims[0].passed == (e0 < e2 && e2 < e3));
  // tau = 0 never switches sides; the others may.
  REQUIRE(s.result.details()["recordings"][0]["side_switches"].get<int>() == 0);
  REQUIRE_THROWS_WITH(run_tiny("ch7.tau.E3", {"sweep.taus=[0.03, 0.02]"}), Catch::Contains("sweep.taus"));
}

TEST_CASE("bad ch7 E3 configs fail naming the key", "[ch7][e3]") {
  REQUIRE_THROWS_WITH(run_tiny("ch7.noise.E3", {"noise.levels=[0.2, 0.1]"}), Catch::Contains("noise.levels"));
  REQUIRE_THROWS_WITH(run_tiny("ch7.noise.E3", {"noise.levels=[0.1, -0.2]"}), Catch::Contains("noise.levels"));
  REQUIRE_THROWS_WITH(run_tiny("ch7.noise.E3", {"reservoir.downsample=2"}), Catch::Contains("reservoir.downsample"));
  REQUIRE_THROWS_WITH(run_tiny("ch7.sfa.E3", {"protocol.recordings=0"}), Catch::Contains("protocol.recordings"));
  REQUIRE_THROWS_WITH(run_tiny("ch7.sfa.E3", {"ica.fun=\"tanh\""}), Catch::Contains("tanh"));
}

}  // namespace rcnav_test_experiments_ch7_e3
