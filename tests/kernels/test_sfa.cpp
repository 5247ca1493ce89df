// Linear SFA (7.1)-(7.6). Independent truths: a known slow source hidden in a random mixture,
// the constraints (7.2)-(7.4) measured on the outputs, Delta values recomputed from the
// outputs' differences, and Eigen's GeneralizedSelfAdjointEigenSolver on A and B built
// directly (a different algorithm from the whitening + dsyevd of the kernel).
#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <limits>

#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/sfa.hpp"
#include "rcnav/kernels/threading.hpp"
#include "random_data.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_kernels_sfa {

using namespace rcnav;
using namespace rcnav::kernels;
using rcnav::test::random_normal_matrix;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Sources: column 0 is slow (one period over the series), the others fast sines and noise.
MatrixXd sources(Index T, Index n, std::uint64_t seed) {
  MatrixXd S(T, n);
  Rng rng(seed);
  for (Index t = 0; t < T; ++t) {
    const double x = static_cast<double>(t) / static_cast<double>(T);
    S(t, 0) = std::sin(2.0 * kPi * x);
    for (Index j = 1; j < n; ++j)
      S(t, j) = (j % 2 == 1) ? std::sin(2.0 * kPi * x * (37.0 * static_cast<double>(j) + 11.0))
                             : rng.normal();
  }
  return S;
}

// Mixed observation: S A' + offset (so that centring and scaling matter).
MatrixXd mixture(const MatrixXd& S, std::uint64_t seed) {
  const MatrixXd A = random_normal_matrix(S.cols(), S.cols(), seed);
  MatrixXd X = S * A.transpose();
  for (Index j = 0; j < X.cols(); ++j) X.col(j).array() += 3.0 * static_cast<double>(j) - 5.0;
  return X;
}

double abs_corr(const VectorXd& a, const VectorXd& b) {
  const VectorXd ca = a.array() - a.mean(), cb = b.array() - b.mean();
  return std::abs(ca.dot(cb)) / (ca.norm() * cb.norm());
}

// <y_i>, <y_i y_j> and Delta(y_i) = <(y[t+1] - y[t])^2> measured on Y.
struct Measured {
  VectorXd mean, delta;
  MatrixXd cov;
};
Measured measure(const MatrixXd& Y) {
  const double T = static_cast<double>(Y.rows());
  Measured m;
  m.mean = Y.colwise().mean().transpose();
  m.cov = Y.transpose() * Y / T;
  const MatrixXd D = Y.bottomRows(Y.rows() - 1) - Y.topRows(Y.rows() - 1);
  m.delta = D.colwise().squaredNorm().transpose() / (T - 1.0);
  return m;
}

}  // namespace

TEST_CASE("SFA recovers a slow source hidden among fast ones", "[sfa]") {
  const MatrixXd S = sources(3000, 6, 11);
  const MatrixXd X = mixture(S, 12);
  SfaOptions o;
  o.out_dim = 3;
  const SfaModel model = fit_sfa(X, o);
  const MatrixXd Y = model.transform(X);
  REQUIRE(Y.rows() == 3000);
  REQUIRE(Y.cols() == 3);
  CHECK(abs_corr(Y.col(0), S.col(0)) > 0.99);
  CHECK(model.dropped_dimensions() == 0);
}

TEST_CASE("SFA outputs meet (7.2)-(7.4) and are ordered by Delta", "[sfa]") {
  const MatrixXd X = mixture(sources(2000, 8, 21), 22);
  SfaOptions o;
  o.out_dim = 8;
  const SfaModel model = fit_sfa(X, o);
  const MatrixXd Y = model.transform(X);
  const Measured m = measure(Y);
  CHECK(m.mean.cwiseAbs().maxCoeff() < 1e-9);                                       // (7.2)
  CHECK((m.cov - MatrixXd::Identity(8, 8)).cwiseAbs().maxCoeff() < 1e-9);           // (7.3), (7.4)
  for (Index i = 1; i < 8; ++i) CHECK(model.delta()(i) >= model.delta()(i - 1));  // order
  CHECK((m.delta - model.delta()).cwiseAbs().maxCoeff() < 1e-9 * m.delta.maxCoeff());
}

TEST_CASE("SFA Delta values equal the generalised eigenvalues of (7.5)", "[sfa]") {
  const MatrixXd X = mixture(sources(1500, 5, 31), 32);
  // Independent construction: standardise, then A and B directly, then Eigen's solver.
  const VectorXd mu = X.colwise().mean().transpose();
  MatrixXd Xs = X.rowwise() - mu.transpose();
  const VectorXd sd = (Xs.colwise().squaredNorm() / 1500.0).cwiseSqrt().transpose();
  Xs = Xs * sd.cwiseInverse().asDiagonal();
  const MatrixXd B = Xs.transpose() * Xs / 1500.0;
  const MatrixXd D = Xs.bottomRows(1499) - Xs.topRows(1499);
  const MatrixXd A = D.transpose() * D / 1499.0;
  Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> ges(A, B);
  SfaOptions o;
  o.out_dim = 5;
  const SfaModel model = fit_sfa(X, o);
  CHECK((model.delta() - ges.eigenvalues()).cwiseAbs().maxCoeff() < 1e-10);
  CHECK((model.mean() - mu).cwiseAbs().maxCoeff() < 1e-10);
  CHECK((model.scale() - sd).cwiseAbs().maxCoeff() < 1e-10);
  // Each weight vector spans the same line as the solver's eigenvector.
  for (Index i = 0; i < 5; ++i) {
    const VectorXd a = model.weights().col(i), b = ges.eigenvectors().col(i);
    CHECK(std::abs(a.dot(b)) / (a.norm() * b.norm()) > 1 - 1e-9);
  }
}

TEST_CASE("SFA sums do not depend on block sizes nor on the thread count", "[sfa][threads]") {
  // More rows than one internal chunk (8192), so chunk boundaries are crossed.
  const MatrixXd X = mixture(sources(9000, 12, 41), 42);
  SfaOptions o;
  o.out_dim = 4;
  set_thread_count(1);
  const SfaModel one = fit_sfa(X, o);
  const MatrixXd Y1 = one.transform(X);
  set_thread_count(2);
  const SfaModel two = fit_sfa(X, o);
  const MatrixXd Y2 = two.transform(X);
  SfaAccumulator acc(12);
  for (Index r = 0; r < 9000; r += 777) acc.add(X.middleRows(r, std::min<Index>(777, 9000 - r)));
  const SfaModel blocks = acc.fit(o);
  set_thread_count(0);
  REQUIRE(one.weights() == two.weights());
  REQUIRE(one.delta() == two.delta());
  REQUIRE(Y1 == Y2);
  REQUIRE(blocks.weights() == one.weights());
  REQUIRE(blocks.mean() == one.mean());
}

TEST_CASE("SFA over segments takes no difference across a segment break", "[sfa]") {
  // Two pieces of one series with the middle cut out (as a cross-validation fold leaves it).
  const MatrixXd X = mixture(sources(9500, 5, 45), 46);
  const auto first = X.topRows(3000), second = X.bottomRows(4000);
  // Independent construction: B over the 7,000 rows, A over the 2,999 + 3,999 differences
  // inside the pieces, then Eigen's generalised solver.
  MatrixXd both(7000, 5);
  both << first, second;
  const VectorXd mu = both.colwise().mean().transpose();
  MatrixXd Xs = both.rowwise() - mu.transpose();
  const VectorXd sd = (Xs.colwise().squaredNorm() / 7000.0).cwiseSqrt().transpose();
  Xs = Xs * sd.cwiseInverse().asDiagonal();
  MatrixXd D(6998, 5);
  D << Xs.block(1, 0, 2999, 5) - Xs.topRows(2999), Xs.bottomRows(3999) - Xs.block(3000, 0, 3999, 5);
  const MatrixXd A = D.transpose() * D / 6998.0, B = Xs.transpose() * Xs / 7000.0;
  Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> ges(A, B);

  SfaOptions o;
  o.out_dim = 5;
  SfaAccumulator acc(5);
  acc.start_segment();  // before any row: no effect
  acc.add(first);
  acc.start_segment();
  acc.start_segment();  // twice: still one break
  acc.add(second);
  CHECK(acc.samples() == 7000);
  CHECK(acc.differences() == 6998);
  const SfaModel model = acc.fit(o);
  CHECK((model.delta() - ges.eigenvalues()).cwiseAbs().maxCoeff() < 1e-10);
  CHECK((model.mean() - mu).cwiseAbs().maxCoeff() < 1e-10);

  // The plain concatenation differs (one spurious difference across the gap)...
  const SfaModel joined = fit_sfa(both, o);
  CHECK((joined.delta() - model.delta()).cwiseAbs().maxCoeff() > 1e-8);
  // ... and the same segments cut into other blocks give the same sums.
  SfaAccumulator blocks(5);
  for (Index r = 0; r < 3000; r += 999) blocks.add(first.middleRows(r, std::min<Index>(999, 3000 - r)));
  blocks.start_segment();
  for (Index r = 0; r < 4000; r += 1234) blocks.add(second.middleRows(r, std::min<Index>(1234, 4000 - r)));
  const SfaModel again = blocks.fit(o);
  CHECK((again.delta() - model.delta()).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((again.weights() - model.weights()).cwiseAbs().maxCoeff() < 1e-9);

  // Segments of one row each hold no difference at all.
  SfaAccumulator single(5);
  single.add(first.topRows(1));
  single.start_segment();
  single.add(first.middleRows(1, 1));
  CHECK(single.differences() == 0);
  CHECK_THROWS_WITH(single.fit(o), Catch::Contains("at least one difference"));
}

TEST_CASE("SFA with a singular B drops the degenerate direction and stays finite", "[sfa]") {
  MatrixXd X = mixture(sources(1200, 5, 51), 52);
  SECTION("duplicated column") {
    X.conservativeResize(Eigen::NoChange, 6);
    X.col(5) = X.col(2);
    SfaOptions o;
    o.out_dim = 5;
    const SfaModel model = fit_sfa(X, o);
    CHECK(model.dropped_dimensions() == 1);
    const MatrixXd Y = model.transform(X);
    REQUIRE(Y.allFinite());
    const Measured m = measure(Y);
    CHECK((m.cov - MatrixXd::Identity(5, 5)).cwiseAbs().maxCoeff() < 1e-8);
    o.out_dim = 6;  // more outputs than non-degenerate directions
    CHECK_THROWS_AS(fit_sfa(X, o), NumericalError);
  }
  SECTION("constant column") {
    X.col(3).setConstant(2.5);
    SfaOptions o;
    o.out_dim = 4;
    const SfaModel model = fit_sfa(X, o);
    CHECK(model.dropped_dimensions() == 1);
    CHECK(model.scale()(3) == 1.0);
    CHECK(model.transform(X).allFinite());
  }
}

TEST_CASE("SFA rejects bad input and options", "[sfa][errors]") {
  const MatrixXd X = mixture(sources(300, 4, 61), 62);
  SfaOptions o;
  o.out_dim = 2;
  CHECK_NOTHROW(o.validate());
  SfaOptions bad = o;
  bad.out_dim = 0;
  CHECK_THROWS_AS(bad.validate(), InvalidArgument);
  bad = o;
  bad.relative_cutoff = 1.5;
  CHECK_THROWS_AS(bad.validate(), InvalidArgument);
  bad = o;
  bad.relative_cutoff = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(bad.validate(), InvalidArgument);
  bad = o;
  bad.out_dim = 5;  // more than 4 inputs
  CHECK_THROWS_AS(fit_sfa(X, bad), InvalidArgument);
  CHECK_THROWS_AS(fit_sfa(X.topRows(1), o), InvalidArgument);
  CHECK_THROWS_AS(SfaAccumulator(0), InvalidArgument);
  MatrixXd nan = X;
  nan(17, 2) = std::numeric_limits<double>::quiet_NaN();
  SfaAccumulator acc(4);
  acc.add(X.topRows(10));
  CHECK_THROWS_WITH(acc.add(nan.middleRows(10, 20)), Catch::Contains("row 17, column 2"));
  CHECK(acc.samples() == 10);
  CHECK_THROWS_AS(acc.add(MatrixXd::Zero(3, 5)), InvalidArgument);
  const SfaModel model = fit_sfa(X, o);
  CHECK_THROWS_AS(model.transform(MatrixXd::Zero(3, 5)), InvalidArgument);
  CHECK_THROWS_AS(SfaModel(VectorXd::Zero(3), VectorXd::Ones(3), MatrixXd::Zero(4, 2), VectorXd::Zero(2)),
                  InvalidArgument);
  CHECK_THROWS_AS(SfaModel(VectorXd::Zero(4), VectorXd::Zero(4), MatrixXd::Zero(4, 2), VectorXd::Zero(2)),
                  InvalidArgument);
}

TEST_CASE("A rebuilt SfaModel transforms like the trained one", "[sfa]") {
  const MatrixXd X = mixture(sources(500, 4, 71), 72);
  SfaOptions o;
  o.out_dim = 2;
  const SfaModel model = fit_sfa(X, o);
  const SfaModel copy(model.mean(), model.scale(), model.weights(), model.delta(), model.dropped_dimensions());
  const MatrixXd Xnew = X.topRows(50) * 1.1;
  const MatrixXd expected =
      ((Xnew.rowwise() - model.mean().transpose()) * model.scale().cwiseInverse().asDiagonal()) * model.weights();
  CHECK((copy.transform(Xnew) - expected).cwiseAbs().maxCoeff() < 1e-10);
  // A long series: the output buffer (9.6 MB) is large enough to be advised huge pages.
  const MatrixXd Xlong = mixture(sources(600'000, 4, 73), 74);
  const MatrixXd long_expected =
      ((Xlong.rowwise() - model.mean().transpose()) * model.scale().cwiseInverse().asDiagonal()) * model.weights();
  REQUIRE(Xlong.rows() * 2 * 8 >= 4 * (1 << 21));
  CHECK((copy.transform(Xlong) - long_expected).cwiseAbs().maxCoeff() < 1e-10);
}

}  // namespace rcnav_test_kernels_sfa
