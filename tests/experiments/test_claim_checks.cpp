// The claim checks of issue #16 that used to be unable to fail, each fed a hand-made case where
// it must fail and one where it must pass: the ch3 collision trend over all sizes, the ch6 fault
// tolerance with its working-estimator bar, the ch4 kidnap recovery against the detector's
// ordinary lapses, and the ch7 place selectivity and localisation against chance baselines.
// Also the rank and quantile statistics behind them, against values worked out by hand.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "ch3/recna_claims.hpp"
#include "ch3/tmaze_claims.hpp"
#include "ch3/tmaze_gap.hpp"
#include "ch4/kidnap_recovery.hpp"
#include "ch4/location_claims.hpp"
#include "ch6/faulttol_claim.hpp"
#include "ch7/sfa_claims.hpp"
#include "common/claim_checks.hpp"
#include "rcnav/sims/colour.hpp"
#include "rcnav/sims/recording.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_experiments_claim_checks {

using namespace rcnav;
using namespace rcnav::experiments;

bool states_rule(const Claim& c) { return c.evidence.find("pass:") != std::string::npos; }

TEST_CASE("average ranks share ties and Spearman's rho matches a hand computation", "[claims]") {
  REQUIRE(average_ranks({10, 20, 20, 5}) == std::vector<double>{2, 3.5, 3.5, 1});
  // Means 188 / 476 / 243 / 91 over n_r 100..600: rank differences -1, -2, 0, 3 give
  // rho = 1 - 6 * 14 / (4 * 15) = -0.4.
  REQUIRE(spearman_rho({100, 200, 400, 600}, {188, 476, 243, 91}) == Approx(-0.4));
  REQUIRE(spearman_rho({1, 2, 3}, {3, 2, 1}) == Approx(-1.0));
  REQUIRE(std::isnan(spearman_rho({1, 2, 3}, {4, 4, 4})));
  REQUIRE(std::isnan(spearman_rho({1}, {2})));
}

TEST_CASE("quantile interpolates between order statistics", "[claims]") {
  REQUIRE(quantile({4, 1, 3, 2}, 0.5) == Approx(2.5));
  REQUIRE(quantile({4, 1, 3, 2}, 1.0) == Approx(4.0));
  REQUIRE(quantile({0, 10}, 0.95) == Approx(9.5));
  REQUIRE(std::isnan(quantile({}, 0.5)));
}

TEST_CASE("errors gather at label changes only when most wrong steps lie near one", "[claims]") {
  // Labels 0 0 0 0 1 1 1 1 0 0 0 0: changes at steps 4 and 8; window 1 -> near = steps 3-5, 7-9.
  const std::vector<int> truth{0, 0, 0, 0, 1, 1, 1, 1, 0, 0, 0, 0};
  std::vector<int> at_edges = truth, in_middle = truth;
  at_edges[3] = 1, at_edges[8] = 1;      // a late end and an early start: both near a change
  in_middle[0] = 1, in_middle[11] = 1;   // far from any change
  const auto e = errors_near_changes(truth, at_edges, 1);
  REQUIRE(e.steps == 12);
  REQUIRE(e.wrong == 2);
  REQUIRE(e.wrong_near == 2);
  REQUIRE(e.all_near == 6);
  const auto pass = errors_gather_claim("edges", e, "change", "samples");
  REQUIRE(pass.passed);
  REQUIRE(states_rule(pass));
  const auto fail = errors_gather_claim("middle", errors_near_changes(truth, in_middle, 1), "change", "samples");
  REQUIRE_FALSE(fail.passed);
  REQUIRE(states_rule(fail));
}

TEST_CASE("ch3 collision trend fails when only the extremes agree and passes on a falling trend", "[claims]") {
  const std::vector<Index> sizes{100, 200, 400, 600};
  // rcnav's full-protocol pattern: the largest beats the smallest, the middle sizes are worse.
  const auto up_and_down = ch3::collision_trend_claim(sizes, {{180, 196}, {470, 482}, {240, 246}, {88, 94}});
  REQUIRE_FALSE(up_and_down.passed);
  REQUIRE(states_rule(up_and_down));
  const auto falling = ch3::collision_trend_claim(sizes, {{22, 19}, {12, 10}, {1, 0}, {0, 1}});
  REQUIRE(falling.passed);
  REQUIRE(states_rule(falling));
  REQUIRE_FALSE(ch3::collision_trend_claim({100}, {{5, 3}}).passed);         // one size: no trend
  REQUIRE_FALSE(ch3::collision_trend_claim(sizes, {{0}, {0}, {0}, {0}}).passed);  // no variation
}

TEST_CASE("ch3 noise claim passes only when the target cell drops most", "[claims]") {
  // The thesis's Tables 3.5 / 3.6 (mean of left and right): A-3 rises, B-7 drops 12.5 points.
  const std::vector<ch3::NoiseCell> thesis{{"A-3", 60, 68.5}, {"A-7", 94, 90}, {"B-3", 35, 27}, {"B-7", 81.5, 69}};
  const auto pass = ch3::noise_hurts_most_claim(thesis, 3, 1, 5);
  REQUIRE(pass.passed);
  REQUIRE(states_rule(pass));
  // rcnav-like: B-3 drops more than B-7.
  const std::vector<ch3::NoiseCell> other{{"A-3", 82, 78.7}, {"A-7", 90, 87.7}, {"B-3", 67.3, 61.7}, {"B-7", 84.7, 82.3}};
  REQUIRE_FALSE(ch3::noise_hurts_most_claim(other, 3, 1, 5).passed);
  // No drop at all fails even when it is the "largest".
  REQUIRE_FALSE(ch3::noise_hurts_most_claim({{"A-7", 90, 95}, {"B-7", 80, 80}}, 1, 1, 5).passed);
}

TEST_CASE("ch6 fault tolerance needs a working estimator at k = 0 before comparing curves", "[claims]") {
  const ch6::FaultToleranceRule rule{0.5, 2, 0.5};
  const std::vector<int> ks{0, 2, 4};
  // GRC far below RC at every k, but neither estimates anything with all sensors intact.
  const auto broken = ch6::fault_tolerance_claim(ks, {1.04, 2.0, 3.0}, {1.06, 0.6, 0.6}, rule);
  REQUIRE_FALSE(broken.passed);
  REQUIRE(states_rule(broken));
  const auto working = ch6::fault_tolerance_claim(ks, {0.2, 2.0, 3.0}, {0.25, 0.6, 0.6}, rule);
  REQUIRE(working.passed);
  // A working estimator whose GRC degrades as much as RC still fails.
  REQUIRE_FALSE(ch6::fault_tolerance_claim(ks, {0.2, 2.0, 3.0}, {0.25, 1.5, 0.6}, rule).passed);
  // No k = 0 run: nothing shows the estimator works.
  REQUIRE_FALSE(ch6::fault_tolerance_claim({2, 4}, {2.0, 3.0}, {0.6, 0.6}, rule).passed);
}

TEST_CASE("ch4 ordinary recovery steps start at error runs outside the kidnap episodes", "[claims]") {
  // truth all 1; pred wrong at steps 2-3 and 10-13 (the kidnap at 9 ends at its recovery, 14).
  std::vector<int> truth(20, 1), pred(20, 1);
  pred[2] = pred[3] = 0;
  for (int t = 10; t < 14; ++t) pred[static_cast<std::size_t>(t)] = 0;
  const auto ordinary = ch4::ordinary_recovery_steps(truth, pred, {9}, {14}, 2);
  // One ordinary error run, from step 2: correct from step 4 on, 2 steps after its start.
  REQUIRE(ordinary == std::vector<double>{2});
}

TEST_CASE("ch4 kidnap recovery fails when it takes longer than the detector's ordinary lapses", "[claims]") {
  const std::vector<double> ordinary{10, 12, 15, 20, 25, 30, 40, 50, 60, 80};
  const auto slow = ch4::kidnap_recovery_claim({30, 900}, ordinary, 50);
  REQUIRE_FALSE(slow.passed);
  REQUIRE(states_rule(slow));
  REQUIRE(ch4::kidnap_recovery_claim({30, 45}, ordinary, 50).passed);
  REQUIRE_FALSE(ch4::kidnap_recovery_claim({30, -1}, ordinary, 50).passed);   // one never recovers
  REQUIRE_FALSE(ch4::kidnap_recovery_claim({30}, {10, 12}, 50).passed);       // too few ordinary runs
}

TEST_CASE("ch4 moving obstacles claim passes only when the moving world scores lower", "[claims]") {
  const auto easier = ch4::moving_obstacles_claim("S6mov", 57.1, "S6", 55.4, "held-out block");
  REQUIRE_FALSE(easier.passed);
  REQUIRE(states_rule(easier));
  REQUIRE(ch4::moving_obstacles_claim("S6mov", 76.0, "S6", 86.0, "held-out block").passed);
  REQUIRE_FALSE(ch4::moving_obstacles_claim("S6mov", NAN, "S6", 86.0, "held-out block").passed);
}

TEST_CASE("ch7 spatial sparsity: one active cell scores 1 over the cells and a flat unit 1", "[claims]") {
  // Four cells, one row each. Unit 0 active in cell 2 only; unit 1 the same in every cell; unit 2
  // a sign-flipped place cell (its larger pole negative); unit 3 a graded ramp.
  MatrixXd a(4, 4);
  a << 0, 1, 0, 0,  //
      0, 1, 0, 1,   //
      3, 1, -3, 2,  //
      0, 1, 0, 3;
  const auto s = ch7::spatial_sparsity(a, {0, 1, 2, 3}, 4);
  REQUIRE(s(0) == Approx(0.25));
  REQUIRE(s(1) == Approx(1.0));
  REQUIRE(s(2) == Approx(0.25));
  // Ramp r = 0, 1/3, 2/3, 1: (mean r)^2 / mean r^2 = 0.25 / (14 / 36) = 9 / 14.
  REQUIRE(s(3) == Approx(9.0 / 14.0));
}

TEST_CASE("ch7 selectivity claim follows the sparsity of both unit sets", "[claims]") {
  const auto fails = ch7::selectivity_claim("S6", {0.30, 0.32}, {0.20, 0.22});
  REQUIRE_FALSE(fails.passed);
  REQUIRE(states_rule(fails));
  REQUIRE(ch7::selectivity_claim("S6", {0.10, 0.12}, {0.20, 0.22}).passed);
}

TEST_CASE("ch7 localisation must beat every chance baseline of the same run by half", "[claims]") {
  // The old rule (a quarter of a 1000 d.u. diagonal) passed 240 d.u.; a constant guess did 270.
  const auto near_chance = ch7::localisation_claim("S6", 240.0, {478.0, 365.0, 270.0});
  REQUIRE_FALSE(near_chance.passed);
  REQUIRE(states_rule(near_chance));
  REQUIRE(ch7::localisation_claim("S6", 72.0, {478.0, 365.0, 270.0}).passed);
  REQUIRE_FALSE(ch7::localisation_claim("S6", NAN, {478.0, 365.0, 270.0}).passed);
}

// A T-maze recording: colour sensor 1 sees the red sign at steps < sign_until (blue walls
// otherwise), and the commanded turn of step t is turns[t].
sims::Recording tmaze_recording(int sign_until, const std::vector<double>& turns) {
  sims::Recording rec(2, 2);
  const double d[2] = {0.5, 0.5};
  for (int t = 0; t < static_cast<int>(turns.size()); ++t) {
    const double c[2] = {sims::colour_code(sims::Colour::Blue),
                         sims::colour_code(t < sign_until ? sims::Colour::Red : sims::Colour::Blue)};
    sims::Observation obs;
    obs.distance = {d, 2};
    obs.colour = {c, 2};
    obs.step = t;
    const sims::Action a{turns[static_cast<std::size_t>(t)], 1.0};
    rec.append(obs, a, a, sims::Labels{}, sims::StepOutcome{});
  }
  return rec;
}

TEST_CASE("ch3 cue-to-turn gap runs from the last sign sighting to the first turn toward the goal", "[claims]") {
  // Sign last seen at step 2; a small left correction at 4, the left turn starts at 6.
  const auto rec = tmaze_recording(3, {0, 0, 0, 0, 2.0, -6.0, 5.0, 5.0});
  REQUIRE(ch3::cue_to_turn_gap(rec, true, 4.5) == 4);
  REQUIRE(ch3::cue_to_turn_gap(rec, false, 4.5) == 3);  // the -6 deg step turns right
  REQUIRE_FALSE(ch3::cue_to_turn_gap(tmaze_recording(0, {5.0, 5.0}), true, 4.5).has_value());  // never seen
  REQUIRE_FALSE(ch3::cue_to_turn_gap(tmaze_recording(3, {0, 0, 0, 1.0}), true, 4.5).has_value());  // no turn
}

}  // namespace rcnav_test_experiments_claim_checks
