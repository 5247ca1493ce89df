// rcnav train against the normal equations of ridge regression (2.19), solved in the test by
// a QR factorisation of the augmented least-squares problem (a different algorithm from the
// Cholesky solve of the kernels), and the classification target transforms (2.23), (2.24).
#include <catch2/catch.hpp>

#include <Eigen/QR>

#include <cmath>

#include "cli_support.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_cli_train {

using namespace cli_test;
using rcnav::Index;
using rcnav::MatrixXd;
using rcnav::VectorXd;

namespace {

// argmin ||X W - Y||^2 + lambda ||P W||^2 with P = I except a zero for `unpenalized` (-1 none):
// least squares on [X; sqrt(lambda) P] W = [Y; 0].
MatrixXd ridge_by_qr(const MatrixXd& X, const MatrixXd& Y, double lambda, Index unpenalized = -1) {
  const Index f = X.cols();
  MatrixXd A(X.rows() + f, f);
  MatrixXd B = MatrixXd::Zero(X.rows() + f, Y.cols());
  A.topRows(X.rows()) = X;
  MatrixXd P = MatrixXd::Identity(f, f) * std::sqrt(lambda);
  if (unpenalized >= 0) P(unpenalized, unpenalized) = 0;
  A.bottomRows(f) = P;
  B.topRows(X.rows()) = Y;
  return A.colPivHouseholderQr().solve(B);
}

double max_rel_diff(const MatrixXd& a, const MatrixXd& b) { return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff(); }

std::string train_cmd(const TempDir& dir, const std::string& X, const std::string& Y, const std::string& extra) {
  return "train --states " + (dir / X) + " --targets " + (dir / Y) + " " + extra + " --out " + (dir / "Wout.npy");
}

}  // namespace

TEST_CASE("train solves the ridge normal equations (2.19)", "[cli][train]") {
  TempDir dir;
  const MatrixXd X = pattern(60, 6, 1.0, 1);
  const MatrixXd Y = pattern(60, 2, 1.0, 2);
  save(dir / "X.npy", X);
  save(dir / "Y.npy", Y);
  SECTION("lambda > 0") {
    const Result r = run_rcnav(dir, train_cmd(dir, "X.npy", "Y.npy", "--ridge 0.5"));
    INFO(r.err);
    REQUIRE(r.code == 0);
    const MatrixXd W = load(dir / "Wout.npy");
    REQUIRE(W.rows() == 6);
    REQUIRE(W.cols() == 2);
    CHECK(max_rel_diff(W, ridge_by_qr(X, Y, 0.5)) < 1e-10);
    CHECK(contains(r.out, "60 rows, 6 features"));
  }
  SECTION("--add-bias appends an unpenalised constant column, its weight is the last row") {
    const Result r = run_rcnav(dir, train_cmd(dir, "X.npy", "Y.npy", "--ridge 2 --add-bias"));
    INFO(r.err);
    REQUIRE(r.code == 0);
    const MatrixXd W = load(dir / "Wout.npy");
    REQUIRE(W.rows() == 7);
    MatrixXd X1(60, 7);
    X1 << X, MatrixXd::Ones(60, 1);
    CHECK(max_rel_diff(W, ridge_by_qr(X1, Y, 2.0, 6)) < 1e-10);
  }
  SECTION("lambda = 0 is least squares (2.17): an exact linear map is recovered") {
    MatrixXd A(6, 2);
    A << 1, -2, 0.5, 3, -1, 0, 2, 1, 0.25, -0.5, 4, 2;
    const VectorXd c = (VectorXd(2) << 0.75, -1.5).finished();
    MatrixXd Yl = X * A;
    Yl.rowwise() += c.transpose();
    save(dir / "Yl.npy", Yl);
    const Result r = run_rcnav(dir, train_cmd(dir, "X.npy", "Yl.npy", "--ridge 0 --add-bias"));
    INFO(r.err);
    REQUIRE(r.code == 0);
    const MatrixXd W = load(dir / "Wout.npy");
    CHECK((W.topRows(6) - A).cwiseAbs().maxCoeff() < 1e-9);
    CHECK((W.row(6).transpose() - c).cwiseAbs().maxCoeff() < 1e-9);
  }
}

TEST_CASE("train stacks (B, T, n) sequences along time", "[cli][train]") {
  TempDir dir;
  std::vector<MatrixXd> xs = {pattern(20, 4, 1.0, 3), pattern(20, 4, 1.0, 4)};
  std::vector<MatrixXd> ys = {pattern(20, 1, 1.0, 5), pattern(20, 1, 1.0, 6)};
  save(dir / "X3.npy", stack3(xs));
  save(dir / "Y3.npy", stack3(ys));
  MatrixXd X(40, 4), Y(40, 1);
  X << xs[0], xs[1];
  Y << ys[0], ys[1];
  save(dir / "X.npy", X);
  save(dir / "Y.npy", Y);
  Result r = run_rcnav(dir, train_cmd(dir, "X3.npy", "Y3.npy", "--ridge 0.01"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  const MatrixXd W3 = load(dir / "Wout.npy");
  r = run_rcnav(dir, train_cmd(dir, "X.npy", "Y.npy", "--ridge 0.01"));
  REQUIRE(r.code == 0);
  CHECK(load(dir / "Wout.npy") == W3);
  CHECK(max_rel_diff(W3, ridge_by_qr(X, Y, 0.01)) < 1e-10);
}

TEST_CASE("train --classify turns labels into +-1 one-vs-all targets", "[cli][train]") {
  TempDir dir;
  const Index T = 40;
  const MatrixXd X = pattern(T, 5, 1.0, 7);
  save(dir / "X.npy", X);
  MatrixXd labels(T, 1);
  for (Index t = 0; t < T; ++t) labels(t, 0) = static_cast<double>(t % 4) - 1;  // -1 (no class), 0, 1, 2
  save(dir / "L.npy", labels);
  MatrixXd pm = -MatrixXd::Ones(T, 3);
  for (Index t = 0; t < T; ++t)
    if (labels(t, 0) >= 0) pm(t, static_cast<Index>(labels(t, 0))) = 1;
  save(dir / "PM.npy", pm);

  SECTION("labels and the equivalent +-1 matrix give the same readout") {
    Result r = run_rcnav(dir, train_cmd(dir, "X.npy", "L.npy", "--ridge 0.1 --classify"));
    INFO(r.err);
    REQUIRE(r.code == 0);
    const MatrixXd W = load(dir / "Wout.npy");
    REQUIRE(W.cols() == 3);
    CHECK(max_rel_diff(W, ridge_by_qr(X, pm, 0.1)) < 1e-10);
    r = run_rcnav(dir, train_cmd(dir, "X.npy", "PM.npy", "--ridge 0.1 --classify"));
    REQUIRE(r.code == 0);
    CHECK(max_rel_diff(load(dir / "Wout.npy"), W) < 1e-14);
    // --classes adds classes that never occur (all -1 columns).
    r = run_rcnav(dir, train_cmd(dir, "X.npy", "L.npy", "--ridge 0.1 --classify --classes 5"));
    REQUIRE(r.code == 0);
    CHECK(load(dir / "Wout.npy").cols() == 5);
  }
  SECTION("--fisher with rows of no class uses the event form (2.24)") {
    // P_k = 10 positives per class; sum P = 30; for class i: +1 -> 30/10, -1 -> -30/20.
    MatrixXd fisher = pm;
    for (Index t = 0; t < T; ++t)
      for (Index c = 0; c < 3; ++c) fisher(t, c) = pm(t, c) > 0 ? 30.0 / 10.0 : -30.0 / 20.0;
    const Result r = run_rcnav(dir, train_cmd(dir, "X.npy", "L.npy", "--ridge 0.1 --classify --fisher"));
    INFO(r.err);
    REQUIRE(r.code == 0);
    CHECK(max_rel_diff(load(dir / "Wout.npy"), ridge_by_qr(X, fisher, 0.1)) < 1e-10);
  }
  SECTION("--fisher without empty rows uses (2.23)") {
    MatrixXd lab2(T, 1);
    for (Index t = 0; t < T; ++t) lab2(t, 0) = t % 5 == 0 ? 1 : 0;  // 8 of class 1, 32 of class 0
    save(dir / "L2.npy", lab2);
    // Class 0: P = 32, N = 8: +1 -> 40/32, -1 -> -40/8. Class 1: P = 8, N = 32.
    MatrixXd fisher(T, 2);
    for (Index t = 0; t < T; ++t) {
      const bool one = lab2(t, 0) == 1;
      fisher(t, 0) = one ? -40.0 / 8.0 : 40.0 / 32.0;
      fisher(t, 1) = one ? 40.0 / 8.0 : -40.0 / 32.0;
    }
    const Result r = run_rcnav(dir, train_cmd(dir, "X.npy", "L2.npy", "--ridge 0.1 --classify --fisher"));
    INFO(r.err);
    REQUIRE(r.code == 0);
    CHECK(max_rel_diff(load(dir / "Wout.npy"), ridge_by_qr(X, fisher, 0.1)) < 1e-10);
  }
}

}  // namespace rcnav_test_cli_train
