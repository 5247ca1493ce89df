// Grid search and statistics over random reservoirs: order of points, seeds, determinism
// across thread counts, errors.
#include <catch2/catch.hpp>

#include <cmath>

#include "rcnav/engine/esn.hpp"
#include "rcnav/engine/grid_search.hpp"
#include "rcnav/engine/metrics.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "random_data.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_engine_grid_search {

using namespace rcnav;
using namespace rcnav::engine;
using rcnav::test::random_matrix;

namespace {

// A real evaluation: train on a delayed-product task, score on fresh data.
MetricValues evaluate(const ReservoirSpec& spec, int) {
  static const MatrixXd U = random_matrix(300, 2, 1), V = random_matrix(200, 2, 2);
  auto target = [](const MatrixXd& u) {
    MatrixXd y = MatrixXd::Zero(u.rows(), 1);
    for (Index t = 1; t < u.rows(); ++t) y(t, 0) = u(t - 1, 0) * u(t, 1);
    return y;
  };
  Esn esn = Esn::generate(spec, 2, 1);
  train(esn, U, target(U));
  const MatrixXd P = predict(esn, V);
  return {{"test_nmse", mean_nmse(P.bottomRows(180), target(V).bottomRows(180))},
          {"seed_low_bits", static_cast<double>(spec.seed & 0xffff)}};
}

ReservoirSpec base_spec() {
  ReservoirSpec s;
  s.size = 15;
  s.warmup = 20;
  s.seed = 99;
  return s;
}

}  // namespace

TEST_CASE("make_grid: Cartesian product, last axis fastest, values applied", "[grid]") {
  const auto points = make_grid(base_spec(), {{"leak", {"0.5", "1"}}, {"size", {"10", "20", "30"}}});
  REQUIRE(points.size() == 6);
  CHECK(points[1].values == std::vector<std::string>{"0.5", "20"});
  CHECK(points[1].spec.leak == 0.5);
  CHECK(points[1].spec.size == 20);
  CHECK(points[5].spec.leak == 1.0);
  CHECK(points[5].spec.size == 30);
  CHECK(make_grid(base_spec(), {}).size() == 1);
  CHECK_THROWS_AS(make_grid(base_spec(), {{"leek", {"0.5"}}}), InvalidArgument);
  try {
    make_grid(base_spec(), {{"leak", {"0.5", "2"}}});
    FAIL("expected an error");
  } catch (const InvalidArgument& e) {
    CHECK(std::string(e.what()).find("leak") != std::string::npos);
  }
}

TEST_CASE("make_statistic: mean, sample std, NaN skipped", "[grid]") {
  const Statistic s = make_statistic({1, 2, 3, 4, std::nan("")});
  CHECK(s.n == 4);
  CHECK(s.mean == Approx(2.5));
  CHECK(s.std == Approx(std::sqrt(5.0 / 3)));
  CHECK(make_statistic({7}).mean == 7.0);
  CHECK(std::isnan(make_statistic({7}).std));  // a sample std needs two values
  CHECK(make_statistic({}).n == 0);
}

TEST_CASE("grid search seeds each point x reservoir and is identical with 1 and 2 threads", "[grid]") {
  const std::vector<GridAxis> axes{{"leak", {"0.3", "1"}}, {"spectral_radius", {"0.5", "0.95"}}};
  GridSearchOptions one, two;
  one.n_reservoirs = two.n_reservoirs = 3;
  one.threads = 1;
  two.threads = 2;
  const auto a = grid_search(base_spec(), axes, evaluate, one);
  const auto b = grid_search(base_spec(), axes, evaluate, two);
  REQUIRE(a.size() == 4);
  for (std::size_t p = 0; p < a.size(); ++p) {
    REQUIRE(a[p].per_reservoir.size() == 3);
    for (int r = 0; r < 3; ++r) {
      CHECK(a[p].per_reservoir[static_cast<std::size_t>(r)] == b[p].per_reservoir[static_cast<std::size_t>(r)]);
      const std::uint64_t seed = derive_seed(99, {static_cast<std::uint64_t>(p), static_cast<std::uint64_t>(r)});
      CHECK(a[p].per_reservoir[static_cast<std::size_t>(r)].at("seed_low_bits") ==
            static_cast<double>(seed & 0xffff));
    }
    CHECK(a[p].statistics.at("test_nmse").n == 3);
    CHECK(a[p].statistics.at("test_nmse").mean == b[p].statistics.at("test_nmse").mean);
  }
  // Different reservoirs give different scores (the seeds are really used).
  CHECK(a[0].per_reservoir[0].at("test_nmse") != a[0].per_reservoir[1].at("test_nmse"));
  const Index best = best_point(a, "test_nmse", false);
  REQUIRE(best >= 0);
  for (const GridPoint& p : a)
    CHECK(a[static_cast<std::size_t>(best)].statistics.at("test_nmse").mean <=
          p.statistics.at("test_nmse").mean);
}

TEST_CASE("evaluate_over_reservoirs: seeds derive_seed(seed, {r}), thread-independent", "[grid]") {
  std::vector<std::uint64_t> seen(5);
  const ScalarEvaluator record = [&](const ReservoirSpec& s, int r) {
    seen[static_cast<std::size_t>(r)] = s.seed;
    return static_cast<double>(r);
  };
  const Statistic st = evaluate_over_reservoirs(base_spec(), 5, record, ParallelOptions{2});
  CHECK(st.n == 5);
  CHECK(st.mean == Approx(2.0));
  for (int r = 0; r < 5; ++r) CHECK(seen[static_cast<std::size_t>(r)] == derive_seed(99, {static_cast<std::uint64_t>(r)}));
  const StatisticSet one = evaluate_over_reservoirs(base_spec(), 4, ReservoirEvaluator(evaluate), ParallelOptions{1});
  const StatisticSet two = evaluate_over_reservoirs(base_spec(), 4, ReservoirEvaluator(evaluate), ParallelOptions{2});
  CHECK(one.at("test_nmse").mean == two.at("test_nmse").mean);
  CHECK(one.at("test_nmse").std == two.at("test_nmse").std);
  CHECK_THROWS_AS(evaluate_over_reservoirs(base_spec(), 0, record), InvalidArgument);
}

}  // namespace rcnav_test_engine_grid_search
