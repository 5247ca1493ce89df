#pragma once
// Error measures of the thesis (Section 2.8): NMSE (2.25), classification rate (2.26),
// per-class true-positive rate (2.27), plus NRMSE and the mean Euclidean error (chapter 7).
//
// prediction and target are T x n (rows = time steps). Shape mismatches and empty inputs
// throw InvalidArgument.
#include "rcnav/kernels/types.hpp"

namespace rcnav::engine {

// (2.25) per output: mean_t (target - prediction)^2 / var(target), var with divisor T
// (population variance). A constant target column gives NaN (NMSE undefined).
VectorXd nmse(const Eigen::Ref<const MatrixXd>& prediction, const Eigen::Ref<const MatrixXd>& target);
// Mean of the per-output NMSE (the thesis does not say how outputs are combined).
double mean_nmse(const Eigen::Ref<const MatrixXd>& prediction, const Eigen::Ref<const MatrixXd>& target);
// sqrt(NMSE) per output.
VectorXd nrmse(const Eigen::Ref<const MatrixXd>& prediction, const Eigen::Ref<const MatrixXd>& target);

// (2.26): fraction of rows whose whole vector equals the target row (post-processed +-1
// outputs against +-1 targets).
double classification_rate(const Eigen::Ref<const MatrixXd>& prediction,
                           const Eigen::Ref<const MatrixXd>& target);

// (2.27) per class i: #{t : target_ti = +1 and prediction_ti = +1} / #{t : target_ti = +1};
// NaN for a class without positive rows.
VectorXd true_positive_rates(const Eigen::Ref<const MatrixXd>& prediction,
                             const Eigen::Ref<const MatrixXd>& target);

// Mean over rows of the Euclidean distance between prediction and target rows.
double mean_euclidean_error(const Eigen::Ref<const MatrixXd>& prediction,
                            const Eigen::Ref<const MatrixXd>& target);

}  // namespace rcnav::engine
