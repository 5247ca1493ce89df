// RidgePath: ridge solutions for many lambdas from one symmetric eigendecomposition of the
// Schur complement of the unpenalised columns (see ridge.hpp for the algebra).
#include <Eigen/Cholesky>

#include <string>

#include "eigen_serial_scope.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/ridge.hpp"
#include "ridge_checks.hpp"
#include "ridge_lapack.hpp"

namespace rcnav::kernels {

struct RidgePath::Impl {
  Index features = 0, outputs = 0;
  std::vector<Index> unpen, pen;  // column indices of U and P in X
  VectorXd s;                     // eigenvalues of S, ascending
  MatrixXd V;                     // eigenvectors of S (p x p)
  MatrixXd Vtc;                   // V' c (p x m)
  MatrixXd G;                     // A_UU^-1 A_UP (u x p)
  MatrixXd h;                     // A_UU^-1 b_U (u x m)
};

namespace {

MatrixXd gather(const MatrixXd& M, const std::vector<Index>& rows, const std::vector<Index>& cols) {
  MatrixXd out(static_cast<Index>(rows.size()), static_cast<Index>(cols.size()));
  for (Index j = 0; j < out.cols(); ++j)
    for (Index i = 0; i < out.rows(); ++i) out(i, j) = M(rows[i], cols[j]);
  return out;
}

MatrixXd gather_rows(const MatrixXd& M, const std::vector<Index>& rows) {
  MatrixXd out(static_cast<Index>(rows.size()), M.cols());
  for (Index i = 0; i < out.rows(); ++i) out.row(i) = M.row(rows[i]);
  return out;
}

}  // namespace

RidgePath::RidgePath(const GramAccumulator& gram, std::vector<Index> unpenalized) {
  detail::require_solvable(gram, "RidgePath");
  detail::EigenSerialScope serial;
  auto impl = std::make_shared<Impl>();
  const Index n = gram.features();
  impl->features = n;
  impl->outputs = gram.outputs();
  impl->unpen = detail::unpenalized_set(std::move(unpenalized), n, "RidgePath");
  {
    std::vector<bool> is_unpen(static_cast<std::size_t>(n), false);
    for (Index i : impl->unpen) is_unpen[static_cast<std::size_t>(i)] = true;
    for (Index i = 0; i < n; ++i)
      if (!is_unpen[static_cast<std::size_t>(i)]) impl->pen.push_back(i);
  }
  const auto& U = impl->unpen;
  const auto& P = impl->pen;
  const MatrixXd& A = gram.xtx();
  const MatrixXd& b = gram.xty();

  MatrixXd S = gather(A, P, P);
  MatrixXd c = gather_rows(b, P);
  if (!U.empty()) {
    // Eliminate the unpenalised columns through the Cholesky factor of A_UU.
    MatrixXd Auu = gather(A, U, U);
    const VectorXd diag = Auu.diagonal();
    Index bad = Eigen::internal::llt_inplace<double, Eigen::Lower>::blocked(Auu);
    for (Index i = 0; i < Auu.rows() && bad < 0; ++i)
      if (!(Auu(i, i) * Auu(i, i) >= kSingularTolerance * diag(i))) bad = i;
    if (bad >= 0)
      throw NumericalError("RidgePath: the unpenalised columns of X'X are rank deficient "
                           "(unpenalised column " + std::to_string(U[bad]) +
                           " depends on the ones before it)");
    impl->G = gather(A, U, P);
    detail::cholesky_solve_in_place(Auu, impl->G);
    impl->h = gather_rows(b, U);
    detail::cholesky_solve_in_place(Auu, impl->h);
    const MatrixXd Apu = gather(A, P, U);
    S.noalias() -= Apu * impl->G;
    c.noalias() -= Apu * impl->h;
  }
  impl->s = detail::symmetric_eigen_inplace(S);  // S now holds V
  impl->V = std::move(S);
  impl->Vtc = impl->V.transpose() * c;
  impl_ = std::move(impl);
}

MatrixXd RidgePath::solve(double lambda) const {
  detail::require_lambda(lambda, "RidgePath::solve");
  detail::EigenSerialScope serial;
  const Impl& d = *impl_;
  MatrixXd W(d.features, d.outputs);
  const Index p = static_cast<Index>(d.pen.size());
  MatrixXd wp(p, d.outputs);
  if (p > 0) {
    const double s_min = d.s(0), s_max = d.s(p - 1);
    VectorXd inv;
    if (s_min + lambda > kSingularTolerance * (s_max + lambda)) {
      inv = (d.s.array() + lambda).inverse().matrix();
    } else {
      if (lambda == 0.0) throw NumericalError(detail::singular_message(lambda, ""));
      // S is positive semi-definite: eigenvalues below 0 are rounding errors of size
      // eps * s_max, so they count as 0 and every lambda > 0 gives a positive denominator.
      inv = (d.s.array().max(0.0) + lambda).inverse().matrix();
    }
    const MatrixXd t = inv.asDiagonal() * d.Vtc;
    wp.noalias() = d.V * t;
  }
  for (Index i = 0; i < p; ++i) W.row(d.pen[i]) = wp.row(i);
  if (!d.unpen.empty()) {
    MatrixXd wu = d.h;
    if (p > 0) wu.noalias() -= d.G * wp;
    for (std::size_t i = 0; i < d.unpen.size(); ++i) W.row(d.unpen[i]) = wu.row(static_cast<Index>(i));
  }
  return W;
}

}  // namespace rcnav::kernels
