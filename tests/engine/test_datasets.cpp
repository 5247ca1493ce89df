// Benchmark series (datasets.hpp). Independent truths: while x(t - tau) is still the constant
// history, Euler's recurrence x' = c - gamma x has the closed form c / gamma + (x0 - c / gamma)
// (1 - gamma dt)^k; NARMA's recurrence recomputed by hand from the returned inputs; ranges and
// seeds.
#include <catch2/catch.hpp>

#include <cmath>

#include "rcnav/engine/datasets.hpp"
#include "rcnav/kernels/error.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_engine_datasets {

using namespace rcnav;
using namespace rcnav::engine;

TEST_CASE("Mackey-Glass follows the closed form while the delayed value is the history", "[datasets]") {
  const MackeyGlassOptions o;  // tau 17, dt 0.1: 170 Euler steps before x(t - tau) leaves the history
  const VectorXd x = mackey_glass(18, o);
  const double c = o.beta * o.x0 / (1.0 + std::pow(o.x0, o.exponent));
  for (Index s = 0; s < x.size(); ++s) {
    const double k = static_cast<double>(s * o.subsample);
    const double expected = c / o.gamma + (o.x0 - c / o.gamma) * std::pow(1.0 - o.gamma * o.dt, k);
    INFO("sample " << s);
    CHECK(x(s) == Approx(expected).epsilon(1e-12));
  }
}

TEST_CASE("Mackey-Glass with tau 17 stays in its attractor's range and does not settle", "[datasets]") {
  const VectorXd x = mackey_glass(5000);
  CHECK(x.minCoeff() > 0.2);
  CHECK(x.maxCoeff() < 1.45);
  const VectorXd tail = x.tail(1000);
  const double sd = std::sqrt((tail.array() - tail.mean()).square().mean());
  CHECK(sd > 0.1);  // chaotic oscillation, not a fixed point
  // Deterministic, and the delay matters: tau 30 gives another series.
  CHECK(mackey_glass(5000) == x);
  MackeyGlassOptions o30;
  o30.tau = 30;
  CHECK((mackey_glass(5000, o30) - x).cwiseAbs().maxCoeff() > 0.1);
}

TEST_CASE("NARMA-10 follows its recurrence on its own inputs", "[datasets]") {
  const NarmaSeries s = narma(2000);
  REQUIRE(s.u.size() == 2000);
  REQUIRE(s.y.size() == 2000);
  CHECK(s.u.minCoeff() >= 0.0);
  CHECK(s.u.maxCoeff() <= 0.5);
  for (Index t = 0; t < 10; ++t) CHECK(s.y(t) == 0.0);
  for (Index t = 9; t + 1 < 2000; ++t) {
    double sum = 0.0;
    for (Index i = 0; i < 10; ++i) sum += s.y(t - i);
    const double expected = 0.3 * s.y(t) + 0.05 * s.y(t) * sum + 1.5 * s.u(t - 9) * s.u(t) + 0.1;
    REQUIRE(s.y(t + 1) == Approx(expected).epsilon(1e-14));
  }
  CHECK(s.y.maxCoeff() < 1.0);  // NARMA-10 with u in [0, 0.5] stays bounded
  NarmaOptions other;
  other.seed = 2;
  CHECK(narma(2000, other).u != s.u);
  CHECK(narma(2000).u == s.u);
}

TEST_CASE("the memory-capacity input is uniform between -0.8 and 0.8", "[datasets]") {
  const VectorXd u = memory_capacity_input(20000, 5);
  CHECK(u.minCoeff() >= -0.8);
  CHECK(u.maxCoeff() <= 0.8);
  CHECK(std::abs(u.mean()) < 0.02);
  CHECK(std::sqrt(u.array().square().mean()) == Approx(0.8 / std::sqrt(3.0)).epsilon(0.02));
}

TEST_CASE("bad dataset options name the field and the value", "[datasets]") {
  MackeyGlassOptions o;
  o.dt = 0.3;  // 17 / 0.3 is not a whole number of steps
  CHECK_THROWS_WITH(mackey_glass(10, o), Catch::Contains("mackey_glass.dt") && Catch::Contains("0.3"));
  o = MackeyGlassOptions{};
  o.tau = -1;
  CHECK_THROWS_AS(mackey_glass(10, o), InvalidArgument);
  NarmaOptions n;
  n.order = 0;
  CHECK_THROWS_WITH(narma(10, n), Catch::Contains("narma.order"));
  CHECK_THROWS_WITH(mackey_glass(-1), Catch::Contains("samples: -1"));
}

}  // namespace rcnav_test_engine_datasets
