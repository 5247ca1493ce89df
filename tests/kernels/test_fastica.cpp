// FastICA (7.7)-(7.15). Independent truths: known independent non-Gaussian sources (uniform,
// Laplace, a square wave, sparse bursts) in a random mixture, recovered up to permutation and
// sign; output moments measured directly; kurtosis recomputed from the outputs.
#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <vector>

#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/fastica.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/threading.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_kernels_fastica {

using namespace rcnav;
using namespace rcnav::kernels;

namespace {

// Four independent, non-Gaussian, zero-mean sources.
MatrixXd sources(Index T, std::uint64_t seed) {
  Rng rng(seed);
  MatrixXd S(T, 4);
  for (Index t = 0; t < T; ++t) {
    S(t, 0) = rng.uniform(-1.0, 1.0);                                          // uniform
    const double u = rng.uniform() - 0.5;
    S(t, 1) = (u < 0 ? 1.0 : -1.0) * std::log(1.0 - 2.0 * std::abs(u) + 1e-300);  // Laplace
    S(t, 2) = ((t / 37) % 2 == 0) ? 1.0 : -1.0;                                // square wave
    S(t, 3) = rng.uniform() < 0.2 ? rng.normal() * 2.0 : 0.0;                  // sparse bursts
  }
  return S;
}

MatrixXd mix(const MatrixXd& S, Index observed, std::uint64_t seed) {
  Rng rng(seed);
  MatrixXd A(observed, S.cols());
  for (Index i = 0; i < A.rows(); ++i)
    for (Index j = 0; j < A.cols(); ++j) A(i, j) = rng.normal();
  MatrixXd X = S * A.transpose();
  X.rowwise() += Eigen::RowVectorXd::LinSpaced(observed, -2.0, 4.0);
  return X;
}

double corr(const VectorXd& a, const VectorXd& b) {
  const VectorXd ca = a.array() - a.mean(), cb = b.array() - b.mean();
  return ca.dot(cb) / (ca.norm() * cb.norm());
}

// For every source, the output with the largest |corr|; each output used once.
std::vector<double> matched_abs_corr(const MatrixXd& S, const MatrixXd& Y) {
  std::vector<double> best(static_cast<std::size_t>(S.cols()), 0.0);
  std::vector<bool> used(static_cast<std::size_t>(Y.cols()), false);
  for (Index i = 0; i < S.cols(); ++i) {
    Index at = -1;
    double top = -1.0;
    for (Index j = 0; j < Y.cols(); ++j) {
      const double c = std::abs(corr(S.col(i), Y.col(j)));
      if (!used[static_cast<std::size_t>(j)] && c > top) top = c, at = j;
    }
    used[static_cast<std::size_t>(at)] = true;
    best[static_cast<std::size_t>(i)] = top;
  }
  return best;
}

}  // namespace

TEST_CASE("FastICA recovers independent sources from a random mixture", "[fastica]") {
  const MatrixXd S = sources(20000, 1);
  const MatrixXd X = mix(S, 4, 2);
  const auto fun = GENERATE(IcaNonlinearity::pow3, IcaNonlinearity::gauss);
  const auto dec = GENERATE(IcaDecorrelation::symmetric, IcaDecorrelation::deflation);
  INFO(to_string(fun) << ", " << to_string(dec));
  FastIcaOptions o;
  o.components = 4;
  o.fun = fun;
  o.decorrelation = dec;
  o.seed = 7;
  const FastIcaModel model = fit_fastica(X, o);
  CHECK(model.converged());
  CHECK(model.iterations() >= 1);
  CHECK(model.iterations() < o.max_iterations);
  const MatrixXd Y = model.transform(X);
  for (double c : matched_abs_corr(S, Y)) CHECK(c > 0.99);

  // Outputs: zero mean, unit variance, uncorrelated; kurtosis (7.15) descending, third moment >= 0.
  const double T = static_cast<double>(Y.rows());
  CHECK(Y.colwise().mean().cwiseAbs().maxCoeff() < 1e-9);
  CHECK((Y.transpose() * Y / T - MatrixXd::Identity(4, 4)).cwiseAbs().maxCoeff() < 1e-9);
  for (Index j = 0; j < 4; ++j) {
    const double m2 = Y.col(j).array().square().mean();
    const double kurt = Y.col(j).array().pow(4).mean() / (m2 * m2) - 3.0;
    CHECK(std::abs(kurt - model.kurtosis()(j)) < 1e-9);
    CHECK(Y.col(j).array().cube().mean() >= 0.0);
    if (j > 0) CHECK(model.kurtosis()(j) <= model.kurtosis()(j - 1));
  }
  // The sparse bursts (kurtosis about 12) come first, the square wave (-2) last.
  CHECK(std::abs(corr(Y.col(0), S.col(3))) > 0.99);
  CHECK(std::abs(corr(Y.col(3), S.col(2))) > 0.99);
}

TEST_CASE("FastICA reduces the dimension by PCA whitening", "[fastica]") {
  const MatrixXd S = sources(4000, 3);
  Rng rng(4);
  MatrixXd X = mix(S, 6, 5);
  for (Index i = 0; i < X.rows(); ++i)
    for (Index j = 0; j < X.cols(); ++j) X(i, j) += 1e-3 * rng.normal();
  FastIcaOptions o;
  o.components = 4;
  const FastIcaModel model = fit_fastica(X, o);
  REQUIRE(model.outputs() == 4);
  REQUIRE(model.inputs() == 6);
  for (double c : matched_abs_corr(S, model.transform(X))) CHECK(c > 0.99);
}

TEST_CASE("FastICA: same seed same result, any thread count, and seeds differ", "[fastica][threads]") {
  // More rows than kIcaChunkRows * kIcaGroups, so every group holds several chunks.
  const MatrixXd X = mix(sources(9000, 8), 4, 9);
  for (auto dec : {IcaDecorrelation::symmetric, IcaDecorrelation::deflation}) {
    FastIcaOptions o;
    o.components = 4;
    o.fun = IcaNonlinearity::gauss;
    o.decorrelation = dec;
    o.seed = 3;
    set_thread_count(1);
    const FastIcaModel a = fit_fastica(X, o);
    const MatrixXd Ya = a.transform(X);
    set_thread_count(2);
    const FastIcaModel b = fit_fastica(X, o);
    const MatrixXd Yb = b.transform(X);
    const FastIcaModel c = fit_fastica(X, o);
    o.seed = 4;
    const FastIcaModel d = fit_fastica(X, o);
    set_thread_count(0);
    REQUIRE(a.unmixing() == b.unmixing());
    REQUIRE(a.iterations() == b.iterations());
    REQUIRE(Ya == Yb);
    REQUIRE(b.unmixing() == c.unmixing());
    // Another start takes another path to the same sources (same order and signs).
    CHECK(d.unmixing() != a.unmixing());
    const MatrixXd Yd = d.transform(X);
    for (Index j = 0; j < 4; ++j) CHECK(corr(Yd.col(j), Ya.col(j)) > 0.99);
  }
}

TEST_CASE("FastICA depends on the values only, not on where they lie in memory", "[fastica]") {
  // The same rows as a block at an odd row offset of a larger matrix (unaligned columns with
  // an outer stride) and as a compact copy: bit-identical models. (Eigen's own column sums
  // round by address; a 1e-16 difference can send deflation to another local solution.)
  Rng rng(5);
  MatrixXd S(3000, 4), A(4, 4);
  for (Index j = 0; j < 4; ++j)
    for (Index t = 0; t < 3000; ++t) S(t, j) = j % 2 == 1 ? rng.uniform(-1.0, 1.0) : rng.normal() * rng.normal();
  for (Index i = 0; i < 4; ++i)
    for (Index j = 0; j < 4; ++j) A(i, j) = rng.normal();
  const MatrixXd big = S * A.transpose();
  const MatrixXd compact = big.middleRows(3, 2990);
  for (auto dec : {IcaDecorrelation::symmetric, IcaDecorrelation::deflation}) {
    FastIcaOptions o;
    o.components = 4;
    o.decorrelation = dec;
    o.seed = 3;
    const FastIcaModel a = fit_fastica(big.middleRows(3, 2990), o);
    const FastIcaModel b = fit_fastica(compact, o);
    REQUIRE(a.mean() == b.mean());
    REQUIRE(a.unmixing() == b.unmixing());
    REQUIRE(a.iterations() == b.iterations());
  }
}

TEST_CASE("FastICA reports non-convergence instead of failing", "[fastica]") {
  const MatrixXd X = mix(sources(2000, 10), 4, 11);
  FastIcaOptions o;
  o.components = 4;
  o.max_iterations = 1;
  o.tolerance = 1e-15;
  const FastIcaModel model = fit_fastica(X, o);
  CHECK_FALSE(model.converged());
  CHECK(model.iterations() == 1);
  CHECK(model.transform(X).allFinite());
}

TEST_CASE("FastICA rejects bad input and options", "[fastica][errors]") {
  const MatrixXd X = mix(sources(500, 12), 4, 13);
  FastIcaOptions o;
  o.components = 4;
  CHECK_NOTHROW(o.validate());
  FastIcaOptions bad = o;
  bad.components = 0;
  CHECK_THROWS_AS(bad.validate(), InvalidArgument);
  bad = o;
  bad.tolerance = 0.0;
  CHECK_THROWS_AS(bad.validate(), InvalidArgument);
  bad = o;
  bad.max_iterations = 0;
  CHECK_THROWS_AS(bad.validate(), InvalidArgument);
  bad = o;
  bad.components = 5;
  CHECK_THROWS_AS(fit_fastica(X, bad), InvalidArgument);
  CHECK_THROWS_AS(fit_fastica(X.topRows(1), o), InvalidArgument);
  MatrixXd nan = X;
  nan(3, 1) = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(fit_fastica(nan, o), Catch::Contains("X(3, 1)"));
  // Rank 3 data cannot give 4 components.
  MatrixXd low = X;
  low.col(3) = low.col(0) + low.col(1);
  CHECK_THROWS_AS(fit_fastica(low, o), NumericalError);
  CHECK(ica_nonlinearity_from_name("gauss") == IcaNonlinearity::gauss);
  CHECK_THROWS_AS(ica_nonlinearity_from_name("tanh"), InvalidArgument);
  CHECK(ica_decorrelation_from_name("deflation") == IcaDecorrelation::deflation);
  CHECK_THROWS_AS(ica_decorrelation_from_name("sym"), InvalidArgument);
  const FastIcaModel model = fit_fastica(X, o);
  CHECK_THROWS_AS(model.transform(MatrixXd::Zero(2, 3)), InvalidArgument);
}

}  // namespace rcnav_test_kernels_fastica
