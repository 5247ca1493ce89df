// rcnav ica: FastICA (7.7)-(7.15) of a time series (e.g. the output of 'rcnav sfa'): centring,
// PCA whitening, fixed-point iteration, units ordered by kurtosis (highest first).
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "common.hpp"
#include "rcnav/kernels/fastica.hpp"

namespace rcnav::cli {

namespace {

struct IcaArgs {
  std::string in, out, fun = "pow3", decorrelation = "symmetric", save_model;
  long long components = 0, max_iter = kernels::FastIcaOptions{}.max_iterations;
  unsigned long long seed = 0;
  double tol = kernels::FastIcaOptions{}.tolerance;
};

// The model as .npy files in DIR: mean (n,), unmixing (K, n), kurtosis (K,).
void save_model(const std::string& dir, const kernels::FastIcaModel& model) {
  save_model_parts("--save-model", dir, {{"mean", vector_array(model.mean())},
                                         {"unmixing", npy::from_matrix(model.unmixing())},
                                         {"kurtosis", vector_array(model.kurtosis())}});
}

void ica(const IcaArgs& a) {
  require_output_folder("--out", a.out);
  if (!a.save_model.empty()) require_model_folder("--save-model", a.save_model);
  kernels::FastIcaOptions options;
  try {
    options.fun = kernels::ica_nonlinearity_from_name(a.fun);
  } catch (const InvalidArgument&) {
    throw ArgumentError("--fun", a.fun, "must be pow3 or gauss");
  }
  try {
    options.decorrelation = kernels::ica_decorrelation_from_name(a.decorrelation);
  } catch (const InvalidArgument&) {
    throw ArgumentError("--decorrelation", a.decorrelation, "must be symmetric or deflation");
  }
  if (a.components < 1) throw ArgumentError("--components", std::to_string(a.components), "must be >= 1");
  if (!(a.tol > 0.0) || !std::isfinite(a.tol)) throw ArgumentError("--tol", number_text(a.tol), "must be > 0");
  if (a.max_iter < 1 || a.max_iter > 1000000000)
    throw ArgumentError("--max-iter", std::to_string(a.max_iter), "must be in [1, 1e9]");
  options.components = static_cast<Index>(a.components);
  options.tolerance = a.tol;
  options.max_iterations = static_cast<int>(a.max_iter);
  options.seed = a.seed;

  const MatrixXd X = load_matrix_argument("--in", a.in);  // converted while read: one copy
  if (X.rows() < 2) throw ArgumentError("--in", a.in, fmt::format("has {} rows; FastICA needs at least 2", X.rows()));
  if (options.components > X.cols())
    throw ArgumentError("--components", std::to_string(a.components),
                        fmt::format("exceeds the {} columns of --in", X.cols()));

  const auto fit_start = std::chrono::steady_clock::now();  // the fit alone, not file I/O
  const kernels::FastIcaModel model = kernels::fit_fastica(X, options);
  const double fit_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - fit_start).count();
  // The model first, --out last: a failed --save-model leaves an existing --out untouched.
  const MatrixXd Y = model.transform(X);
  if (!a.save_model.empty()) save_model(a.save_model, model);
  save_matrix_argument("--out", a.out, Y);
  std::cout << fmt::format("ica: {} rows, {} inputs, {} components, fun {}, {} decorrelation, iterations: {}, "
                           "converged: {}, kurtosis [{} .. {}], fit {:.3f} s\n",
                           X.rows(), X.cols(), model.outputs(), a.fun, a.decorrelation, model.iterations(),
                           model.converged() ? "yes" : "no", number_text(model.kurtosis()(0)),
                           number_text(model.kurtosis()(model.outputs() - 1)), fit_s);
  if (!model.converged())
    std::cerr << fmt::format("rcnav ica: warning: not converged to --tol {} within --max-iter {}\n",
                             number_text(a.tol), a.max_iter);
}

}  // namespace

Command add_ica(CLI::App& root) {
  auto args = std::make_shared<IcaArgs>();
  CLI::App* app = root.add_subcommand("ica", "FastICA of a series (rows = samples), units ordered by kurtosis");
  app->footer(
      "Output: (T, K) independent components, unit variance, highest kurtosis (7.15) first, signs with\n"
      "positive skew. --save-model DIR writes mean.npy (n,), unmixing.npy (K, n), kurtosis.npy (K,):\n"
      "S = (X - mean) @ unmixing.T.");
  app->add_option("--in", args->in, "input series Y (T, n), e.g. from 'rcnav sfa'")->required();
  app->add_option("--components", args->components, "number of components K (1 <= K <= n)")->required();
  app->add_option("--fun", args->fun, "nonlinearity: pow3 (g = u^3) or gauss (g = u exp(-u^2/2))")
      ->capture_default_str();
  app->add_option("--decorrelation", args->decorrelation, "symmetric or deflation")->capture_default_str();
  app->add_option("--seed", args->seed, "seed of the random initial unmixing matrix")->check(non_negative_integer())->capture_default_str();
  app->add_option("--tol", args->tol, "convergence tolerance on |<w+, w>| - 1")->capture_default_str();
  app->add_option("--max-iter", args->max_iter, "iteration cap (per unit with deflation)")->capture_default_str();
  app->add_option("--out", args->out, "output components (.npy)")->required();
  app->add_option("--save-model", args->save_model, "folder for the trained model (created if missing)");
  return {app, [args] { ica(*args); }};
}

}  // namespace rcnav::cli
