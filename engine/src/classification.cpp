// One-vs-all targets, winner-take-all and Fisher relabelling (thesis Section 2.7).
#include "rcnav/engine/classification.hpp"

#include <fmt/format.h>

#include "output_function.hpp"
#include "rcnav/kernels/error.hpp"

namespace rcnav::engine {
namespace {

void require_pm1(const Eigen::Ref<const MatrixXd>& targets) {
  for (Index t = 0; t < targets.rows(); ++t)
    for (Index i = 0; i < targets.cols(); ++i)
      if (targets(t, i) != 1.0 && targets(t, i) != -1.0)
        throw InvalidArgument(fmt::format("targets: row {} column {} is {}, expected +1 or -1", t,
                                          i, targets(t, i)));
}

// P_i: number of +1 rows per class.
VectorXd positives(const Eigen::Ref<const MatrixXd>& targets) {
  return (targets.array() > 0.0).cast<double>().colwise().sum().transpose();
}

}  // namespace

MatrixXd one_vs_all(const std::vector<int>& labels, Index n_classes) {
  if (n_classes < 1) throw InvalidArgument(fmt::format("n_classes: {} must be >= 1", n_classes));
  MatrixXd targets = MatrixXd::Constant(static_cast<Index>(labels.size()), n_classes, -1.0);
  for (std::size_t t = 0; t < labels.size(); ++t) {
    const int label = labels[t];
    if (label == kNoClass) continue;
    if (label < 0 || label >= n_classes)
      throw InvalidArgument(fmt::format("labels[{}]: {} is not in [-1, {}]", t, label, n_classes - 1));
    targets(static_cast<Index>(t), label) = 1.0;
  }
  return targets;
}

std::vector<int> labels_from_one_vs_all(const Eigen::Ref<const MatrixXd>& targets) {
  std::vector<int> labels(static_cast<std::size_t>(targets.rows()), kNoClass);
  for (Index t = 0; t < targets.rows(); ++t) {
    int found = kNoClass, count = 0;
    for (Index i = 0; i < targets.cols(); ++i)
      if (targets(t, i) == 1.0) {
        found = static_cast<int>(i);
        ++count;
      }
    labels[static_cast<std::size_t>(t)] = count == 1 ? found : kNoClass;
  }
  return labels;
}

MatrixXd apply_output_function(const Eigen::Ref<const MatrixXd>& y, OutputFunction g, double theta) {
  MatrixXd out = y;
  if (g == OutputFunction::Identity) return out;
  for (Index t = 0; t < out.rows(); ++t) detail::apply_output_function(out.row(t), g, theta);
  return out;
}

MatrixXd winner_take_all(const Eigen::Ref<const MatrixXd>& y) {
  return apply_output_function(y, OutputFunction::Wta);
}

MatrixXd thresholded_winner_take_all(const Eigen::Ref<const MatrixXd>& y, double theta) {
  return apply_output_function(y, OutputFunction::ThresholdedWta, theta);
}

MatrixXd fisher_relabel(const Eigen::Ref<const MatrixXd>& targets) {
  require_pm1(targets);
  const VectorXd P = positives(targets);
  const auto n = static_cast<double>(targets.rows());
  MatrixXd out(targets.rows(), targets.cols());
  for (Index i = 0; i < targets.cols(); ++i) {
    const double N = n - P(i);
    if (P(i) == 0.0 || N == 0.0)
      throw InvalidArgument(fmt::format("targets: class {} has {} positive and {} negative rows; "
                                        "Fisher relabelling needs both", i, P(i), N));
    const double pos = (P(i) + N) / P(i), neg = -(P(i) + N) / N;
    for (Index t = 0; t < targets.rows(); ++t) out(t, i) = targets(t, i) > 0.0 ? pos : neg;
  }
  return out;
}

MatrixXd fisher_relabel_events(const Eigen::Ref<const MatrixXd>& targets) {
  require_pm1(targets);
  const VectorXd P = positives(targets);
  const double total = P.sum();
  MatrixXd out(targets.rows(), targets.cols());
  for (Index i = 0; i < targets.cols(); ++i) {
    const double others = total - P(i);
    if (P(i) == 0.0 || others == 0.0)
      throw InvalidArgument(fmt::format("targets: class {} has {} positive rows and the other "
                                        "classes {}; (2.24) needs both > 0", i, P(i), others));
    const double pos = total / P(i), neg = -total / others;
    for (Index t = 0; t < targets.rows(); ++t) out(t, i) = targets(t, i) > 0.0 ? pos : neg;
  }
  return out;
}

}  // namespace rcnav::engine
