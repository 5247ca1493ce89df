// A researcher's program linked against an installed rcnav: build a reservoir, harvest it on a
// sine wave, train a ridge readout for one-step-ahead prediction, check the fit.
#include <cmath>
#include <cstdio>

#include <rcnav/engine/esn.hpp>
#include <rcnav/engine/metrics.hpp>
#include <rcnav/engine/readout.hpp>

int main() {
  rcnav::engine::ReservoirSpec spec;
  spec.size = 50;
  spec.spectral_radius = 0.9;
  spec.input_scaling = 0.5;
  spec.warmup = 50;
  spec.seed = 7;
  const int T = 1000;
  rcnav::MatrixXd u(T, 1), y(T, 1);
  for (int t = 0; t < T; ++t) {
    u(t, 0) = std::sin(0.2 * t);
    y(t, 0) = std::sin(0.2 * (t + 1));
  }
  auto esn = rcnav::engine::Esn::generate(spec, 1, 1);
  rcnav::engine::train(esn, u, y);
  const rcnav::MatrixXd prediction = rcnav::engine::predict(esn, u);
  double se = 0, var = 0, mean = y.bottomRows(T - 100).mean();
  for (int t = 100; t < T; ++t) {
    se += std::pow(prediction(t, 0) - y(t, 0), 2);
    var += std::pow(y(t, 0) - mean, 2);
  }
  const double nmse = se / var;
  std::printf("consumer: NMSE %.3g\n", nmse);
  if (!(nmse < 1e-2)) return 1;
  std::printf("consumer: ok\n");
  return 0;
}
