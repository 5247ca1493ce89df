// rcnav train: fits a linear readout Wout (features, outputs) by ridge regression (2.19), or
// least squares (2.17) with --ridge 0, so that X @ Wout predicts Y. The one readout orientation
// of rcnav's files: Wout.npy of model folders (format 2) is (features, outputs) too.
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "common.hpp"
#include "rcnav/engine/classification.hpp"
#include "rcnav/kernels/ridge.hpp"

namespace rcnav::cli {

namespace {

struct TrainArgs {
  std::string states, targets, ridge, out;
  bool add_bias = false, classify = false, fisher = false;
  long long classes = 0;
};

// --classify targets: one column of integer labels (negative = no class), or +-1 one-vs-all
// columns. A single column holding only -1 and +1 is taken as one +-1 detector.
MatrixXd classification_targets(const MatrixXd& Y, const std::string& path, long long classes) {
  const bool plus_minus_one = (Y.array() == 1.0 || Y.array() == -1.0).all();
  if (Y.cols() > 1 || (plus_minus_one && classes == 0 && Y.size() > 0)) {
    if (!plus_minus_one) {
      for (Index t = 0; t < Y.rows(); ++t)
        for (Index c = 0; c < Y.cols(); ++c)
          if (Y(t, c) != 1.0 && Y(t, c) != -1.0)
            throw ArgumentError("--targets", path,
                                fmt::format("with --classify, {} columns must hold +-1 one-vs-all targets; "
                                            "found {} at row {}, column {}",
                                            Y.cols(), number_text(Y(t, c)), t, c));
    }
    if (classes != 0 && classes != Y.cols())
      throw ArgumentError("--classes", std::to_string(classes),
                          fmt::format("does not match the {} columns of --targets", Y.cols()));
    return Y;
  }
  std::vector<int> labels(static_cast<std::size_t>(Y.rows()));
  long long top = -1;
  for (Index t = 0; t < Y.rows(); ++t) {
    const double v = Y(t, 0);
    if (v != std::floor(v) || std::abs(v) > 1e9)
      throw ArgumentError("--targets", path, fmt::format("label {} at row {} is not an integer", number_text(v), t));
    labels[static_cast<std::size_t>(t)] = v < 0 ? engine::kNoClass : static_cast<int>(v);
    top = std::max<long long>(top, static_cast<long long>(v));
  }
  const long long n_classes = classes > 0 ? classes : top + 1;
  if (top >= n_classes)
    throw ArgumentError("--classes", std::to_string(classes), fmt::format("is too small for label {}", top));
  if (n_classes < 1) throw ArgumentError("--targets", path, "holds no class label (all rows are negative = no class)");
  return engine::one_vs_all(labels, static_cast<Index>(n_classes));
}

void train(const TrainArgs& a) {
  require_output_folder("--out", a.out);
  const auto lambda = parse_number(a.ridge);
  if (!lambda || !std::isfinite(*lambda) || *lambda < 0.0)
    throw ArgumentError("--ridge", a.ridge, "must be a finite number >= 0");
  if (a.fisher && !a.classify) throw ArgumentError("--fisher", "", "needs --classify");
  if (a.classes != 0 && !a.classify) throw ArgumentError("--classes", std::to_string(a.classes), "needs --classify");
  if (a.classes < 0) throw ArgumentError("--classes", std::to_string(a.classes), "must be >= 1");

  const Sequences xs = sequences_argument("--states", a.states, load_array("--states", a.states));
  const Sequences ys = sequences_argument("--targets", a.targets, load_array("--targets", a.targets));
  MatrixXd X = stack_rows(xs);
  MatrixXd Y = stack_rows(ys);
  if (X.rows() != Y.rows())
    throw ArgumentError("--targets", a.targets,
                        fmt::format("has {} rows (time steps), --states has {}", Y.rows(), X.rows()));
  if (X.rows() == 0) throw ArgumentError("--states", a.states, "has no rows");
  if (X.cols() == 0 && !a.add_bias) throw ArgumentError("--states", a.states, "has no columns (features)");

  if (a.classify) {
    Y = classification_targets(Y, a.targets, a.classes);
    if (a.fisher) {
      // (2.24) when some rows belong to no class (events), else (2.23).
      const bool has_empty_rows = (Y.array() < 0).rowwise().all().any();
      try {
        Y = has_empty_rows ? engine::fisher_relabel_events(Y) : engine::fisher_relabel(Y);
      } catch (const InvalidArgument& e) {
        throw ArgumentError("--fisher", "", std::string("cannot relabel --targets: ") + e.what());
      }
    }
  }

  kernels::RidgeOptions options;
  options.lambda = *lambda;
  if (a.add_bias) {
    // The constant column goes last and is not penalised; Wout then has one more row, the last.
    X.conservativeResize(Eigen::NoChange, X.cols() + 1);
    X.col(X.cols() - 1).setOnes();
    options.unpenalized = {X.cols() - 1};
  }

  MatrixXd Wout;
  try {
    Wout = kernels::ridge_fit(X, Y, options);
  } catch (const NumericalError& e) {
    if (*lambda == 0.0)
      throw NumericalError(fmt::format("--ridge 0: least squares failed on --states {} ({} rows, {} features): {}; "
                                       "use --ridge > 0, e.g. --ridge 1e-6",
                                       a.states, X.rows(), X.cols(), e.what()));
    throw NumericalError(fmt::format("--ridge {}: {}", a.ridge, e.what()));
  }
  if (!Wout.allFinite()) throw NumericalError(fmt::format("--ridge {}: the solution holds NaN or Inf", a.ridge));

  // Training error (2.25) of the linear outputs, as a sanity line on stdout.
  const MatrixXd residual = X * Wout - Y;
  std::vector<std::string> nmse;
  for (Index c = 0; c < Y.cols(); ++c) {
    const double var = (Y.col(c).array() - Y.col(c).mean()).square().mean();
    nmse.push_back(number_text(residual.col(c).squaredNorm() / static_cast<double>(Y.rows()) / var));
  }
  save_array("--out", a.out, npy::from_matrix(Wout));
  std::cout << fmt::format("train: {} rows, {} features{}, {} outputs, lambda {}, training NMSE [{}]\n", X.rows(),
                           X.cols(), a.add_bias ? " (last = bias)" : "", Y.cols(), number_text(*lambda),
                           fmt::join(nmse, ", "));
}

}  // namespace

Command add_train(CLI::App& root) {
  auto args = std::make_shared<TrainArgs>();
  CLI::App* app = root.add_subcommand("train", "fit a ridge-regression readout Wout so that X @ Wout predicts Y");
  app->footer(
      "Output: Wout of shape (features, outputs), or (features + 1, outputs) with --add-bias (bias row last),\n"
      "the orientation of Wout.npy in model folders too.\n"
      "3-D (B, T, n) states and targets are stacked along time.");
  app->add_option("--states", args->states, "features X (T, f) or (B, T, f), e.g. from 'rcnav harvest'")->required();
  app->add_option("--targets", args->targets, "targets Y (T, o) or (B, T, o); class labels with --classify")
      ->required();
  app->add_option("--ridge", args->ridge, "lambda of (2.19), >= 0; 0 = least squares (2.17)")->required();
  app->add_flag("--add-bias", args->add_bias, "append an unpenalised constant column to X (last)");
  app->add_flag("--classify", args->classify,
                "Y is one column of integer labels (negative = no class) or +-1 one-vs-all columns");
  app->add_flag("--fisher", args->fisher, "Fisher relabelling (2.23), or (2.24) when some rows have no class");
  app->add_option("--classes", args->classes, "number of classes for integer labels (default: largest label + 1)");
  app->add_option("--out", args->out, "output readout Wout (.npy)")->required();
  return {app, [args] { train(*args); }};
}

}  // namespace rcnav::cli
