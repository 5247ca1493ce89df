// Mackey-Glass 84 steps ahead with a 500-unit ESN: the C++ twin of docs/python.md's example
// (same spec and seed). Built and run by the test suite (tests/CMakeLists.txt).
#include <cmath>
#include <cstdio>

#include "rcnav/engine/datasets.hpp"
#include "rcnav/engine/esn.hpp"
#include "rcnav/engine/readout.hpp"

int main() {
  using namespace rcnav;
  const Index horizon = 84, train = 3000;
  const VectorXd s = (engine::mackey_glass(5000).array() - 1.0).tanh();  // into (-1, 1)
  const Index T = s.size() - horizon;
  const MatrixXd U = s.head(T), Y = s.segment(horizon, T);  // x(t) -> x(t + 84)

  engine::ReservoirSpec spec;
  spec.size = 500;
  spec.spectral_radius = 1.25;
  spec.leak = 0.3;
  spec.input_scaling = 1.0;
  spec.bias = true;
  spec.bias_scaling = 0.2;
  spec.ridge = 1e-8;
  spec.warmup = 200;
  spec.seed = 1;
  engine::Esn esn = engine::Esn::generate(spec, 1, 1);
  engine::train(esn, MatrixXd(U.topRows(train)), MatrixXd(Y.topRows(train)));

  const MatrixXd P = engine::predict(esn, U);  // one run over the series; test rows 3000 on
  const Eigen::ArrayXd err = P.col(0).tail(T - train).array() - Y.col(0).tail(T - train).array();
  const Eigen::ArrayXd y = Y.col(0).tail(T - train).array();
  const double nrmse = std::sqrt(err.square().mean()) / std::sqrt((y - y.mean()).square().mean());
  std::printf("NRMSE %.3f\n", nrmse);
  return nrmse < 0.04 ? 0 : 1;
}
