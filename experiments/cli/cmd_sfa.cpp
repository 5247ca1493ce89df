// rcnav sfa: linear Slow Feature Analysis (7.1)-(7.6) of a time series: outputs ordered slowest
// first, zero mean and unit variance on the input. The input is streamed to the covariance
// sums in row blocks straight from the loaded file, so only the file and the outputs are held.
#include <algorithm>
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

constexpr Index kBlockRows = 8192;

// The model as .npy files in DIR: mean (n,), scale (n,), weights (n, K), delta (K,).
void save_model(const std::string& dir, const kernels::SfaModel& model) {
  save_model_parts("--save-model", dir, {{"mean", vector_array(model.mean())},
                                         {"scale", vector_array(model.scale())},
                                         {"weights", npy::from_matrix(model.weights())},
                                         {"delta", vector_array(model.delta())}});
}

void sfa(const SfaArgs& a) {
  require_output_folder("--out", a.out);
  if (a.out_dim < 1) throw ArgumentError("--out-dim", std::to_string(a.out_dim), "must be >= 1");
  if (!(a.cutoff >= 0.0 && a.cutoff < 1.0))
    throw ArgumentError("--cutoff", number_text(a.cutoff), "must be in [0, 1)");
  const npy::Array x = load_array("--in", a.in);
  if (x.shape.size() != 2 && x.shape.size() != 1)
    throw ArgumentError("--in", a.in, "expected a (T, n) time series, got shape " + shape_of(x));
  const auto T = static_cast<Index>(x.shape[0]);
  const Index n = x.shape.size() == 2 ? static_cast<Index>(x.shape[1]) : 1;
  if (T < 2) throw ArgumentError("--in", a.in, fmt::format("has {} rows; SFA needs at least 2 time steps", T));
  if (n < 1) throw ArgumentError("--in", a.in, "has no columns");
  if (a.out_dim > n)
    throw ArgumentError("--out-dim", std::to_string(a.out_dim), fmt::format("exceeds the {} columns of --in", n));

  const Eigen::Map<const RowMajorMatrixX<double>> X(x.data.data(), T, n);
  kernels::SfaAccumulator acc(n);
  for (Index r = 0; r < T; r += kBlockRows) acc.add(X.middleRows(r, std::min(kBlockRows, T - r)));
  kernels::SfaOptions options;
  options.out_dim = static_cast<Index>(a.out_dim);
  options.relative_cutoff = a.cutoff;
  const kernels::SfaModel model = acc.fit(options);

  npy::Array y;
  y.shape = {static_cast<std::size_t>(T), static_cast<std::size_t>(model.outputs())};
  y.data.resize(y.shape[0] * y.shape[1]);
  Eigen::Map<RowMajorMatrixX<double>> Y(y.data.data(), T, model.outputs());
  for (Index r = 0; r < T; r += kBlockRows) {
    const Index rows = std::min(kBlockRows, T - r);
    Y.middleRows(r, rows) = model.transform(X.middleRows(r, rows));
  }
  save_array("--out", a.out, y);
  if (!a.save_model.empty()) save_model(a.save_model, model);
  std::cout << fmt::format("sfa: {} rows, {} inputs, {} outputs, {} degenerate input directions dropped, "
                           "Delta [{} .. {}]\n",
                           T, n, model.outputs(), model.dropped_dimensions(), number_text(model.delta()(0)),
                           number_text(model.delta()(model.outputs() - 1)));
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
