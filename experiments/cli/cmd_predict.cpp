// rcnav predict: applies a readout from 'rcnav train': Y = X @ Wout, optionally followed by
// winner-take-all (2.21) or thresholded winner-take-all (2.22).
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "common.hpp"
#include "rcnav/engine/classification.hpp"

namespace rcnav::cli {

namespace {

struct PredictArgs {
  std::string states, readout, threshold, out;
  bool classify = false;
};

void predict(const PredictArgs& a) {
  require_output_folder("--out", a.out);
  std::optional<double> theta;
  if (!a.threshold.empty()) {
    if (!a.classify) throw ArgumentError("--threshold", a.threshold, "needs --classify");
    theta = parse_number(a.threshold);
    if (!theta || std::isnan(*theta)) throw ArgumentError("--threshold", a.threshold, "must be a number");
  }
  const Sequences xs = sequences_argument("--states", a.states, load_array("--states", a.states));
  const npy::Array wa = load_array("--readout", a.readout);
  if (wa.shape.size() != 1 && wa.shape.size() != 2)
    throw ArgumentError("--readout", a.readout, "expected (features, outputs), got shape " + shape_of(wa));
  const MatrixXd Wout = npy::to_matrix(wa, a.readout);
  // Nothing to predict is a mistake, not an empty result (a 0 x 0 file exited 0 before).
  if (xs.length() == 0) throw ArgumentError("--states", a.states, "has no rows (time steps)");
  const Index f = xs.width();
  if (f == 0) throw ArgumentError("--states", a.states, "has no columns (features)");
  // One more row than X has columns: the last row is the bias of 'train --add-bias'.
  const bool bias = Wout.rows() == f + 1;
  if (Wout.rows() != f && !bias)
    throw ArgumentError("--readout", a.readout,
                        fmt::format("shape {} needs {} rows (the columns of --states), or {} with a bias row",
                                    shape_of(wa), f, f + 1));
  if (Wout.cols() == 0) throw ArgumentError("--readout", a.readout, "has no columns (outputs)");
  std::vector<MatrixXd> outputs;
  outputs.reserve(xs.items.size());
  for (const MatrixXd& X : xs.items) {
    MatrixXd Y = X * Wout.topRows(f);
    if (bias) Y.rowwise() += Wout.row(f);
    if (a.classify) Y = theta ? engine::thresholded_winner_take_all(Y, *theta) : engine::winner_take_all(Y);
    outputs.push_back(std::move(Y));
  }
  save_array("--out", a.out, sequences_to_array(outputs, xs.batched));
}

}  // namespace

Command add_predict(CLI::App& root) {
  auto args = std::make_shared<PredictArgs>();
  CLI::App* app = root.add_subcommand("predict", "apply a trained readout: Y = X @ Wout");
  app->footer(
      "Output: (T, outputs), or (B, T, outputs) for 3-D states. A readout with one more row than the states\n"
      "have columns carries a bias (last row), as written by 'rcnav train --add-bias'.");
  app->add_option("--states", args->states, "features X (T, f) or (B, T, f)")->required();
  app->add_option("--readout", args->readout, "Wout (f, o) or (f + 1, o) from 'rcnav train'")->required();
  app->add_flag("--classify", args->classify, "winner-take-all (2.21): +1 for the largest output of a row, -1 else");
  app->add_option("--threshold", args->threshold,
                  "with --classify: thresholded WTA (2.22), the winner must also exceed this value");
  app->add_option("--out", args->out, "output predictions (.npy)")->required();
  return {app, [args] { predict(*args); }};
}

}  // namespace rcnav::cli
