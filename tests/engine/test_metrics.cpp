// NMSE (2.25), NRMSE, CR (2.26), TP_i (2.27), mean Euclidean error on hand-counted cases.
#include <catch2/catch.hpp>

#include <cmath>

#include "rcnav/engine/metrics.hpp"
#include "rcnav/kernels/error.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_engine_metrics {

using namespace rcnav;
using namespace rcnav::engine;

TEST_CASE("NMSE of a perfect prediction is 0 and of the mean predictor 1", "[metrics]") {
  MatrixXd y(5, 2);
  y << 1, 10,  //
      2, 20,   //
      4, 10,   //
      0, 30,   //
      3, 10;
  CHECK(nmse(y, y).isZero());
  MatrixXd mean_predictor = y.colwise().mean().replicate(5, 1);
  const VectorXd e = nmse(mean_predictor, y);
  CHECK(e(0) == Approx(1.0));
  CHECK(e(1) == Approx(1.0));
  CHECK(mean_nmse(mean_predictor, y) == Approx(1.0));
  // Hand value: prediction off by 1 everywhere in column 0 (var = 2): NMSE = 1 / 2.
  MatrixXd off = y;
  off.col(0).array() += 1.0;
  CHECK(nmse(off, y)(0) == Approx(0.5));
  CHECK(nrmse(off, y)(0) == Approx(std::sqrt(0.5)));
  // A constant target has no variance: NMSE undefined.
  MatrixXd constant = MatrixXd::Ones(3, 1);
  CHECK(std::isnan(nmse(constant, constant)(0)));
  CHECK_THROWS_AS(nmse(y, y.topRows(3)), InvalidArgument);
}

TEST_CASE("classification rate needs the whole vector to match, and TP_i per class", "[metrics]") {
  MatrixXd target(5, 3), pred(5, 3);
  target << 1, -1, -1,  //
      -1, 1, -1,        //
      -1, -1, -1,       // no event
      -1, 1, -1,        //
      1, -1, -1;
  pred << 1, -1, -1,  // correct
      -1, 1, 1,       // class 1 found but an extra +1: row wrong
      -1, -1, -1,     // correct
      -1, -1, -1,     // missed
      1, -1, -1;      // correct
  CHECK(classification_rate(pred, target) == Approx(3.0 / 5));
  const VectorXd tp = true_positive_rates(pred, target);
  CHECK(tp(0) == Approx(1.0));      // 2 of 2
  CHECK(tp(1) == Approx(0.5));      // 1 of 2
  CHECK(std::isnan(tp(2)));         // class 2 never positive
}

TEST_CASE("mean Euclidean error", "[metrics]") {
  MatrixXd a(2, 2), b(2, 2);
  a << 0, 0, 1, 1;
  b << 3, 4, 1, 1;
  CHECK(mean_euclidean_error(a, b) == Approx(2.5));  // (5 + 0) / 2
}

}  // namespace rcnav_test_engine_metrics
