// Bayesian place-cell reconstruction (7.16)-(7.18): place fields and prior from training data,
// arg-max decoding, place selectivity, Euclidean error. See place_cells.hpp for the choices.
#include "rcnav/engine/place_cells.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "rcnav/kernels/error.hpp"

namespace rcnav::engine {
namespace {

// Eigen would parallelise the decoding products with its own OpenMP team (and inside a TBB
// task oversubscribe); the products here are small, so they run serially.
class SerialEigen {
 public:
  SerialEigen() : saved_(omp_get_max_threads()) { omp_set_num_threads(1); }
  ~SerialEigen() { omp_set_num_threads(saved_); }
  SerialEigen(const SerialEigen&) = delete;
  SerialEigen& operator=(const SerialEigen&) = delete;

 private:
  int saved_;
};

void require_finite(const Eigen::Ref<const MatrixXd>& M, const char* what) {
  if (M.allFinite()) return;
  for (Index c = 0; c < M.cols(); ++c)
    for (Index r = 0; r < M.rows(); ++r)
      if (!std::isfinite(M(r, c)))
        throw InvalidArgument(fmt::format("PlaceCellDecoder: {}({}, {}) = {} is not finite", what, r, c, M(r, c)));
}

constexpr Index kDecodeChunkRows = 1024;

}  // namespace

void PlaceGridOptions::validate() const {
  for (double v : {x_min, x_max, y_min, y_max})
    if (!std::isfinite(v)) throw InvalidArgument(fmt::format("PlaceGridOptions: bound {} is not finite", v));
  if (!(x_max > x_min))
    throw InvalidArgument(fmt::format("PlaceGridOptions: x_max = {} must exceed x_min = {}", x_max, x_min));
  if (!(y_max > y_min))
    throw InvalidArgument(fmt::format("PlaceGridOptions: y_max = {} must exceed y_min = {}", y_max, y_min));
  if (!(cell_size >= 0.0) || !std::isfinite(cell_size))
    throw InvalidArgument(fmt::format("PlaceGridOptions: cell_size = {} must be >= 0", cell_size));
  if (cell_size == 0.0 && (cells_x < 1 || cells_y < 1))
    throw InvalidArgument(fmt::format("PlaceGridOptions: cells_x = {}, cells_y = {} must be >= 1", cells_x, cells_y));
  if (cell_size > 0.0 && (x_max - x_min) / cell_size > 1e6)
    throw InvalidArgument(fmt::format("PlaceGridOptions: cell_size = {} gives more than 1e6 cells per axis", cell_size));
  if (!(rate_floor > 0.0 && rate_floor < 1.0))
    throw InvalidArgument(fmt::format("PlaceGridOptions: rate_floor = {} must be in (0, 1)", rate_floor));
}

Index PlaceGridOptions::grid_x() const {
  return cell_size > 0.0 ? std::max<Index>(1, static_cast<Index>(std::ceil((x_max - x_min) / cell_size - 1e-9)))
                         : cells_x;
}
Index PlaceGridOptions::grid_y() const {
  return cell_size > 0.0 ? std::max<Index>(1, static_cast<Index>(std::ceil((y_max - y_min) / cell_size - 1e-9)))
                         : cells_y;
}

PlaceCellDecoder::PlaceCellDecoder(const Eigen::Ref<const MatrixXd>& activations,
                                   const Eigen::Ref<const MatrixXd>& positions, const PlaceGridOptions& options) {
  options.validate();
  const Index T = activations.rows(), K = activations.cols();
  if (positions.cols() != 2)
    throw InvalidArgument(fmt::format("PlaceCellDecoder: positions have {} columns, need 2 (x, y)", positions.cols()));
  if (positions.rows() != T)
    throw InvalidArgument(
        fmt::format("PlaceCellDecoder: {} positions for {} activation rows", positions.rows(), T));
  if (T == 0 || K == 0)
    throw InvalidArgument(fmt::format("PlaceCellDecoder: activations are {} x {}; need rows and units", T, K));
  require_finite(activations, "activations");
  require_finite(positions, "positions");

  SerialEigen serial;
  nx_ = options.grid_x();
  ny_ = options.grid_y();
  x_min_ = options.x_min;
  y_min_ = options.y_min;
  // With cell_size the grid may extend past x_max / y_max (whole cells).
  dx_ = options.cell_size > 0.0 ? options.cell_size : (options.x_max - options.x_min) / static_cast<double>(nx_);
  dy_ = options.cell_size > 0.0 ? options.cell_size : (options.y_max - options.y_min) / static_cast<double>(ny_);
  const Index C = nx_ * ny_;

  shift_ = activations.colwise().minCoeff().transpose();
  visits_ = Eigen::VectorXi::Zero(C);
  MatrixXd sums = MatrixXd::Zero(C, K);
  for (Index t = 0; t < T; ++t) {
    const double x = positions(t, 0), y = positions(t, 1);
    if (x < options.x_min || x > options.x_max || y < options.y_min || y > options.y_max)
      throw InvalidArgument(fmt::format("PlaceCellDecoder: position row {} = ({}, {}) is outside [{}, {}] x [{}, {}]",
                                        t, x, y, options.x_min, options.x_max, options.y_min, options.y_max));
    const Index c = cell_of(x, y);
    ++visits_(c);
    sums.row(c) += activations.row(t) - shift_.transpose();
  }
  prior_ = visits_.cast<double>() / static_cast<double>(T);
  fields_ = MatrixXd::Zero(C, K);
  for (Index c = 0; c < C; ++c)
    if (visits_(c) > 0) fields_.row(c) = sums.row(c) / static_cast<double>(visits_(c));
  // Floor per unit, relative to its largest mean (over visited cells).
  log_fields_ = MatrixXd::Zero(C, K);
  for (Index i = 0; i < K; ++i) {
    const double top = fields_.col(i).maxCoeff();
    const double floor = top > 0.0 ? options.rate_floor * top : options.rate_floor;
    for (Index c = 0; c < C; ++c)
      if (visits_(c) > 0) {
        fields_(c, i) = std::max(fields_(c, i), floor);
        log_fields_(c, i) = std::log(fields_(c, i));
      }
  }
  field_sum_ = fields_.rowwise().sum();
  likelihood_ = options.likelihood;
  if (likelihood_ == PlaceGridOptions::Likelihood::Gaussian) {
    // Unshifted cell means m (= f + shift before the floor) and pooled within-cell variances.
    const MatrixXd means = (sums.array().colwise() / visits_.cast<double>().cwiseMax(1).array()).matrix();
    VectorXd within = VectorXd::Zero(K);
    for (Index t = 0; t < T; ++t) {
      const Index c = cell_of(positions(t, 0), positions(t, 1));
      within += (activations.row(t) - shift_.transpose() - means.row(c)).cwiseAbs2().transpose();
    }
    const VectorXd var = (within / static_cast<double>(T)).cwiseMax(1e-12);
    for (Index c = 0; c < C; ++c) {
      double quad = 0.0;
      for (Index i = 0; i < K; ++i) {
        const double m = means(c, i) + shift_(i);
        log_fields_(c, i) = visits_(c) > 0 ? m / var(i) : 0.0;
        quad += m * m / (2.0 * var(i));
      }
      field_sum_(c) = quad;
    }
  }
}

Index PlaceCellDecoder::cell_of(double x, double y) const {
  const double fx = (x - x_min_) / dx_, fy = (y - y_min_) / dy_;
  if (!(fx >= 0.0) || !(fy >= 0.0) || fx > static_cast<double>(nx_) + 1e-9 || fy > static_cast<double>(ny_) + 1e-9)
    throw InvalidArgument(fmt::format("PlaceCellDecoder::cell_of: ({}, {}) is outside the grid", x, y));
  const Index ix = std::min(nx_ - 1, static_cast<Index>(fx));
  const Index iy = std::min(ny_ - 1, static_cast<Index>(fy));
  return iy * nx_ + ix;
}

Eigen::Vector2d PlaceCellDecoder::cell_centre(Index cell) const {
  if (cell < 0 || cell >= nx_ * ny_)
    throw InvalidArgument(fmt::format("PlaceCellDecoder::cell_centre: cell {} outside [0, {})", cell, nx_ * ny_));
  const Index ix = cell % nx_, iy = cell / nx_;
  return {x_min_ + (static_cast<double>(ix) + 0.5) * dx_, y_min_ + (static_cast<double>(iy) + 0.5) * dy_};
}

std::vector<Index> PlaceCellDecoder::decode_cells(const Eigen::Ref<const MatrixXd>& activations) const {
  if (activations.cols() != units())
    throw InvalidArgument(fmt::format("PlaceCellDecoder::decode: activations have {} columns, the decoder {} units",
                                      activations.cols(), units()));
  require_finite(activations, "activations");
  SerialEigen serial;
  const Index T = activations.rows(), C = cells();
  // Constant part per cell: log prior - sum_i f_i; -inf for unvisited cells.
  VectorXd base(C);
  for (Index c = 0; c < C; ++c)
    base(c) = visits_(c) > 0 ? std::log(prior_(c)) - field_sum_(c) : -std::numeric_limits<double>::infinity();
  std::vector<Index> out(static_cast<std::size_t>(T));
  MatrixXd Y, scores;
  for (Index r0 = 0; r0 < T; r0 += kDecodeChunkRows) {
    const Index rows = std::min(kDecodeChunkRows, T - r0);
    if (likelihood_ == PlaceGridOptions::Likelihood::Gaussian)
      Y = activations.middleRows(r0, rows);  // score = sum_i y_i m_i / s_i^2 - sum_i m_i^2 / (2 s_i^2)
    else
      Y = (activations.middleRows(r0, rows).rowwise() - shift_.transpose()).cwiseMax(0.0);
    scores.noalias() = log_fields_ * Y.transpose();  // C x rows
    for (Index t = 0; t < rows; ++t) {
      Index best = -1;
      double top = -std::numeric_limits<double>::infinity();
      for (Index c = 0; c < C; ++c) {
        if (visits_(c) == 0) continue;
        const double s = scores(c, t) + base(c);
        if (best < 0 || s > top) top = s, best = c;
      }
      out[static_cast<std::size_t>(r0 + t)] = best;
    }
  }
  return out;
}

MatrixXd PlaceCellDecoder::decode(const Eigen::Ref<const MatrixXd>& activations) const {
  const std::vector<Index> cells = decode_cells(activations);
  MatrixXd xy(static_cast<Index>(cells.size()), 2);
  for (std::size_t t = 0; t < cells.size(); ++t) xy.row(static_cast<Index>(t)) = cell_centre(cells[t]).transpose();
  return xy;
}

VectorXd PlaceCellDecoder::place_selectivity() const {
  const Index K = units(), C = cells();
  VectorXd out(K);
  Index visited = 0;
  for (Index c = 0; c < C; ++c) visited += visits_(c) > 0;
  for (Index i = 0; i < K; ++i) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (Index c = 0; c < C; ++c)
      if (visits_(c) > 0) lo = std::min(lo, fields_(c, i)), hi = std::max(hi, fields_(c, i));
    if (!(hi > lo)) {
      out(i) = 1.0;
      continue;
    }
    const double half = lo + 0.5 * (hi - lo);
    Index above = 0;
    for (Index c = 0; c < C; ++c) above += visits_(c) > 0 && fields_(c, i) > half;
    out(i) = static_cast<double>(above) / static_cast<double>(visited);
  }
  return out;
}

}  // namespace rcnav::engine
