// Ridge readouts: GramAccumulator, ridge_solve, RidgePath, ridge_fit. Independent truths: QR of
// the augmented least-squares system, Eigen's own X'X, the pseudo-inverse of a complete
// orthogonal decomposition, and exact algebraic identities (bias shift, merge = one pass).
#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/ridge.hpp"
#include "rcnav/kernels/threading.hpp"
#include "random_data.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_kernels_ridge {

using namespace rcnav;
using namespace rcnav::kernels;
using rcnav::test::random_normal_matrix;

namespace {

// Random features with a last column of ones (the bias), and targets depending on them.
struct Problem {
  MatrixXd X, Y;
  Index bias;
};

Problem make_problem(Index rows, Index features, Index outputs, std::uint64_t seed) {
  Problem p;
  p.X = random_normal_matrix(rows, features, seed);
  p.X.col(features - 1).setOnes();
  p.bias = features - 1;
  const MatrixXd W = random_normal_matrix(features, outputs, seed + 1);
  p.Y = p.X * W + 0.1 * random_normal_matrix(rows, outputs, seed + 2);
  return p;
}

double rel_diff(const MatrixXd& a, const MatrixXd& b) {
  return (a - b).norm() / std::max(1e-300, b.norm());
}

// Independent solution of min |X w - y|^2 + lambda |P w|^2 : QR of [X; sqrt(lambda) P].
MatrixXd ridge_by_qr(const MatrixXd& X, const MatrixXd& Y, double lambda,
                     const std::vector<Index>& unpenalized) {
  const Index n = X.cols();
  MatrixXd A(X.rows() + n, n);
  A.topRows(X.rows()) = X;
  MatrixXd D = std::sqrt(lambda) * MatrixXd::Identity(n, n);
  for (Index i : unpenalized) D(i, i) = 0.0;
  A.bottomRows(n) = D;
  MatrixXd B = MatrixXd::Zero(X.rows() + n, Y.cols());
  B.topRows(X.rows()) = Y;
  return A.colPivHouseholderQr().solve(B);
}

GramAccumulator gram_of(const MatrixXd& X, const MatrixXd& Y) {
  GramAccumulator g(X.cols(), Y.cols());
  g.add(X, Y);
  return g;
}

}  // namespace

TEST_CASE("ridge_solve equals the QR solution of the augmented least-squares system", "[ridge]") {
  const Problem p = make_problem(200, 12, 3, 11);
  for (double lambda : {0.0, 1e-3, 0.7, 30.0}) {
    for (const std::vector<Index>& unpen : {std::vector<Index>{}, std::vector<Index>{p.bias},
                                            std::vector<Index>{0, 4, p.bias}}) {
      RidgeOptions o;
      o.lambda = lambda;
      o.unpenalized = unpen;
      const MatrixXd W = ridge_fit(p.X, p.Y, o);
      INFO("lambda " << lambda << ", unpenalised " << unpen.size());
      REQUIRE(W.rows() == 12);
      REQUIRE(W.cols() == 3);
      REQUIRE(rel_diff(W, ridge_by_qr(p.X, p.Y, lambda, unpen)) < 1e-10);
    }
  }
}

TEST_CASE("ridge tends to least squares as lambda goes to 0", "[ridge]") {
  const Problem p = make_problem(150, 8, 2, 21);
  const MatrixXd ls = p.X.colPivHouseholderQr().solve(p.Y);
  double previous = std::numeric_limits<double>::infinity();
  for (double lambda : {1.0, 1e-2, 1e-4, 1e-6, 1e-8}) {
    RidgeOptions o;
    o.lambda = lambda;
    const double e = rel_diff(ridge_fit(p.X, p.Y, o), ls);
    REQUIRE(e < previous);
    previous = e;
  }
  REQUIRE(previous < 1e-8);
  REQUIRE(rel_diff(ridge_fit(p.X, p.Y, RidgeOptions{}), ls) < 1e-11);
}

TEST_CASE("the bias column is not penalised: a constant added to Y moves only the bias weight",
          "[ridge]") {
  const Problem p = make_problem(120, 6, 2, 31);
  const double c = 4.5;
  const MatrixXd Y2 = p.Y.array() + c;
  RidgeOptions o;
  o.lambda = 3.0;
  o.unpenalized = {p.bias};
  const MatrixXd W = ridge_fit(p.X, p.Y, o), W2 = ridge_fit(p.X, Y2, o);
  const MatrixXd shift = W2 - W;
  REQUIRE(shift.topRows(p.bias).cwiseAbs().maxCoeff() < 1e-10);
  REQUIRE(shift.row(p.bias).array().isApprox(Eigen::ArrayXXd::Constant(1, 2, c), 1e-10));
  // Penalising the bias breaks the identity, so the check above can fail.
  o.unpenalized = {};
  const MatrixXd P = ridge_fit(p.X, Y2, o) - ridge_fit(p.X, p.Y, o);
  REQUIRE(P.topRows(p.bias).cwiseAbs().maxCoeff() > 1e-3);
}

TEST_CASE("Gram sums equal X'X, X'Y and diag(Y'Y) computed directly", "[ridge]") {
  // 9,000 rows and 170 columns: more than one row chunk (8,192) and one column tile (160).
  const MatrixXd X = random_normal_matrix(9000, 170, 41), Y = random_normal_matrix(9000, 3, 42);
  const GramAccumulator g = gram_of(X, Y);
  REQUIRE(g.samples() == 9000);
  REQUIRE(rel_diff(g.xtx(), X.transpose() * X) < 1e-13);
  REQUIRE(g.xtx() == g.xtx().transpose());  // full and exactly symmetric
  REQUIRE(rel_diff(g.xty(), X.transpose() * Y) < 1e-13);
  REQUIRE(rel_diff(g.yty(), Y.colwise().squaredNorm().transpose()) < 1e-13);
}

TEST_CASE("streaming in blocks equals one block, and merge equals one accumulation", "[ridge]") {
  const MatrixXd X = random_normal_matrix(700, 30, 51), Y = random_normal_matrix(700, 2, 52);
  const GramAccumulator whole = gram_of(X, Y);

  GramAccumulator blocks(30, 2);
  Index r = 0;
  for (Index size : {1, 7, 0, 50, 300}) {
    blocks.add(X.middleRows(r, size), Y.middleRows(r, size));
    r += size;
  }
  blocks.add(X.bottomRows(700 - r), Y.bottomRows(700 - r));
  REQUIRE(blocks.samples() == 700);
  REQUIRE(rel_diff(blocks.xtx(), whole.xtx()) < 1e-13);
  REQUIRE(rel_diff(blocks.xty(), whole.xty()) < 1e-13);
  REQUIRE(rel_diff(blocks.yty(), whole.yty()) < 1e-13);

  GramAccumulator a = gram_of(X.topRows(300), Y.topRows(300));
  const GramAccumulator b = gram_of(X.bottomRows(400), Y.bottomRows(400));
  a.merge(b);
  REQUIRE(a.samples() == 700);
  REQUIRE(rel_diff(a.xtx(), whole.xtx()) < 1e-13);
  REQUIRE(rel_diff(a.xty(), whole.xty()) < 1e-13);

  // An empty accumulator is the identity of merge, on either side.
  GramAccumulator empty;
  empty.merge(whole);
  REQUIRE(empty.xtx() == whole.xtx());
  REQUIRE(empty.samples() == 700);
  GramAccumulator same = whole;
  same.merge(GramAccumulator{});
  REQUIRE(same.xtx() == whole.xtx());
  REQUIRE_THROWS_AS(same.merge(GramAccumulator(29, 2)), InvalidArgument);
}

TEST_CASE("Gram sums and solutions do not depend on the thread count", "[ridge][threads]") {
  const MatrixXd X = random_normal_matrix(8500, 200, 61), Y = random_normal_matrix(8500, 2, 62);
  set_thread_count(1);
  const GramAccumulator g1 = gram_of(X, Y);
  set_thread_count(2);
  const GramAccumulator g2 = gram_of(X, Y);
  GramAccumulator g3(200, 2);
  {
    SerialKernelScope serial;  // as inside a TBB task
    g3.add(X, Y);
  }
  set_thread_count(0);
  REQUIRE(g1.xtx() == g2.xtx());
  REQUIRE(g1.xty() == g2.xty());
  REQUIRE(g1.yty() == g2.yty());
  REQUIRE(g3.xtx() == g2.xtx());
  RidgeOptions o;
  o.lambda = 0.5;
  REQUIRE(ridge_solve(g1, o) == ridge_solve(g2, o));
}

TEST_CASE("RidgePath gives ridge_solve's solution for every lambda", "[ridge][path]") {
  const Problem p = make_problem(300, 15, 3, 71);
  const GramAccumulator g = gram_of(p.X, p.Y);
  for (const std::vector<Index>& unpen :
       {std::vector<Index>{}, std::vector<Index>{p.bias}, std::vector<Index>{2, 9, p.bias}}) {
    const RidgePath path(g, unpen);
    for (double lambda : {0.0, 1e-4, 0.1, 1.0, 10.0, 1e4}) {
      RidgeOptions o;
      o.lambda = lambda;
      o.unpenalized = unpen;
      INFO("lambda " << lambda << ", unpenalised " << unpen.size());
      REQUIRE(rel_diff(path.solve(lambda), ridge_solve(g, o)) < 1e-9);
    }
  }
  // All columns unpenalised: the path is least squares for every lambda.
  std::vector<Index> all(15);
  for (Index i = 0; i < 15; ++i) all[static_cast<std::size_t>(i)] = i;
  const RidgePath none(g, all);
  const MatrixXd ls = p.X.colPivHouseholderQr().solve(p.Y);
  REQUIRE(rel_diff(none.solve(5.0), ls) < 1e-10);
  // No outputs: an empty solution of the right shape.
  const GramAccumulator g0 = gram_of(p.X, MatrixXd(300, 0));
  REQUIRE(ridge_solve(g0, RidgeOptions{}).rows() == 15);
  REQUIRE(RidgePath(g0, {p.bias}).solve(1.0).cols() == 0);
}

TEST_CASE("a singular X'X with lambda = 0 throws NumericalError, lambda > 0 solves it",
          "[ridge][singular]") {
  Problem p = make_problem(100, 6, 2, 81);
  p.X.col(3) = 2.0 * p.X.col(1) - p.X.col(0);  // rank 5
  const GramAccumulator g = gram_of(p.X, p.Y);
  RidgeOptions o;
  try {
    (void)ridge_solve(g, o);
    FAIL("no exception");
  } catch (const NumericalError& e) {
    REQUIRE(std::string(e.what()).find("X'X is singular (rank deficient); use a ridge lambda > 0") !=
            std::string::npos);
  }
  REQUIRE_THROWS_AS(RidgePath(g).solve(0.0), NumericalError);
  o.lambda = 0.01;
  REQUIRE(rel_diff(ridge_solve(g, o), ridge_by_qr(p.X, p.Y, 0.01, {})) < 1e-9);
  REQUIRE(rel_diff(RidgePath(g).solve(0.01), ridge_by_qr(p.X, p.Y, 0.01, {})) < 1e-8);

  // Unpenalised columns that are dependent stay singular whatever lambda.
  o.unpenalized = {0, 1, 3};
  REQUIRE_THROWS_AS(ridge_solve(g, o), NumericalError);
  REQUIRE_THROWS_AS(RidgePath(g, {0, 1, 3}), NumericalError);
  // An all-zero column is singular too.
  Problem z = make_problem(50, 4, 1, 82);
  z.X.col(2).setZero();
  REQUIRE_THROWS_AS(ridge_fit(z.X, z.Y, RidgeOptions{}), NumericalError);
}

TEST_CASE("allow_singular returns the minimum-norm least-squares solution", "[ridge][singular]") {
  Problem p = make_problem(100, 6, 2, 91);
  p.X.col(4) = p.X.col(2);
  RidgeOptions o;
  o.allow_singular = true;
  const MatrixXd W = ridge_fit(p.X, p.Y, o);
  const MatrixXd min_norm = p.X.completeOrthogonalDecomposition().solve(p.Y);
  REQUIRE(rel_diff(W, min_norm) < 1e-8);
  REQUIRE(std::abs(W(4, 0) - W(2, 0)) < 1e-8);  // the weight is shared equally
}

TEST_CASE("column scaling does not make a full-rank X'X look singular", "[ridge][singular]") {
  Problem p = make_problem(200, 7, 1, 101);
  p.X.col(2) *= 1e-7;
  p.X.col(5) *= 1e5;
  const MatrixXd W = ridge_fit(p.X, p.Y, RidgeOptions{});
  REQUIRE(rel_diff(p.X * W, p.X * p.X.colPivHouseholderQr().solve(p.Y)) < 1e-9);
}

TEST_CASE("bad input throws InvalidArgument and leaves the accumulator unchanged",
          "[ridge][errors]") {
  const Problem p = make_problem(40, 5, 2, 111);
  GramAccumulator g = gram_of(p.X, p.Y);
  const MatrixXd before = g.xtx();

  MatrixXd bad = p.X;
  bad(17, 3) = std::numeric_limits<double>::quiet_NaN();
  try {
    g.add(bad, p.Y);
    FAIL("no exception");
  } catch (const InvalidArgument& e) {
    REQUIRE(std::string(e.what()).find("X_block(17, 3)") != std::string::npos);
  }
  MatrixXd bad_y = p.Y;
  bad_y(5, 1) = std::numeric_limits<double>::infinity();
  REQUIRE_THROWS_AS(g.add(p.X, bad_y), InvalidArgument);
  MatrixXd huge = p.X;
  huge(0, 0) = 1e200;  // finite, but its square overflows
  REQUIRE_THROWS_AS(g.add(huge, p.Y), InvalidArgument);
  REQUIRE_THROWS_AS(g.add(p.X.leftCols(4), p.Y), InvalidArgument);
  REQUIRE_THROWS_AS(g.add(p.X, p.Y.topRows(39)), InvalidArgument);
  REQUIRE(g.xtx() == before);
  REQUIRE(g.samples() == 40);

  RidgeOptions o;
  o.lambda = -1.0;
  REQUIRE_THROWS_AS(ridge_solve(g, o), InvalidArgument);
  o.lambda = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_THROWS_AS(ridge_solve(g, o), InvalidArgument);
  o.lambda = 1.0;
  o.unpenalized = {5};
  REQUIRE_THROWS_AS(ridge_solve(g, o), InvalidArgument);
  REQUIRE_THROWS_AS(RidgePath(g, {-1}), InvalidArgument);
  REQUIRE_THROWS_AS(RidgePath(g).solve(-0.5), InvalidArgument);
  REQUIRE_THROWS_AS(ridge_solve(GramAccumulator(5, 2), RidgeOptions{}), InvalidArgument);
  REQUIRE_THROWS_AS(GramAccumulator(0, 1), InvalidArgument);
  REQUIRE_THROWS_AS(GramAccumulator(3, -1), InvalidArgument);
  REQUIRE_THROWS_AS(ridge_fit(p.X, p.Y.topRows(30), RidgeOptions{}), InvalidArgument);
}

namespace {

// The solver before every lambda > 0 was solved: Cholesky, rejected when a relative pivot
// L_ii^2 / A_ii fell below kSingularTolerance. Returns false where it refused the problem.
bool old_cholesky_path(const GramAccumulator& g, const RidgeOptions& o, MatrixXd& W) {
  MatrixXd A = g.xtx();
  for (Index i = 0; i < A.rows(); ++i) A(i, i) += o.lambda;
  for (Index i : o.unpenalized) A(i, i) -= o.lambda;
  const VectorXd diag = A.diagonal();
  if (Eigen::internal::llt_inplace<double, Eigen::Lower>::blocked(A) >= 0) return false;
  for (Index i = 0; i < A.rows(); ++i)
    if (!(A(i, i) * A(i, i) >= kSingularTolerance * diag(i))) return false;
  W = g.xty();
  A.triangularView<Eigen::Lower>().solveInPlace(W);
  A.triangularView<Eigen::Lower>().adjoint().solveInPlace(W);
  return true;
}

// Mackey-Glass (tau = 17, Euler steps of 0.1, sampled every 1.0) driving a 120-unit leaky
// (0.3) tanh reservoir, spectral radius about 1.25, input scaling 0.05, a unit bias per neuron:
// smooth, strongly correlated states whose mean nearly spans the bias column, as in the
// classic one-step prediction task. X = [x | u | 1], Y = the series one step ahead.
Problem mackey_glass_problem() {
  const Index T = 1500, n = 120, warm = 100;
  std::vector<double> s(static_cast<std::size_t>(171 + 10 * (T + warm + 2)), 1.2);
  for (std::size_t k = 170; k + 1 < s.size(); ++k) {
    const double lag = s[k - 170];
    s[k + 1] = s[k] + 0.1 * (0.2 * lag / (1.0 + std::pow(lag, 10)) - 0.1 * s[k]);
  }
  auto series = [&](Index t) { return s[static_cast<std::size_t>(170 + 10 * t)] - 0.9; };
  const MatrixXd W = rcnav::test::random_matrix(n, n, 5, 1.0) * (1.25 / std::sqrt(double(n)));
  const VectorXd win = rcnav::test::random_matrix(n, 1, 6, 0.05);
  const VectorXd b = rcnav::test::random_matrix(n, 1, 7, 1.0);
  VectorXd x = VectorXd::Zero(n);
  Problem p;
  p.X.resize(T, n + 2);
  p.Y.resize(T, 1);
  for (Index t = 0; t < T + warm; ++t) {
    x = 0.7 * x + 0.3 * (W * x + win * series(t) + b).array().tanh().matrix();
    if (t < warm) continue;
    p.X.row(t - warm).head(n) = x.transpose();
    p.X(t - warm, n) = series(t);
    p.X(t - warm, n + 1) = 1.0;
    p.Y(t - warm, 0) = series(t + 1);
  }
  p.bias = n + 1;
  return p;
}

// The ridge cost |X W - Y|^2 + lambda |P W|^2.
double ridge_cost(const Problem& p, const MatrixXd& W, double lambda) {
  return (p.X * W - p.Y).squaredNorm() + lambda * W.topRows(p.bias).squaredNorm();
}

}  // namespace

TEST_CASE("ridge_solve keeps the numbers of the old Cholesky path where it accepted the problem",
          "[ridge][regression]") {
  const Problem p = make_problem(400, 30, 2, 121);
  const GramAccumulator g = gram_of(p.X, p.Y);
  for (double lambda : {0.0, 1e-6, 1e-2, 5.0}) {
    for (const std::vector<Index>& unpen : {std::vector<Index>{}, std::vector<Index>{p.bias}}) {
      RidgeOptions o;
      o.lambda = lambda;
      o.unpenalized = unpen;
      MatrixXd old;
      REQUIRE(old_cholesky_path(g, o, old));
      RidgeReport report;
      const MatrixXd W = ridge_solve(g, o, &report);
      INFO("lambda " << lambda << ", unpenalised " << unpen.size());
      REQUIRE(rel_diff(W, old) <= 1e-12);
      REQUIRE(report.method == RidgeMethod::Cholesky);
      REQUIRE(report.rank == 30);
      // The estimate is within a small factor of the exact 1-norm condition number of A
      // scaled to a unit diagonal.
      MatrixXd A = g.xtx();
      for (Index i = 0; i < 30; ++i) A(i, i) += lambda;
      for (Index i : unpen) A(i, i) -= lambda;
      const VectorXd inv_s = A.diagonal().cwiseSqrt().cwiseInverse();
      A = inv_s.asDiagonal() * A * inv_s.asDiagonal();
      const double exact = A.cwiseAbs().colwise().sum().maxCoeff() *
                           A.inverse().cwiseAbs().colwise().sum().maxCoeff();
      REQUIRE(report.condition <= exact * (1 + 1e-9));
      REQUIRE(report.condition >= exact / 10.0);
    }
  }
}

TEST_CASE("an ill-conditioned Mackey-Glass readout is solved for lambda = 1e-8", "[ridge][illcond]") {
  const Problem p = mackey_glass_problem();
  const GramAccumulator g = gram_of(p.X, p.Y);
  RidgeOptions o;
  o.lambda = 1e-8;
  o.unpenalized = {p.bias};
  MatrixXd old;
  REQUIRE_FALSE(old_cholesky_path(g, o, old));  // the problem the old relative-pivot test refused

  RidgeReport report;
  const MatrixXd W = ridge_solve(g, o, &report);
  INFO("condition estimate " << report.condition);
  REQUIRE(report.condition > 1e10);
  REQUIRE(std::isfinite(report.condition));
  // Reference: QR of the augmented least-squares system [X; sqrt(lambda) P], whose condition
  // number is the square root of A's. The normal equations lose about condition * eps in W
  // along the flat directions (1e-4 relative here), which barely move the cost or the fit
  // (measured: cost 5e-9 relative above the optimum, predictions 5e-8 of |Y| apart). Stated
  // tolerances: the cost within 1e-6 relative of the reference's, predictions within 1e-6 |Y|.
  const MatrixXd ref = ridge_by_qr(p.X, p.Y, o.lambda, o.unpenalized);
  const double cost = ridge_cost(p, W, o.lambda), cost_ref = ridge_cost(p, ref, o.lambda);
  INFO("cost " << cost << ", reference " << cost_ref);
  REQUIRE(std::abs(cost - cost_ref) <= 1e-6 * cost_ref);
  REQUIRE((p.X * W - p.X * ref).norm() <= 1e-6 * p.Y.norm());
  // Smaller lambdas fit better here (the point of solving them).
  RidgeOptions big = o;
  big.lambda = 1e-6;
  const MatrixXd W6 = ridge_solve(g, big);
  REQUIRE((p.X * W - p.Y).norm() < (p.X * W6 - p.Y).norm());
  // RidgePath solves the same lambda.
  const MatrixXd Wp = RidgePath(g, {p.bias}).solve(o.lambda);
  REQUIRE(std::abs(ridge_cost(p, Wp, o.lambda) - cost_ref) <= 1e-6 * cost_ref);
}

TEST_CASE("every lambda > 0 is solved, a lambda below rounding is refused clearly",
          "[ridge][singular]") {
  Problem p = make_problem(100, 6, 2, 131);
  p.X.col(3) = p.X.col(1);  // exactly rank 5
  const GramAccumulator g = gram_of(p.X, p.Y);
  for (double lambda : {1e-12, 1e-9, 1e-6}) {
    RidgeOptions o;
    o.lambda = lambda;
    o.unpenalized = {p.bias};
    RidgeReport report;
    const MatrixXd W = ridge_solve(g, o, &report);
    INFO("lambda " << lambda << ", condition " << report.condition);
    // The duplicated columns share the weight (the ridge solution is unique), up to the
    // forward error of the normal equations, about condition * eps, which lies exactly along
    // the difference of the two columns.
    REQUIRE(std::abs(W(3, 0) - W(1, 0)) <= 1e-15 * report.condition * W.cwiseAbs().maxCoeff());
    const MatrixXd ref = ridge_by_qr(p.X, p.Y, lambda, o.unpenalized);
    REQUIRE((p.X * W - p.X * ref).norm() <= 1e-8 * p.Y.norm());
  }
  RidgeOptions tiny;
  tiny.lambda = 1e-300;
  try {
    (void)ridge_solve(g, tiny);
    FAIL("no exception");
  } catch (const NumericalError& e) {
    REQUIRE(std::string(e.what()).find("below the rounding level") != std::string::npos);
  }
  tiny.allow_singular = true;
  RidgeReport report;
  REQUIRE(ridge_solve(g, tiny, &report).allFinite());
  REQUIRE(report.method == RidgeMethod::MinimumNorm);
  REQUIRE(report.rank == 5);
}

TEST_CASE("singular messages name the column through column_name", "[ridge][singular]") {
  Problem p = make_problem(60, 5, 1, 141);
  p.X.col(2) = p.X.col(0) + p.X.col(1);
  const GramAccumulator g = gram_of(p.X, p.Y);
  RidgeOptions o;
  o.column_name = [](Index i) { return i == 4 ? std::string("bias") : "state " + std::to_string(i); };
  try {
    (void)ridge_solve(g, o);
    FAIL("no exception");
  } catch (const NumericalError& e) {
    REQUIRE(std::string(e.what()) == "X'X is singular (rank deficient); use a ridge lambda > 0 "
                                     "(column 2, state 2, depends on the ones before it)");
  }
  // lambda > 0 with dependent unpenalised columns: still singular, the column named.
  o.lambda = 0.1;
  o.unpenalized = {0, 1, 2};
  try {
    (void)ridge_solve(g, o);
    FAIL("no exception");
  } catch (const NumericalError& e) {
    REQUIRE(std::string(e.what()).find("column 2, state 2, depends") != std::string::npos);
  }
}

}  // namespace rcnav_test_kernels_ridge
