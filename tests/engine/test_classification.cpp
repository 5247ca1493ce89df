// One-vs-all targets, WTA (2.21), thresholded WTA (2.22), Fisher relabelling (2.23), (2.24),
// checked on hand-worked examples.
#include <catch2/catch.hpp>

#include "rcnav/engine/classification.hpp"
#include "rcnav/kernels/error.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_engine_classification {

using namespace rcnav;
using namespace rcnav::engine;

TEST_CASE("one_vs_all and its inverse", "[classification]") {
  const MatrixXd t = one_vs_all({0, 2, -1, 1}, 3);
  MatrixXd expected(4, 3);
  expected << 1, -1, -1,  //
      -1, -1, 1,          //
      -1, -1, -1,         // no event
      -1, 1, -1;
  CHECK(t == expected);
  CHECK(labels_from_one_vs_all(t) == std::vector<int>{0, 2, -1, 1});
  CHECK_THROWS_AS(one_vs_all({0, 3}, 3), InvalidArgument);
  CHECK_THROWS_AS(one_vs_all({-2}, 3), InvalidArgument);
}

TEST_CASE("winner-take-all (2.21) on hand examples", "[classification]") {
  MatrixXd y(4, 3);
  y << 0.2, 0.9, -0.1,  // winner 1
      -3, -2, -5,       // winner 1 although all are negative
      0.5, 0.5, 0.1,    // tie for the maximum: no strict winner
      2, 0, 1.9;        // winner 0
  MatrixXd expected(4, 3);
  expected << -1, 1, -1,  //
      -1, 1, -1,          //
      -1, -1, -1,         //
      1, -1, -1;
  CHECK(winner_take_all(y) == expected);
}

TEST_CASE("thresholded winner-take-all (2.22) on hand examples", "[classification]") {
  MatrixXd y(3, 3);
  y << 0.2, 0.9, -0.1,  // 0.9 > theta = 0.5: winner 1
      -3, -2, -5,       // the winner -2 is below theta: no event
      0.4, 0.45, 0.1;   // 0.45 < 0.5: no event
  MatrixXd expected(3, 3);
  expected << -1, 1, -1,  //
      -1, -1, -1,         //
      -1, -1, -1;
  CHECK(thresholded_winner_take_all(y, 0.5) == expected);
  CHECK(apply_output_function(y, OutputFunction::Identity) == y);
  CHECK(apply_output_function(y, OutputFunction::ThresholdedWta, -2.5).row(1) ==
        (Eigen::RowVector3d() << -1, 1, -1).finished());
}

TEST_CASE("Fisher relabelling (2.23) on a hand-counted example", "[classification]") {
  // Class 0: 1 positive, 3 negatives; class 1: 3 positives, 1 negative.
  MatrixXd t(4, 2);
  t << 1, -1,  //
      -1, 1,   //
      -1, 1,   //
      -1, 1;
  const MatrixXd r = fisher_relabel(t);
  // class 0: +1 -> (1+3)/1 = 4, -1 -> -(1+3)/3; class 1: +1 -> 4/3, -1 -> -4.
  CHECK(r(0, 0) == Approx(4.0));
  CHECK(r(1, 0) == Approx(-4.0 / 3));
  CHECK(r(3, 0) == Approx(-4.0 / 3));
  CHECK(r(0, 1) == Approx(-4.0));
  CHECK(r(2, 1) == Approx(4.0 / 3));
  // Each column sums to zero: P * (n/P) - N * (n/N) = 0 (balanced classes after relabelling).
  CHECK(std::abs(r.col(0).sum()) < 1e-12);
  CHECK(std::abs(r.col(1).sum()) < 1e-12);
  MatrixXd all_negative = MatrixXd::Constant(3, 1, -1.0);
  CHECK_THROWS_AS(fisher_relabel(all_negative), InvalidArgument);
  MatrixXd not_pm1 = t;
  not_pm1(0, 0) = 0.5;
  CHECK_THROWS_AS(fisher_relabel(not_pm1), InvalidArgument);
}

TEST_CASE("Fisher relabelling, event form (2.24), on a hand-counted example", "[classification]") {
  // 6 rows, 3 event classes, two rows without any event. P = (1, 2, 1), sum = 4.
  const MatrixXd t = one_vs_all({0, -1, 1, 1, -1, 2}, 3);
  const MatrixXd r = fisher_relabel_events(t);
  // class 0: +1 -> 4/1 = 4, -1 -> -4/(2+1); class 1: +1 -> 4/2 = 2, -1 -> -4/(1+1) = -2;
  // class 2: +1 -> 4, -1 -> -4/3.
  CHECK(r(0, 0) == Approx(4.0));
  CHECK(r(1, 0) == Approx(-4.0 / 3));
  CHECK(r(2, 1) == Approx(2.0));
  CHECK(r(0, 1) == Approx(-2.0));
  CHECK(r(5, 2) == Approx(4.0));
  CHECK(r(4, 2) == Approx(-4.0 / 3));
  MatrixXd single = one_vs_all({0, -1, 0}, 2);  // class 1 never occurs
  CHECK_THROWS_AS(fisher_relabel_events(single), InvalidArgument);
}

}  // namespace rcnav_test_engine_classification
