#pragma once
// Bayesian place-cell reconstruction (thesis Section 7.3.4, after Zhang et al. 1998): decodes
// the robot position from unit activations (ICA or SFA outputs), for evaluation only.
//
//   (7.16) P(x_r | y) = P(y | x_r) P(x_r) / P(y)
//   (7.17) P(y | x_r) = prod_i P(y_i | x_r),  P(y_i | x_r) from f_i(x_r) = <y_i>_{x_r}
//   (7.18) xhat_r = argmax_{x_r} P(x_r | y)
//
// Grid: the arena [x_min, x_max] x [y_min, y_max] is cut into cells_x x cells_y equal cells
// (or cells of side cell_size, rounded up to whole cells). x_r ranges over the cell centres.
//
// What the thesis leaves open, and the choices made here:
//  - Prior P(x_r): the visit histogram of the training positions (fraction of training samples
//    in each cell). Cells never visited have prior 0 and are never decoded.
//  - Place fields f_i(x_r) = <y_i>_{x_r}: the mean training activation of unit i in the cell.
//    Activations are shifted per unit by the unit's training minimum, so that f_i >= 0 and the
//    observed y_i >= 0 (test values below the training minimum are clamped to 0), and f_i is
//    floored at rate_floor * (the unit's largest f_i) to keep log f_i finite.
//  - P(y_i | x_r): the thesis writes f_i(x_r) / mu; the observed activation enters as in
//    Zhang et al.'s Poisson model (the thesis's cited source): the shifted activation y_i is
//    the "count" and f_i the rate, P(y_i | x_r) ~ f_i(x_r)^y_i exp(-f_i(x_r)) (tau = 1). The
//    normaliser mu and y_i! do not depend on x_r and drop out of the arg-max. So
//      log P(x_r | y) = log P(x_r) + sum_i [ y_i log f_i(x_r) - f_i(x_r) ] + const.
//  - Ties: the first cell in row-major order (y then x) wins.
//
// Place selectivity of unit i: the fraction of visited cells where f_i exceeds half of its
// range, f_i > min f_i + (max f_i - min f_i) / 2 (over visited cells). Small = selective (a
// place cell), about 0.5 = a broad or graded unit. A unit whose f_i is constant gets 1.
//
// The position error of the thesis (mean Euclidean distance between true and decoded
// positions) is rcnav::engine::mean_euclidean_error in metrics.hpp.
#include <vector>

#include "rcnav/kernels/types.hpp"

namespace rcnav::engine {

struct PlaceGridOptions {
  // Arena bounds (required: no thesis default; x_max > x_min, y_max > y_min).
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;
  // Side of a square cell; 0 = use cells_x by cells_y.
  double cell_size = 0.0;
  Index cells_x = 20, cells_y = 20;
  // Smallest place-field value, relative to the unit's largest (keeps log f finite), in (0, 1).
  double rate_floor = 1e-6;
  // How P(y_i | x_r) of (7.17) is modelled (the thesis leaves it open):
  //  Poisson:  log P = y_i log f_i(x_r) - f_i(x_r)   (Zhang et al. 1998; y, f shifted >= 0)
  //  Gaussian: log P = -(y_i - m_i(x_r))^2 / (2 s_i^2), m_i the unshifted cell mean and s_i^2
  //            unit i's pooled within-cell variance on the training data (for continuous,
  //            signed activations such as SFA and ICA outputs).
  enum class Likelihood { Poisson, Gaussian };
  Likelihood likelihood = Likelihood::Poisson;

  // Throws InvalidArgument naming the field.
  void validate() const;
  // Cells along x and y after applying cell_size (if set).
  Index grid_x() const;
  Index grid_y() const;
};

class PlaceCellDecoder {
 public:
  // activations: T x K (rows = time steps), positions: T x 2 (x, y) of the same steps. Throws
  // InvalidArgument for shape mismatches, NaN/Inf, no rows, or a position outside the bounds
  // (naming the row).
  PlaceCellDecoder(const Eigen::Ref<const MatrixXd>& activations,
                   const Eigen::Ref<const MatrixXd>& positions, const PlaceGridOptions& options);

  Index units() const noexcept { return fields_.cols(); }
  Index cells() const noexcept { return fields_.rows(); }
  Index cells_x() const noexcept { return nx_; }
  Index cells_y() const noexcept { return ny_; }
  // Cell index (row-major: iy * cells_x + ix) of a position; positions on the upper bound
  // belong to the last cell. Outside the bounds -> InvalidArgument.
  Index cell_of(double x, double y) const;
  // Centre of a cell (x, y).
  Eigen::Vector2d cell_centre(Index cell) const;
  // Training visits per cell and the prior (visits / T).
  const Eigen::VectorXi& visits() const noexcept { return visits_; }
  const VectorXd& prior() const noexcept { return prior_; }
  // cells x K: f_i(cell) (shifted, floored); rows of unvisited cells are 0.
  const MatrixXd& place_fields() const noexcept { return fields_; }
  // Per-unit shift (the training minimum) subtracted before everything else.
  const VectorXd& shift() const noexcept { return shift_; }

  // (7.18) for every row of activations (T x K): the arg-max cell of each row.
  std::vector<Index> decode_cells(const Eigen::Ref<const MatrixXd>& activations) const;
  // The same as positions: T x 2 cell centres.
  MatrixXd decode(const Eigen::Ref<const MatrixXd>& activations) const;

  // Place selectivity of every unit (see above), length K.
  VectorXd place_selectivity() const;

 private:
  double x_min_, y_min_, dx_, dy_;
  Index nx_, ny_;
  Eigen::VectorXi visits_;
  VectorXd prior_, shift_;
  MatrixXd fields_;
  MatrixXd log_fields_;  // cells x K: Poisson log f; Gaussian m / s^2 (visited cells)
  PlaceGridOptions::Likelihood likelihood_ = PlaceGridOptions::Likelihood::Poisson;
  VectorXd field_sum_;   // per cell: Poisson sum_i f_i; Gaussian sum_i m_i^2 / (2 s_i^2)
};

}  // namespace rcnav::engine
