// rcnav demo: the quick end-to-end job. Generates an echo state network (engine), drives it
// with a Mackey-Glass series (or a sum of sines), trains a ridge readout for one-step-ahead
// prediction on the first part and prints the test NMSE (2.25) on the rest.
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>
#include <string>

#include <fmt/format.h>

#include "common.hpp"
#include "rcnav/engine/datasets.hpp"
#include "rcnav/engine/esn.hpp"
#include "rcnav/engine/metrics.hpp"
#include "rcnav/engine/reservoir_spec.hpp"
#include "rcnav/kernels/ridge.hpp"

namespace rcnav::cli {

namespace {

struct DemoArgs {
  std::string task = "mackey-glass";
  long long size = 100;
  long long train = 2000;
  long long test = 1000;
  std::uint64_t seed = 1;
};

constexpr double kGoodFit = 0.05;  // the demo fails (exit 3) above this test NMSE

// Mackey-Glass (tau = 17, engine/datasets.hpp) sampled once per time unit after a transient
// of 500 samples.
VectorXd mackey_glass(Index samples) {
  constexpr Index transient = 500;
  return engine::mackey_glass(samples + transient + 1).tail(samples);
}

// Three incommensurate sines.
VectorXd sines(Index samples) {
  VectorXd out(samples);
  for (Index t = 0; t < samples; ++t) {
    const double n = static_cast<double>(t);
    out(t) = 0.5 * std::sin(0.2 * n) + 0.3 * std::sin(0.0311 * n * std::numbers::pi) + 0.2 * std::sin(0.5 * n + 1);
  }
  return out;
}

void demo(const DemoArgs& a) {
  if (a.task != "mackey-glass" && a.task != "sines")
    throw ArgumentError("--task", a.task, "must be 'mackey-glass' or 'sines'");
  if (a.size < 1 || a.size > 5000) throw ArgumentError("--size", std::to_string(a.size), "must be in [1, 5000]");
  engine::ReservoirSpec spec;
  if (a.train < spec.warmup + 10)
    throw ArgumentError("--train", std::to_string(a.train), fmt::format("must be >= {}", spec.warmup + 10));
  if (a.test < 10) throw ArgumentError("--test", std::to_string(a.test), "must be >= 10");

  const auto start = std::chrono::steady_clock::now();
  const Index T = static_cast<Index>(a.train + a.test);
  const VectorXd series = a.task == "sines" ? sines(T + 1) : mackey_glass(T + 1);
  // Centre and scale the input so that tanh units work in their sensitive range.
  const double mean = series.mean();
  const double scale = std::sqrt((series.array() - mean).square().mean());
  const MatrixXd u = ((series.head(T).array() - mean) / scale).matrix();
  const MatrixXd target = ((series.tail(T).array() - mean) / scale).matrix();  // u one step ahead

  spec.size = static_cast<Index>(a.size);
  spec.spectral_radius = 0.9;
  spec.input_fraction = 1.0;
  spec.input_scaling = 0.5;
  spec.bias = true;
  spec.bias_scaling = 0.2;
  spec.ridge = 1e-8;
  spec.seed = a.seed;
  const engine::Esn esn = engine::Esn::generate(spec, 1, 1);

  // One run over the whole series; z = (x, u, 1). Fit on the training rows after the
  // warm-up, test on the following rows of the same run.
  engine::HarvestOptions harvest_options;
  harvest_options.extended = true;
  const MatrixXd z = engine::harvest(esn, u, MatrixXd(), harvest_options);
  const Index n_train = static_cast<Index>(a.train), warm = spec.warmup;
  kernels::RidgeOptions ridge;
  ridge.lambda = spec.ridge;
  ridge.unpenalized = {z.cols() - 1};  // the constant column of z
  const MatrixXd Wout = kernels::ridge_fit(z.middleRows(warm, n_train - warm), target.middleRows(warm, n_train - warm), ridge);
  const MatrixXd prediction = z.bottomRows(a.test) * Wout;
  const double train_nmse = engine::mean_nmse(z.middleRows(warm, n_train - warm) * Wout, target.middleRows(warm, n_train - warm));
  const double test_nmse = engine::mean_nmse(prediction, target.bottomRows(a.test));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::cout << fmt::format(
      "rcnav demo: {} one-step-ahead prediction\n"
      "  reservoir: n_r = {}, spectral radius {}, input scaling {}, bias, seed {}\n"
      "  readout:   ridge lambda {}, z = (x, u, 1), {} training rows after {} warm-up rows\n"
      "  train NMSE {:.3e}\n"
      "  test NMSE  {:.3e} on {} steps  ({})\n"
      "  {:.2f} s\n",
      a.task, spec.size, spec.spectral_radius, spec.input_scaling, a.seed, spec.ridge, n_train - warm, warm,
      train_nmse, test_nmse, a.test, test_nmse < kGoodFit ? "good fit" : "POOR FIT", seconds);
  if (!(test_nmse < kGoodFit))
    throw NumericalError(fmt::format("test NMSE {:.3e} is not below {}: the reservoir did not learn the task", test_nmse,
                                     kGoodFit));
}

}  // namespace

Command add_demo(CLI::App& root) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* app = root.add_subcommand("demo", "quick end-to-end check: train an ESN to predict a time series");
  app->footer("Prints the test NMSE; exits with code 3 if it is not below 0.05.");
  app->add_option("--task", args->task, "'mackey-glass' (tau = 17) or 'sines'")->capture_default_str();
  app->add_option("--size", args->size, "reservoir units n_r")->capture_default_str();
  app->add_option("--train", args->train, "training steps (the first 100 are warm-up)")->capture_default_str();
  app->add_option("--test", args->test, "test steps")->capture_default_str();
  app->add_option("--seed", args->seed, "seed of the reservoir weights")->check(non_negative_integer())->capture_default_str();
  return {app, [args] { demo(*args); }};
}

}  // namespace rcnav::cli
