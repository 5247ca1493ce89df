// Error measures (2.25)-(2.27), NRMSE and the mean Euclidean error.
#include "rcnav/engine/metrics.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "rcnav/kernels/error.hpp"

namespace rcnav::engine {
namespace {

void require_same_shape(const Eigen::Ref<const MatrixXd>& p, const Eigen::Ref<const MatrixXd>& t,
                        std::string_view what) {
  if (p.rows() != t.rows() || p.cols() != t.cols())
    throw InvalidArgument(fmt::format("{}: prediction is {} x {}, target is {} x {}", what,
                                      p.rows(), p.cols(), t.rows(), t.cols()));
  if (p.rows() == 0) throw InvalidArgument(fmt::format("{}: no rows to score", what));
}

}  // namespace

VectorXd nmse(const Eigen::Ref<const MatrixXd>& prediction, const Eigen::Ref<const MatrixXd>& target) {
  require_same_shape(prediction, target, "nmse");
  const auto n = static_cast<double>(target.rows());
  VectorXd out(target.cols());
  for (Index j = 0; j < target.cols(); ++j) {
    const double mean = target.col(j).mean();
    const double var = (target.col(j).array() - mean).square().sum() / n;
    const double mse = (target.col(j) - prediction.col(j)).squaredNorm() / n;
    out(j) = var > 0.0 ? mse / var : std::numeric_limits<double>::quiet_NaN();
  }
  return out;
}

double mean_nmse(const Eigen::Ref<const MatrixXd>& prediction, const Eigen::Ref<const MatrixXd>& target) {
  return nmse(prediction, target).mean();
}

VectorXd nrmse(const Eigen::Ref<const MatrixXd>& prediction, const Eigen::Ref<const MatrixXd>& target) {
  return nmse(prediction, target).array().sqrt();
}

double classification_rate(const Eigen::Ref<const MatrixXd>& prediction,
                           const Eigen::Ref<const MatrixXd>& target) {
  require_same_shape(prediction, target, "classification_rate");
  Index correct = 0;
  for (Index t = 0; t < target.rows(); ++t) correct += (prediction.row(t).array() == target.row(t).array()).all();
  return static_cast<double>(correct) / static_cast<double>(target.rows());
}

VectorXd true_positive_rates(const Eigen::Ref<const MatrixXd>& prediction,
                             const Eigen::Ref<const MatrixXd>& target) {
  require_same_shape(prediction, target, "true_positive_rates");
  VectorXd out(target.cols());
  for (Index i = 0; i < target.cols(); ++i) {
    const auto positive = target.col(i).array() == 1.0;
    const double B = static_cast<double>(positive.count());
    const double A = static_cast<double>((positive && prediction.col(i).array() == 1.0).count());
    out(i) = B > 0.0 ? A / B : std::numeric_limits<double>::quiet_NaN();
  }
  return out;
}

double mean_euclidean_error(const Eigen::Ref<const MatrixXd>& prediction,
                            const Eigen::Ref<const MatrixXd>& target) {
  require_same_shape(prediction, target, "mean_euclidean_error");
  double sum = 0.0;
  for (Index t = 0; t < target.rows(); ++t) sum += (prediction.row(t) - target.row(t)).norm();
  return sum / static_cast<double>(target.rows());
}

}  // namespace rcnav::engine
