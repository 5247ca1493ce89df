// Jaeger's short-term memory capacity MC = sum_k r^2(u[t-k], y_k[t]) of a (near-)linear
// reservoir. Theory (Jaeger 2002): MC <= n_r for any network with i.i.d. input, and a linear
// network with an orthogonal W scaled to rho close to 1 approaches n_r (here 40 delays are
// scored; what is left after 40 steps, rho^40 = 0.13 of the amplitude, is lost). The tiny input scaling
// keeps tanh in its linear range (|x| ~ 1e-3, so tanh(x) = x (1 - 3e-7)).
#include <catch2/catch.hpp>

#include <Eigen/QR>

#include "rcnav/engine/esn.hpp"
#include "rcnav/engine/readout.hpp"
#include "rcnav/kernels/random.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_engine_memory_capacity {

using namespace rcnav;
using namespace rcnav::engine;

namespace {

constexpr Index kUnits = 20;
constexpr Index kDelays = 2 * kUnits;
constexpr Index kWarmup = 100;

MatrixXd uniform_input(Index rows, std::uint64_t seed) {
  Rng rng(seed);
  MatrixXd u(rows, 1);
  for (Index t = 0; t < rows; ++t) u(t, 0) = rng.uniform(-1.0, 1.0);
  return u;
}

// Column k: u[t - k] (0 before the start; those rows fall in the warm-up).
MatrixXd delayed(const MatrixXd& u) {
  MatrixXd y = MatrixXd::Zero(u.rows(), kDelays);
  for (Index k = 0; k < kDelays; ++k)
    y.col(k).tail(u.rows() - k) = u.col(0).head(u.rows() - k);
  return y;
}

double squared_correlation(const VectorXd& a, const VectorXd& b) {
  const VectorXd da = a.array() - a.mean(), db = b.array() - b.mean();
  const double c = da.dot(db);
  return c * c / (da.squaredNorm() * db.squaredNorm());
}

double memory_capacity(double rho) {
  Rng rng(42);
  MatrixXd G(kUnits, kUnits);
  for (Index i = 0; i < G.size(); ++i) G.data()[i] = rng.normal();
  const MatrixXd Q = Eigen::HouseholderQR<MatrixXd>(G).householderQ();
  MatrixXd win(kUnits, 1);
  for (Index i = 0; i < kUnits; ++i) win(i, 0) = 1e-4 * rng.normal();

  ReservoirSpec spec;
  spec.warmup = kWarmup;
  // Almost least squares: 1e-14 against Gram diagonals ~ 6e-4, only to keep W = 0 (where all
  // units see the same input: rank 2) solvable.
  spec.ridge = 1e-14;
  spec.readout_input = false;
  ExternalWeights w;
  w.W = kernels::ReservoirMatrix<double>::from_dense(rho * Q);
  w.Win = kernels::ReservoirMatrix<double>::from_dense(win);
  Esn esn = Esn::from_weights(spec, w, kDelays);

  const MatrixXd u_train = uniform_input(6000, 1), u_test = uniform_input(3000, 2);
  train(esn, u_train, delayed(u_train));
  const MatrixXd y = predict(esn, u_test).bottomRows(3000 - kWarmup);
  const MatrixXd target = delayed(u_test).bottomRows(3000 - kWarmup);
  double mc = 0.0;
  for (Index k = 0; k < kDelays; ++k) mc += squared_correlation(y.col(k), target.col(k));
  return mc;
}

}  // namespace

TEST_CASE("memory capacity of a linear orthogonal reservoir is close to, and at most, n_r", "[memory]") {
  const double mc = memory_capacity(0.95);
  INFO("MC = " << mc);
  // Upper bound n_r; the slack covers the chance correlation of 40 delays on 2,900 test rows
  // (each r^2 ~ 1/2900 when the true r^2 is 0).
  CHECK(mc <= kUnits + 0.1);
  CHECK(mc >= 0.8 * kUnits);
  // Without recurrence (W = 0) only the current input is recoverable: MC = 1 (delay 0).
  const double memoryless = memory_capacity(0.0);
  INFO("MC(W = 0) = " << memoryless);
  CHECK(memoryless == Approx(1.0).margin(0.05));
}

}  // namespace rcnav_test_engine_memory_capacity
