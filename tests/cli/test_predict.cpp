// rcnav predict: products with the readout, the bias row, winner-take-all (2.21) and its
// thresholded form (2.22), and a harvest -> train -> predict pipeline.
#include <catch2/catch.hpp>

#include "cli_support.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_cli_predict {

using namespace cli_test;
using rcnav::Index;
using rcnav::MatrixXd;

TEST_CASE("predict multiplies by Wout, with the bias row when present", "[cli][predict]") {
  TempDir dir;
  const MatrixXd X = pattern(15, 4, 1.0, 1);
  const MatrixXd W = pattern(4, 3, 1.0, 2);
  const MatrixXd Wb = pattern(5, 3, 1.0, 3);
  save(dir / "X.npy", X);
  save(dir / "W.npy", W);
  save(dir / "Wb.npy", Wb);
  Result r = run_rcnav(dir, "predict --states " + (dir / "X.npy") + " --readout " + (dir / "W.npy") + " --out " + (dir / "Y.npy"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK((load(dir / "Y.npy") - X * W).cwiseAbs().maxCoeff() < 1e-13);

  r = run_rcnav(dir, "predict --states " + (dir / "X.npy") + " --readout " + (dir / "Wb.npy") + " --out " + (dir / "Yb.npy"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  MatrixXd X1(15, 5);
  X1 << X, MatrixXd::Ones(15, 1);
  CHECK((load(dir / "Yb.npy") - X1 * Wb).cwiseAbs().maxCoeff() < 1e-13);

  // 3-D states give 3-D outputs, sequence by sequence.
  save(dir / "X3.npy", stack3({X, 2 * X}));
  r = run_rcnav(dir, "predict --states " + (dir / "X3.npy") + " --readout " + (dir / "W.npy") + " --out " + (dir / "Y3.npy"));
  REQUIRE(r.code == 0);
  const rcnav::npy::Array Y3 = rcnav::npy::load(dir / "Y3.npy");
  REQUIRE(Y3.shape == std::vector<std::size_t>{2, 15, 3});
  CHECK((slice3(Y3, 1) - 2 * X * W).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("predict --classify applies (thresholded) winner-take-all", "[cli][predict]") {
  TempDir dir;
  // With Wout = I the outputs are the states themselves.
  MatrixXd X(4, 3);
  X << 0.2, 0.9, -0.1,   // winner column 1
      -2.0, -1.0, -3.0,  // winner column 1, but below a threshold of 0
      0.5, 0.5, 0.1,     // tie: no strict winner
      1.0, 0.0, 0.99;    // winner column 0
  save(dir / "X.npy", X);
  save(dir / "I.npy", MatrixXd::Identity(3, 3));
  Result r = run_rcnav(dir, "predict --states " + (dir / "X.npy") + " --readout " + (dir / "I.npy") + " --classify --out " +
                            (dir / "C.npy"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  MatrixXd wta(4, 3);
  wta << -1, 1, -1, -1, 1, -1, -1, -1, -1, 1, -1, -1;
  CHECK(load(dir / "C.npy") == wta);

  r = run_rcnav(dir, "predict --states " + (dir / "X.npy") + " --readout " + (dir / "I.npy") +
                     " --classify --threshold 0 --out " + (dir / "T.npy"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  MatrixXd thresholded = wta;
  thresholded.row(1).setConstant(-1);
  CHECK(load(dir / "T.npy") == thresholded);
}

TEST_CASE("harvest, train and predict chain up: predictions equal the fitted values", "[cli][predict]") {
  TempDir dir;
  save(dir / "W.npy", pattern(8, 8, 0.3, 4));
  save(dir / "Win.npy", pattern(8, 1, 1.0, 5));
  MatrixXd u(200, 1), y(200, 1);
  for (Index t = 0; t < 200; ++t) {
    u(t, 0) = std::sin(0.3 * static_cast<double>(t));
    y(t, 0) = std::sin(0.3 * static_cast<double>(t) - 0.5);  // a delayed copy: linear in the states
  }
  save(dir / "U.npy", u);
  save(dir / "Y.npy", y);
  Result r = run_rcnav(dir, "harvest --W " + (dir / "W.npy") + " --Win " + (dir / "Win.npy") + " --u " + (dir / "U.npy") +
                            " --out " + (dir / "X.npy"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  r = run_rcnav(dir, "train --states " + (dir / "X.npy") + " --targets " + (dir / "Y.npy") + " --ridge 1e-8 --add-bias --out " +
                     (dir / "Wout.npy"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  r = run_rcnav(dir, "predict --states " + (dir / "X.npy") + " --readout " + (dir / "Wout.npy") + " --out " + (dir / "P.npy"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  const MatrixXd X = load(dir / "X.npy");
  const MatrixXd W = load(dir / "Wout.npy");
  const MatrixXd P = load(dir / "P.npy");
  MatrixXd X1(200, 9);
  X1 << X, MatrixXd::Ones(200, 1);
  CHECK((P - X1 * W).cwiseAbs().maxCoeff() < 1e-12);
  // A delayed sine is well within reach of 8 tanh units: the fit is good after the transient.
  const double mse = (P - y).bottomRows(150).squaredNorm() / 150.0;
  CHECK(mse < 1e-3);
}

}  // namespace rcnav_test_cli_predict
