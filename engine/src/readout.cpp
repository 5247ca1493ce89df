// Readout layout, application and streaming ridge training.
#include "rcnav/engine/readout.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "output_function.hpp"
#include "rcnav/engine/esn.hpp"
#include "rcnav/kernels/error.hpp"

namespace rcnav::engine {

ReadoutParts ReadoutParts::from_spec(const ReservoirSpec& spec) {
  return {spec.readout_state, spec.readout_input, spec.readout_output, spec.readout_bias};
}

Index ReadoutLayout::features() const noexcept {
  return (parts.state ? n_r : 0) + (parts.input ? n_i : 0) + (parts.output ? n_o : 0) +
         (parts.bias ? 1 : 0);
}
Index ReadoutLayout::input_offset() const noexcept { return parts.state ? n_r : 0; }
Index ReadoutLayout::output_offset() const noexcept {
  return input_offset() + (parts.input ? n_i : 0);
}
Index ReadoutLayout::bias_offset() const noexcept {
  return output_offset() + (parts.output ? n_o : 0);
}

std::string ReadoutLayout::column_name(Index i) const {
  if (parts.state && i < n_r) return fmt::format("state {}", i);
  if (parts.input && i >= input_offset() && i < input_offset() + n_i)
    return fmt::format("input {}", i - input_offset());
  if (parts.output && i >= output_offset() && i < output_offset() + n_o)
    return fmt::format("output feedback {}", i - output_offset());
  if (parts.bias && i == bias_offset()) return "bias";
  return fmt::format("column {}", i);
}

void Readout::linear(const Eigen::Ref<const MatrixXd>& Z, Eigen::Ref<MatrixXd> Y) const {
  Y.noalias() = weights * Z;
}

void Readout::postprocess_columns(Eigen::Ref<MatrixXd> Y) const {
  for (Index c = 0; c < Y.cols(); ++c) detail::apply_output_function(Y.col(c), function, threshold);
}

MatrixXd Readout::predict_rows(const Eigen::Ref<const MatrixXd>& Z_rows) const {
  if (Z_rows.cols() != features())
    throw InvalidArgument(fmt::format("z: {} columns, the readout has {} features", Z_rows.cols(),
                                      features()));
  MatrixXd Y = Z_rows * weights.transpose();  // T x n_o, no transposed copy of Z
  if (function != OutputFunction::Identity)
    for (Index t = 0; t < Y.rows(); ++t) detail::apply_output_function(Y.row(t), function, threshold);
  return Y;
}

void TrainingSums::merge(const TrainingSums& other) {
  gram.merge(other.gram);
  target_sum += other.target_sum;
}

TrainingSums accumulate_training_sums(const Esn& esn, std::span<const MatrixXd> inputs,
                                      std::span<const MatrixXd> targets,
                                      const TrainOptions& options) {
  if (targets.size() != inputs.size())
    throw InvalidArgument(fmt::format("targets: {} sequences for {} input sequences",
                                      targets.size(), inputs.size()));
  for (std::size_t s = 0; s < targets.size(); ++s)
    if (targets[s].rows() != inputs[s].rows() || targets[s].cols() != esn.outputs())
      throw InvalidArgument(fmt::format("targets[{}]: shape {} x {}, need {} x {}", s,
                                        targets[s].rows(), targets[s].cols(), inputs[s].rows(),
                                        esn.outputs()));
  const ReadoutLayout layout = esn.layout();
  TrainingSums sums{kernels::GramAccumulator(layout.features(), esn.outputs()),
                    VectorXd::Zero(esn.outputs())};
  // Targets at the reservoir rate, converted like the inputs (no copy without downsampling).
  const bool convert = esn.spec().downsample > 1;
  std::vector<MatrixXd> reduced(convert ? targets.size() : 0);
  for (std::size_t s = 0; s < reduced.size(); ++s) reduced[s] = downsample(esn.spec(), targets[s]);
  auto target_rows = [&](Index s) -> const MatrixXd& {
    return convert ? reduced[static_cast<std::size_t>(s)] : targets[static_cast<std::size_t>(s)];
  };

  HarvestOptions harvest;
  harvest.training = true;
  harvest.extended = true;
  harvest.first_sequence = options.first_sequence;
  const Index warmup = esn.spec().warmup;
  harvest_blocks(esn, inputs, esn.needs_teacher() ? targets : std::span<const MatrixXd>(), harvest,
                 options.block_rows,
                 [&](Index s, Index first_row, const Eigen::Ref<const MatrixXd>& block) {
                   const Index skip = std::clamp<Index>(warmup - first_row, 0, block.rows());
                   const Index rows = block.rows() - skip;
                   if (rows == 0) return;
                   const auto Y = target_rows(s).middleRows(first_row + skip, rows);
                   sums.gram.add(block.bottomRows(rows), Y);
                   sums.target_sum += Y.colwise().sum().transpose();
                 });
  return sums;
}

Readout solve_readout(const Esn& esn, const kernels::GramAccumulator& gram, double lambda,
                      bool allow_singular, kernels::RidgeReport* solved) {
  const ReadoutLayout layout = esn.layout();
  if (gram.features() != layout.features() || gram.outputs() != esn.outputs())
    throw InvalidArgument("training sums: shape does not match the model");
  if (gram.samples() == 0)
    throw InvalidArgument("training data: no rows left after the warm-up drop");
  kernels::RidgeOptions ridge;
  ridge.lambda = lambda >= 0.0 ? lambda : esn.spec().ridge;
  ridge.allow_singular = allow_singular;
  if (layout.parts.bias) ridge.unpenalized.push_back(layout.bias_offset());
  ridge.column_name = [&layout](Index i) { return layout.column_name(i); };
  Readout readout;
  readout.weights = kernels::ridge_solve(gram, ridge, solved).transpose();  // outputs x features
  readout.layout = layout;
  readout.function = esn.spec().output_function;
  readout.threshold = esn.spec().threshold;
  return readout;
}

Readout solve_readout(const Esn& esn, const TrainingSums& sums, double lambda,
                      bool allow_singular, TrainReport* report) {
  kernels::RidgeReport solved;
  Readout readout = solve_readout(esn, sums.gram, lambda, allow_singular, &solved);
  if (report) {
    const MatrixXd W = readout.weights.transpose();  // features x outputs
    // Training error from the sums: |y - Xw|^2 = y'y - 2 w'X'y + w'X'Xw.
    const auto n = static_cast<double>(sums.gram.samples());
    report->samples = sums.gram.samples();
    report->lambda = lambda >= 0.0 ? lambda : esn.spec().ridge;
    report->solver = solved.method;
    report->condition = solved.condition;
    report->train_nmse.resize(esn.outputs());
    for (Index j = 0; j < esn.outputs(); ++j) {
      const auto w = W.col(j);
      const double sse = std::max(0.0, sums.gram.yty()(j) - 2.0 * w.dot(sums.gram.xty().col(j)) +
                                           w.dot(sums.gram.xtx() * w));
      const double mean = sums.target_sum(j) / n;
      const double var = sums.gram.yty()(j) / n - mean * mean;
      report->train_nmse(j) = var > 0.0 ? (sse / n) / var : std::numeric_limits<double>::quiet_NaN();
    }
  }
  return readout;
}

Readout train_readout(const Esn& esn, std::span<const MatrixXd> inputs,
                      std::span<const MatrixXd> targets, const TrainOptions& options,
                      TrainReport* report) {
  const TrainingSums sums = accumulate_training_sums(esn, inputs, targets, options);
  return solve_readout(esn, sums, -1.0, options.allow_singular, report);
}

TrainReport train(Esn& esn, std::span<const MatrixXd> inputs, std::span<const MatrixXd> targets,
                  const TrainOptions& options) {
  TrainReport report;
  esn.set_readout(train_readout(esn, inputs, targets, options, &report));
  return report;
}

TrainReport train(Esn& esn, const MatrixXd& inputs, const MatrixXd& targets,
                  const TrainOptions& options) {
  return train(esn, std::span<const MatrixXd>(&inputs, 1), std::span<const MatrixXd>(&targets, 1),
               options);
}

}  // namespace rcnav::engine
