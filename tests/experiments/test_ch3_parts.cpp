// Pieces of the chapter 3 experiments against hand-computed cases: the correct-behaviour
// criterion, the switch schedule, principal components, linear separability, input layout.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "../../experiments/src/ch3/behaviour_criterion.hpp"
#include "../../experiments/src/ch3/recording_data.hpp"
#include "../../experiments/src/ch3/sensor_inputs.hpp"
#include "common/state_analysis.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_experiments_ch3_parts {

using namespace rcnav;
using namespace rcnav::experiments;
using namespace rcnav::experiments::ch3;

namespace {

// A recording of `T` steps with captures and collisions at the given steps.
sims::Recording make_recording(int T, const std::vector<int>& captures, const std::vector<int>& collisions) {
  sims::Recording rec(1, 1);
  const double d = 0.5, c = 0.25;
  for (int t = 0; t < T; ++t) {
    sims::Observation obs;
    obs.distance = {&d, 1};
    obs.colour = {&c, 1};
    obs.step = t;
    sims::StepOutcome out;
    for (int k : captures) out.captured = (k == t) ? 0 : out.captured;
    for (int k : collisions) out.collided = out.collided || k == t;
    rec.append(obs, sims::Action{1.0, 0.0}, sims::Action{1.0, 0.0}, sims::Labels{}, out);
  }
  return rec;
}

}  // namespace

TEST_CASE("the switch schedule alternates behaviours from the first one", "[ch3][parts]") {
  SwitchSchedule s{20000, 5000, 15, 0};
  REQUIRE(s.switch_steps() == std::vector<std::int64_t>{5000, 10000, 15000});
  REQUIRE(s.behaviour_at(0) == 0);
  REQUIRE(s.behaviour_at(4999) == 0);
  REQUIRE(s.behaviour_at(5000) == 1);
  REQUIRE(s.behaviour_at(12000) == 0);
  REQUIRE(s.behaviour_at(19999) == 1);
  s.first_behaviour = 1;
  REQUIRE(s.behaviour_at(0) == 1);
  REQUIRE(s.behaviour_at(5000) == 0);
  REQUIRE_THROWS_WITH((SwitchSchedule{100, 10, 10, 0}.validate()), Catch::Contains("test.hold_steps"));
  REQUIRE_THROWS_AS((SwitchSchedule{100, 10, 1, 2}.validate()), InvalidArgument);
}

TEST_CASE("each post-switch period is judged by captures and collisions", "[ch3][parts]") {
  // 400 steps, switches every 100 (EE first): periods [115,200) TS, [215,300) EE, [315,400) TS.
  const SwitchSchedule s{400, 100, 15, 0};
  const BehaviourCriterion crit{2, 0, 1};
  // TS 1: two captures (one at 110 lies in the hold and does not count); EE: none;
  // TS 2: two captures but two collisions.
  const auto rec = make_recording(400, {110, 120, 150, 320, 330}, {350, 360, 50});
  const auto p = judge_periods(rec, s, crit);
  REQUIRE(p.size() == 3);
  REQUIRE(p[0].begin == 115);
  REQUIRE(p[0].end == 200);
  REQUIRE(p[0].behaviour == 1);
  REQUIRE(p[0].captures == 2);
  REQUIRE(p[0].correct);
  REQUIRE(p[1].behaviour == 0);
  REQUIRE(p[1].captures == 0);
  REQUIRE(p[1].correct);
  REQUIRE(p[2].captures == 2);
  REQUIRE(p[2].collisions == 2);
  REQUIRE_FALSE(p[2].correct);
  REQUIRE_FALSE(all_correct(p));
  // Allowing two collisions makes the run correct; a capture in the EE period breaks it.
  REQUIRE(all_correct(judge_periods(rec, s, BehaviourCriterion{2, 0, 2})));
  const auto rec2 = make_recording(400, {120, 150, 250, 320, 330}, {});
  REQUIRE_FALSE(judge_periods(rec2, s, crit)[1].correct);
  REQUIRE(judge_periods(rec2, s, BehaviourCriterion{2, 1, 0})[1].correct);
}

TEST_CASE("principal components recover a dominant direction", "[ch3][parts]") {
  // Points along (3, 4)/5 with a small orthogonal spread: PC1 = +-(0.6, 0.8).
  Rng rng(5);
  MatrixXd X(500, 2);
  for (Index t = 0; t < 500; ++t) {
    const double a = 10.0 * rng.normal(), b = 0.1 * rng.normal();
    X(t, 0) = 1.0 + 0.6 * a - 0.8 * b;
    X(t, 1) = -2.0 + 0.8 * a + 0.6 * b;
  }
  const Pca p = principal_components(X, 2);
  REQUIRE(std::abs(p.components(0, 0)) == Approx(0.6).margin(1e-3));
  REQUIRE(std::abs(p.components(1, 0)) == Approx(0.8).margin(1e-3));
  REQUIRE(p.variance(0) > 1000.0 * p.variance(1));
  REQUIRE(p.variance.sum() == Approx(p.total_variance));
  const MatrixXd P = project(p, X);
  REQUIRE(P.col(0).mean() == Approx(0.0).margin(1e-9));
  REQUIRE_THROWS_AS(principal_components(X, 3), InvalidArgument);
}

TEST_CASE("linear separability is 1 for separated clusters and about 1/2 for mixed ones", "[ch3][parts]") {
  Rng rng(9);
  MatrixXd P(400, 3);
  std::vector<bool> label(400), mixed(400);
  for (Index t = 0; t < 400; ++t) {
    label[static_cast<std::size_t>(t)] = t % 2 == 0;
    mixed[static_cast<std::size_t>(t)] = rng.uniform() < 0.5;
    for (Index j = 0; j < 3; ++j) P(t, j) = rng.normal() + (t % 2 == 0 ? 5.0 : -5.0);
  }
  REQUIRE(linear_separability(P, label) == 1.0);
  const double m = linear_separability(P, mixed);
  REQUIRE(m > 0.4);
  REQUIRE(m < 0.65);
}

TEST_CASE("inputs are distance, colour, then the selector", "[ch3][parts]") {
  const double d[2] = {0.1, 0.2}, c[2] = {0.3, 0.4};
  sims::Observation obs;
  obs.distance = {d, 2};
  obs.colour = {c, 2};
  obs.behaviour = 1.0;
  double u[5] = {};
  fill_inputs({2, true, true}, obs, u);
  REQUIRE(std::vector<double>(u, u + 5) == std::vector<double>{0.1, 0.2, 0.3, 0.4, 1.0});
  double v[2] = {};
  fill_inputs({2, false, false}, obs, v);
  REQUIRE(v[1] == 0.2);
  REQUIRE_THROWS_AS(fill_inputs({3, true, false}, obs, u), InvalidArgument);
  REQUIRE(mean_abs_step({0.0, 1.0, -1.0}) == Approx(1.5));
  const auto ms = rcnav::engine::make_statistic({1.0, 2.0, 3.0});  // ch3 rows use the engine statistic
  REQUIRE(ms.mean == 2.0);
  REQUIRE(ms.std == Approx(1.0));
}

}  // namespace rcnav_test_experiments_ch3_parts
