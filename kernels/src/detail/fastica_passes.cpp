// FastICA data passes (see fastica_passes.hpp): the fixed-point sums for both nonlinearities.
#include "fastica_passes.hpp"

namespace rcnav::kernels::detail {
namespace {

// U (rows x k) <- g(U); gp (1 x k) += column sums of g'(U). Vectorised (Eigen's packet exp).
template <class Block, class Row>
void apply_nonlinearity(Block&& U, Row&& gp, IcaNonlinearity f) {
  auto a = U.array();
  if (f == IcaNonlinearity::pow3) {
    // g = u^3, g' = 3 u^2
    gp += 3.0 * a.square().matrix().colwise().sum();
    a = a.cube();
  } else {
    // g = u exp(-u^2/2), g' = (1 - u^2) exp(-u^2/2)
    const RowMajorMatrixX<double> e = (-0.5 * a.square()).exp().matrix();
    gp += ((1.0 - a.square()) * e.array()).matrix().colwise().sum();
    a *= e.array();
  }
}

}  // namespace

MatrixXd symmetric_pass(const RowMatrix& Z, const MatrixXd& W, IcaNonlinearity f) {
  const Index T = Z.rows(), k = Z.cols();
  const MatrixXd Wt = W.transpose();
  const double work = 2.0 * static_cast<double>(T) * static_cast<double>(k * k);
  return grouped_sum(T, MatrixXd::Zero(k + 1, k), work,
                     [&](Index r0, Index rows, MatrixXd& acc, RowMatrix& U) {
                       const auto Zc = Z.middleRows(r0, rows);
                       U.resize(rows, k);
                       U.noalias() = Zc * Wt;
                       apply_nonlinearity(U, acc.row(k), f);
                       acc.topRows(k).noalias() += U.transpose() * Zc;
                     });
}

MatrixXd unit_pass(const RowMatrix& Z, const VectorXd& w, IcaNonlinearity f) {
  const Index T = Z.rows(), k = Z.cols();
  const double work = 2.0 * static_cast<double>(T) * static_cast<double>(k);
  return grouped_sum(T, MatrixXd::Zero(k + 1, 1), work,
                     [&](Index r0, Index rows, MatrixXd& acc, RowMatrix& U) {
                       const auto Zc = Z.middleRows(r0, rows);
                       U.resize(rows, 1);
                       U.noalias() = Zc * w;
                       apply_nonlinearity(U, acc.row(k), f);
                       acc.topRows(k).noalias() += Zc.transpose() * U;
                     });
}

MatrixXd moment_pass(const RowMatrix& Z, const MatrixXd& W) {
  const Index T = Z.rows(), k = Z.cols();
  const MatrixXd Wt = W.transpose();
  const double work = static_cast<double>(T) * static_cast<double>(k * k);
  return grouped_sum(T, MatrixXd::Zero(3, W.rows()), work,
                     [&](Index r0, Index rows, MatrixXd& acc, RowMatrix& U) {
                       U.resize(rows, W.rows());
                       U.noalias() = Z.middleRows(r0, rows) * Wt;
                       const auto a = U.array();
                       acc.row(0) += a.square().matrix().colwise().sum();
                       acc.row(1) += a.cube().matrix().colwise().sum();
                       acc.row(2) += a.square().square().matrix().colwise().sum();
                     });
}

}  // namespace rcnav::kernels::detail
