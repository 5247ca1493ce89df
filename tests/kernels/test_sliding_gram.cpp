// SlidingGram (rank-k update and downdate of a window's Gram sums) and
// GramAccumulator::from_sums. Independent truths: a fresh GramAccumulator over exactly the rows
// the window should hold (kept by the test in a deque), ridge_fit on those rows, and counts of
// rebuilds derived by hand from the rules.
// GCC 12 false positive inside its AVX-512 intrinsics (Eigen products, -march=native).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <catch2/catch.hpp>

#include <cmath>
#include <deque>
#include <limits>
#include <string>
#include <vector>

#include "random_data.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/ridge.hpp"
#include "rcnav/kernels/sliding_gram.hpp"
#include "rcnav/kernels/threading.hpp"
#pragma GCC diagnostic pop

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_kernels_sliding_gram {

using namespace rcnav;
using namespace rcnav::kernels;
using rcnav::test::random_normal_matrix;

namespace {

double rel_diff(const MatrixXd& a, const MatrixXd& b) {
  return (a - b).norm() / std::max(1e-300, b.norm());
}

// The test's own record of the window: rows in order, oldest first.
struct Reference {
  std::deque<VectorXd> x, y;
  void push(const MatrixXd& X, const MatrixXd& Y) {
    for (Index i = 0; i < X.rows(); ++i) {
      x.push_back(X.row(i).transpose());
      y.push_back(Y.row(i).transpose());
    }
  }
  void pop(Index k) {
    for (Index i = 0; i < k; ++i) {
      x.pop_front();
      y.pop_front();
    }
  }
  MatrixXd rows(const std::deque<VectorXd>& d, Index cols) const {
    MatrixXd M(static_cast<Index>(d.size()), cols);
    for (Index i = 0; i < M.rows(); ++i) M.row(i) = d[static_cast<std::size_t>(i)].transpose();
    return M;
  }
  GramAccumulator fresh(Index n, Index m) const {
    GramAccumulator g(n, m);
    g.add(rows(x, n), rows(y, m));
    return g;
  }
};

// Relative difference of the window's sums from a fresh accumulator, the largest of the three.
double gram_error(SlidingGram& w, const Reference& ref) {
  const GramAccumulator& got = w.gram();
  const GramAccumulator want = ref.fresh(w.features(), w.outputs());
  REQUIRE(got.samples() == want.samples());
  return std::max({rel_diff(got.xtx(), want.xtx()), rel_diff(got.xty(), want.xty()),
                   rel_diff(got.yty(), want.yty())});
}

}  // namespace

TEST_CASE("from_sums wraps given sums, mirrors the upper triangle and checks them",
          "[sliding_gram]") {
  const MatrixXd X = random_normal_matrix(40, 6, 3), Y = random_normal_matrix(40, 2, 4);
  GramAccumulator g(6, 2);
  g.add(X, Y);
  MatrixXd upper = g.xtx().triangularView<Eigen::Upper>();  // lower triangle zero
  const GramAccumulator h = GramAccumulator::from_sums(upper, g.xty(), g.yty(), 40);
  CHECK(h.xtx() == g.xtx());
  CHECK(h.xty() == g.xty());
  CHECK(h.yty() == g.yty());
  CHECK(h.samples() == 40);
  RidgeOptions o;
  o.lambda = 0.1;
  CHECK(ridge_solve(h, o) == ridge_solve(g, o));

  CHECK_THROWS_AS(GramAccumulator::from_sums(MatrixXd(0, 0), MatrixXd(0, 1), VectorXd(1), 0),
                  InvalidArgument);
  CHECK_THROWS_AS(GramAccumulator::from_sums(g.xtx(), MatrixXd::Zero(5, 2), g.yty(), 40),
                  InvalidArgument);
  CHECK_THROWS_AS(GramAccumulator::from_sums(g.xtx(), g.xty(), VectorXd::Zero(3), 40),
                  InvalidArgument);
  CHECK_THROWS_AS(GramAccumulator::from_sums(g.xtx(), g.xty(), g.yty(), -1), InvalidArgument);
  MatrixXd bad = g.xtx();
  bad(1, 2) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(GramAccumulator::from_sums(bad, g.xty(), g.yty(), 40),
                    Catch::Contains("not finite"));
}

TEST_CASE("the updated and downdated Gram equals the rebuilt one to 1e-9 relative",
          "[sliding_gram]") {
  const Index n = 30, m = 2, capacity = 500;
  SlidingGramOptions o;
  o.capacity = capacity;
  o.rebuild_after = std::numeric_limits<Index>::max() / 2;  // only the drift guard could rebuild
  SlidingGram w(n, m, o);
  Reference ref;
  Rng rng(17);
  double worst = 0.0;
  Index turned_over = 0;
  for (int it = 0; it < 300; ++it) {
    const Index k = 1 + static_cast<Index>(rng.below(80));
    // Rows with a bias-like constant column and a shifted mean: realistic, and cancellation in
    // the downdate is then larger than for centred data.
    MatrixXd X = random_normal_matrix(k, n, 1000 + it).array() + 0.5;
    X.col(n - 1).setOnes();
    const MatrixXd Y = random_normal_matrix(k, m, 5000 + it) * 3.0;
    const Index over = w.size() + k - capacity;
    if (over > 0) {
      w.pop_oldest(over);
      ref.pop(over);
      turned_over += over;
    }
    w.push(X, Y);
    ref.push(X, Y);
    if (rng.below(3) == 0) {  // pops of their own, also between syncs
      const Index p = static_cast<Index>(rng.below(static_cast<std::uint64_t>(w.size() / 4 + 1)));
      w.pop_oldest(p);
      ref.pop(p);
      turned_over += p;
    }
    if (w.size() == 0) continue;
    if (it % 4 == 0) worst = std::max(worst, gram_error(w, ref));  // syncs some of the time
  }
  worst = std::max(worst, gram_error(w, ref));
  INFO("rows that left: " << turned_over << ", worst relative error " << worst);
  CHECK(turned_over > 20 * capacity);  // many full turnovers went through the downdate path
  CHECK(w.rebuilds() == 0);            // so the sums checked were updated ones, never rebuilt
  CHECK(worst < 1e-9);
  CHECK(w.window_x() == ref.rows(ref.x, n));
  CHECK(w.window_y() == ref.rows(ref.y, m));
}

TEST_CASE("the periodic rebuild runs once rebuild_after rows have left", "[sliding_gram]") {
  SlidingGramOptions o;
  o.capacity = 100;  // rebuild_after = 0: once per capacity rows that left
  SlidingGram w(8, 1, o);
  Reference ref;
  auto push = [&](Index k, std::uint64_t seed) {
    const MatrixXd X = random_normal_matrix(k, 8, seed), Y = random_normal_matrix(k, 1, seed + 1);
    w.push(X, Y);
    ref.push(X, Y);
  };
  auto pop = [&](Index k) {
    w.pop_oldest(k);
    ref.pop(k);
  };
  push(100, 1);
  CHECK(gram_error(w, ref) < 1e-12);
  CHECK(w.rebuilds() == 0);  // the first fill is an update of an empty window
  pop(60);
  push(60, 3);
  CHECK(gram_error(w, ref) < 1e-9);
  CHECK(w.rebuilds() == 0);  // 60 rows left
  pop(39);
  push(39, 5);
  CHECK(gram_error(w, ref) < 1e-9);
  CHECK(w.rebuilds() == 0);  // 99 rows left
  pop(1);
  push(1, 7);
  CHECK(gram_error(w, ref) < 1e-12);
  CHECK(w.rebuilds() == 1);  // the 100th row left: rebuilt, the count starts again
  pop(99);
  push(99, 9);
  CHECK(gram_error(w, ref) < 1e-9);
  CHECK(w.rebuilds() == 1);
  w.rebuild();
  CHECK(w.rebuilds() == 2);
  CHECK(gram_error(w, ref) < 1e-12);
}

TEST_CASE("the drift guard rebuilds when large rows leave and small ones stay",
          "[sliding_gram]") {
  SlidingGramOptions o;
  o.capacity = 200;
  SlidingGram w(10, 1, o);
  Reference ref;
  const MatrixXd big = random_normal_matrix(50, 10, 21) * 1e6;
  const MatrixXd big_y = random_normal_matrix(50, 1, 22) * 1e6;
  const MatrixXd small = random_normal_matrix(50, 10, 23), small_y = random_normal_matrix(50, 1, 24);
  w.push(big, big_y);
  ref.push(big, big_y);
  w.push(small, small_y);
  ref.push(small, small_y);
  CHECK(gram_error(w, ref) < 1e-12);
  CHECK(w.rebuilds() == 0);
  // The large rows leave: a downdate would leave errors of about 1e12 * 1e-16 relative to sums
  // of order 50; the guard sees 1e12 times more churn than mass held and rebuilds instead.
  w.pop_oldest(50);
  ref.pop(50);
  CHECK(gram_error(w, ref) < 1e-12);
  CHECK(w.rebuilds() == 1);
}

TEST_CASE("popping everything gives exact zero sums", "[sliding_gram]") {
  SlidingGramOptions o;
  o.capacity = 20;
  SlidingGram w(4, 2, o);
  w.push(random_normal_matrix(15, 4, 1), random_normal_matrix(15, 2, 2));
  (void)w.gram();
  w.pop_oldest(15);
  const GramAccumulator& g = w.gram();
  CHECK(g.samples() == 0);
  CHECK(g.xtx().isZero(0.0));
  CHECK(g.xty().isZero(0.0));
  CHECK(g.yty().isZero(0.0));
}

TEST_CASE("a push over popped rows still counted syncs first and stays exact",
          "[sliding_gram]") {
  SlidingGramOptions o;
  o.capacity = 10;
  SlidingGram w(3, 1, o);
  Reference ref;
  const MatrixXd A = random_normal_matrix(10, 3, 31), Ay = random_normal_matrix(10, 1, 32);
  w.push(A, Ay);
  ref.push(A, Ay);
  (void)w.gram();  // all 10 rows counted
  w.pop_oldest(6);
  ref.pop(6);
  // These rows go into the 6 slots of the rows just popped, which the sums still count.
  const MatrixXd B = random_normal_matrix(6, 3, 33), By = random_normal_matrix(6, 1, 34);
  w.push(B, By);
  ref.push(B, By);
  CHECK(gram_error(w, ref) < 1e-12);
  CHECK(w.pushed() == 16);
  CHECK(w.size() == 10);
}

TEST_CASE("a ridge readout from the window equals ridge_fit on the window's rows",
          "[sliding_gram]") {
  SlidingGramOptions o;
  o.capacity = 300;
  SlidingGram w(12, 2, o);
  Reference ref;
  for (int it = 0; it < 12; ++it) {
    MatrixXd X = random_normal_matrix(70, 12, 100 + it);
    X.col(11).setOnes();
    const MatrixXd Y = X.leftCols(2) * 2.0 + 0.1 * random_normal_matrix(70, 2, 200 + it);
    const Index over = w.size() + 70 - o.capacity;
    if (over > 0) {
      w.pop_oldest(over);
      ref.pop(over);
    }
    w.push(X, Y);
    ref.push(X, Y);
  }
  RidgeOptions r;
  r.lambda = 1e-3;
  r.unpenalized = {11};
  const MatrixXd got = ridge_solve(w.gram(), r);
  const MatrixXd want = ridge_fit(ref.rows(ref.x, 12), ref.rows(ref.y, 2), r);
  CHECK(rel_diff(got, want) < 1e-9);
}

TEST_CASE("the window's sums are the same with 1 and 2 threads", "[sliding_gram]") {
  auto run = [] {
    SlidingGramOptions o;
    o.capacity = 4000;
    SlidingGram w(200, 1, o);
    for (int it = 0; it < 6; ++it) {
      if (w.size() + 1500 > o.capacity) w.pop_oldest(w.size() + 1500 - o.capacity);
      w.push(random_normal_matrix(1500, 200, 300 + it), random_normal_matrix(1500, 1, 400 + it));
      (void)w.gram();
    }
    return MatrixXd(w.gram().xtx());
  };
  set_thread_count(1);
  const MatrixXd one = run();
  set_thread_count(2);
  const MatrixXd two = run();
  set_thread_count(0);
  CHECK(one == two);
}

TEST_CASE("bad input to the sliding window is rejected with the window unchanged",
          "[sliding_gram]") {
  SlidingGramOptions o;
  CHECK_THROWS_WITH(o.validate(), Catch::Contains("capacity = 0"));
  o.capacity = 5;
  o.rebuild_after = -1;
  CHECK_THROWS_WITH(o.validate(), Catch::Contains("rebuild_after = -1"));
  o.rebuild_after = 0;
  CHECK_THROWS_AS(SlidingGram(0, 1, o), InvalidArgument);
  CHECK_THROWS_AS(SlidingGram(3, -1, o), InvalidArgument);

  SlidingGram w(3, 1, o);
  w.push(MatrixXd::Ones(3, 3), MatrixXd::Ones(3, 1));
  const MatrixXd before = w.gram().xtx();
  CHECK_THROWS_WITH(w.push(MatrixXd::Ones(2, 4), MatrixXd::Ones(2, 1)),
                    Catch::Contains("do not fit features = 3"));
  CHECK_THROWS_WITH(w.push(MatrixXd::Ones(3, 3), MatrixXd::Ones(3, 1)),
                    Catch::Contains("3 rows do not fit: 3 held, capacity 5"));
  MatrixXd nan = MatrixXd::Ones(2, 3);
  nan(1, 2) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(w.push(nan, MatrixXd::Ones(2, 1)), Catch::Contains("X_block(1, 2) = nan"));
  MatrixXd inf = MatrixXd::Ones(2, 1);
  inf(0, 0) = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(w.push(MatrixXd::Ones(2, 3), inf), Catch::Contains("Y_block(0, 0) = inf"));
  CHECK_THROWS_WITH(w.pop_oldest(4), Catch::Contains("count = 4 must be in [0, 3]"));
  CHECK_THROWS_AS(w.pop_oldest(-1), InvalidArgument);
  CHECK(w.size() == 3);
  CHECK(w.pushed() == 3);
  CHECK(w.gram().xtx() == before);
}

}  // namespace rcnav_test_kernels_sliding_gram
