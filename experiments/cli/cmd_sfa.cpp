// rcnav sfa: linear Slow Feature Analysis (7.1)-(7.6) of a time series: outputs ordered slowest
// first, zero mean and unit variance on the input. The file is converted to column-major while
// it is read (one copy of the input in memory), then streamed to the covariance sums.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "common.hpp"
#include "rcnav/kernels/sfa.hpp"

namespace rcnav::cli {

namespace {

struct SfaArgs {
  std::string in, out, save_model;
  long long out_dim = 0;
  double cutoff = kernels::SfaOptions{}.relative_cutoff;
};

// The model as .npy files in DIR: mean (n,), scale (n,), weights (n, K), delta (K,).
void save_model(const std::string& dir, const kernels::SfaModel& model) {
  save_model_parts("--save-model", dir, {{"mean", vector_array(model.mean())},
                                         {"scale", vector_array(model.scale())},
                                         {"weights", npy::from_matrix(model.weights())},
                                         {"delta", vector_array(model.delta())}});
}

void sfa(const SfaArgs& a) {
  require_output_folder("--out", a.out);
  if (!a.save_model.empty()) require_model_folder("--save-model", a.save_model);
  if (a.out_dim < 1) throw ArgumentError("--out-dim", std::to_string(a.out_dim), "must be >= 1");
  if (!(a.cutoff >= 0.0 && a.cutoff < 1.0))
    throw ArgumentError("--cutoff", number_text(a.cutoff), "must be in [0, 1)");
  const MatrixXd X = load_matrix_argument("--in", a.in);
  const Index T = X.rows(), n = X.cols();
  if (T < 2) throw ArgumentError("--in", a.in, fmt::format("has {} rows; SFA needs at least 2 time steps", T));
  if (n < 1) throw ArgumentError("--in", a.in, "has no columns");
  if (a.out_dim > n)
    throw ArgumentError("--out-dim", std::to_string(a.out_dim), fmt::format("exceeds the {} columns of --in", n));

  const auto fit_start = std::chrono::steady_clock::now();  // the fit alone, not file I/O
  kernels::SfaOptions options;
  options.out_dim = static_cast<Index>(a.out_dim);
  options.relative_cutoff = a.cutoff;
  const kernels::SfaModel model = kernels::fit_sfa(X, options);
  const double fit_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - fit_start).count();

  // The model first, --out last: a failed --save-model leaves an existing --out untouched.
  const MatrixXd Y = model.transform(X);
  if (!a.save_model.empty()) save_model(a.save_model, model);
  save_matrix_argument("--out", a.out, Y);
  std::cout << fmt::format("sfa: {} rows, {} inputs, {} outputs, {} degenerate input directions dropped, "
                           "Delta [{} .. {}], fit {:.3f} s\n",
                           T, n, model.outputs(), model.dropped_dimensions(), number_text(model.delta()(0)),
                           number_text(model.delta()(model.outputs() - 1)), fit_s);
}

}  // namespace

Command add_sfa(CLI::App& root) {
  auto args = std::make_shared<SfaArgs>();
  CLI::App* app = root.add_subcommand("sfa", "linear slow feature analysis (7.5) of a time series (rows = time)");
  app->footer(
      "Output: (T, K) slow features, slowest first, zero mean and unit variance on --in.\n"
      "--save-model DIR writes mean.npy, scale.npy (n,), weights.npy (n, K) and delta.npy (K,):\n"
      "Y = ((X - mean) / scale) @ weights.");
  app->add_option("--in", args->in, "input series X (T, n), e.g. states from 'rcnav harvest'")->required();
  app->add_option("--out-dim", args->out_dim, "number of slow features K (1 <= K <= n)")->required();
  app->add_option("--out", args->out, "output slow features (.npy)")->required();
  app->add_option("--save-model", args->save_model, "folder for the trained model (created if missing)");
  app->add_option("--cutoff", args->cutoff,
                  "relative eigenvalue cut-off of the input covariance (degenerate directions dropped)")
      ->capture_default_str();
  return {app, [args] { sfa(*args); }};
}

}  // namespace rcnav::cli
