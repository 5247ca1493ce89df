// Esn::generate: spectral radius, exact connection fractions, determinism, distributions.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>

#include "rcnav/engine/esn.hpp"
#include "rcnav/kernels/error.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_engine_generation {

using namespace rcnav;
using namespace rcnav::engine;

namespace {

double exact_radius(const MatrixXd& W) { return W.eigenvalues().cwiseAbs().maxCoeff(); }

Index nonzeros(const MatrixXd& m) { return (m.array() != 0.0).count(); }

}  // namespace

TEST_CASE("W has the requested spectral radius and connection fraction", "[generate]") {
  for (double fraction : {1.0, 0.3, 0.05}) {
    ReservoirSpec s;
    s.size = 60;
    s.reservoir_fraction = fraction;
    s.spectral_radius = 0.9;
    s.seed = 7;
    const Esn esn = Esn::generate(s, 3, 2);
    const MatrixXd W = esn.op().W.to_dense();
    INFO("fraction " << fraction);
    CHECK(exact_radius(W) == Approx(0.9).epsilon(1e-8));
    CHECK(nonzeros(W) == std::llround(fraction * 60 * 60));
  }
}

TEST_CASE("input, feedback and bias fractions and scalings", "[generate]") {
  ReservoirSpec s;
  s.size = 50;
  s.input_fraction = 0.2;
  s.input_scaling = 0.5;
  s.distribution = WeightDistribution::Binary;
  s.feedback = true;
  s.feedback_fraction = 0.4;
  s.feedback_scaling = 0.25;
  s.bias = true;
  s.bias_fraction = 0.5;
  s.bias_scaling = 2.0;
  const Esn esn = Esn::generate(s, 4, 3);
  const MatrixXd Win = esn.op().Win.to_dense();
  const MatrixXd Wfb = esn.op().Wfb.to_dense();
  const VectorXd b = esn.op().bias;
  REQUIRE(Win.rows() == 50);
  REQUIRE(Win.cols() == 4);
  REQUIRE(Wfb.cols() == 3);
  CHECK(nonzeros(Win) == 40);  // 0.2 * 200
  CHECK(nonzeros(Wfb) == 60);  // 0.4 * 150
  CHECK(nonzeros(b) == 25);
  // Binary weights are exactly +-scaling.
  CHECK((Win.array() == 0.0 || Win.array().abs() == 0.5).all());
  CHECK((Wfb.array() == 0.0 || Wfb.array().abs() == 0.25).all());
  CHECK((b.array() == 0.0 || b.array().abs() == 2.0).all());
  // Both signs occur.
  CHECK((Win.array() > 0).count() > 5);
  CHECK((Win.array() < 0).count() > 5);
}

TEST_CASE("same seed gives an identical model, another seed a different one", "[generate]") {
  ReservoirSpec s;
  s.size = 40;
  s.bias = true;
  const Esn a = Esn::generate(s, 2, 1), b = Esn::generate(s, 2, 1);
  CHECK(a.op().W.to_dense() == b.op().W.to_dense());
  CHECK(a.op().Win.to_dense() == b.op().Win.to_dense());
  CHECK(a.op().bias == b.op().bias);
  s.seed = 2;
  const Esn c = Esn::generate(s, 2, 1);
  CHECK(a.op().W.to_dense() != c.op().W.to_dense());
  CHECK(a.op().Win.to_dense() != c.op().Win.to_dense());
}

TEST_CASE("Gaussian weights have mean 0 and variance scaling^2", "[generate]") {
  ReservoirSpec s;
  s.size = 200;
  s.input_fraction = 1.0;
  s.input_scaling = 3.0;
  const MatrixXd Win = Esn::generate(s, 50, 1).op().Win.to_dense();  // 10,000 draws
  const double mean = Win.mean();
  const double var = (Win.array() - mean).square().mean();
  CHECK(std::abs(mean) < 0.1);        // 4 standard errors of 3/sqrt(10^4) = 0.03
  CHECK(var == Approx(9.0).epsilon(0.06));
}

TEST_CASE("pools give per-unit leak rates, and spectral radius 0 gives W = 0", "[generate]") {
  ReservoirSpec s;
  s.size = 9;
  s.pools = {{1.0 / 3, 0, 0.1}, {1.0 / 3, 0, 0.5}, {1.0 / 3, 0, 1.0}};
  s.spectral_radius = 0.0;
  const Esn esn = Esn::generate(s, 1, 1);
  REQUIRE(esn.op().leak.size() == 9);
  CHECK(esn.op().leak(0) == 0.1);
  CHECK(esn.op().leak(4) == 0.5);
  CHECK(esn.op().leak(8) == 1.0);
  CHECK(esn.op().W.to_dense().isZero());
}

TEST_CASE("from_weights checks shapes and sets sizes from the weights", "[generate]") {
  ReservoirSpec s;
  ExternalWeights w;
  w.W = kernels::ReservoirMatrix<double>::from_dense(MatrixXd::Identity(5, 5) * 0.5);
  w.Win = kernels::ReservoirMatrix<double>::from_dense(MatrixXd::Ones(5, 2));
  w.bias = VectorXd::Ones(5);
  const Esn esn = Esn::from_weights(s, w, 3);
  CHECK(esn.size() == 5);
  CHECK(esn.inputs() == 2);
  CHECK(esn.outputs() == 3);
  CHECK(esn.spec().size == 5);
  CHECK(esn.spec().bias);
  CHECK_FALSE(esn.has_feedback());
  ExternalWeights bad = w;
  bad.bias = VectorXd::Ones(4);
  CHECK_THROWS_AS(Esn::from_weights(s, bad, 3), InvalidArgument);
  bad = w;
  bad.Wfb = kernels::ReservoirMatrix<double>::from_dense(MatrixXd::Ones(5, 2));
  CHECK_THROWS_AS(Esn::from_weights(s, bad, 3), InvalidArgument);  // Wfb needs 3 columns
}

TEST_CASE("float precision builds a float operator equal to the rounded double one", "[generate]") {
  ReservoirSpec s;
  s.size = 20;
  s.precision = Precision::Float;
  const Esn esn = Esn::generate(s, 2, 1);
  CHECK(esn.op_float().W.to_dense() == esn.op().W.to_dense().cast<float>().cast<double>());
  s.precision = Precision::Double;
  CHECK_THROWS_AS(Esn::generate(s, 2, 1).op_float(), InvalidArgument);
}

}  // namespace rcnav_test_engine_generation
