// Linear SFA: streaming moments (SfaAccumulator), the whitened eigenproblem (fit) and the
// projection of new data (SfaModel::transform). See sfa.hpp for the method.
#include "rcnav/kernels/sfa.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "detail/eigen_serial_scope.hpp"
#include "detail/huge_pages.hpp"
#include "detail/message.hpp"
#include "detail/ridge_lapack.hpp"
#include "detail/sfa_products.hpp"
#include "rcnav/kernels/error.hpp"

namespace rcnav::kernels {
namespace {

void require_fraction(double v, const char* field) {
  if (!(v >= 0.0 && v < 1.0))
    throw InvalidArgument(detail::message("SfaOptions: ", field, " = ", v, " must be in [0, 1)"));
}

// Makes the largest-magnitude entry of each column positive (eigenvector signs are arbitrary;
// this fixes them deterministically).
void fix_signs(MatrixXd& W) {
  for (Index j = 0; j < W.cols(); ++j) {
    Index at = 0;
    W.col(j).cwiseAbs().maxCoeff(&at);
    if (W(at, j) < 0.0) W.col(j) = -W.col(j);
  }
}

}  // namespace

void SfaOptions::validate() const {
  if (out_dim < 1)
    throw InvalidArgument(detail::message("SfaOptions: out_dim = ", out_dim, " must be >= 1"));
  require_fraction(relative_cutoff, "relative_cutoff");
  require_fraction(negative_tolerance, "negative_tolerance");
}

// --- SfaModel ---------------------------------------------------------------------------

SfaModel::SfaModel(VectorXd mean, VectorXd scale, MatrixXd weights, VectorXd delta,
                   Index dropped_dimensions)
    : mean_(std::move(mean)),
      scale_(std::move(scale)),
      delta_(std::move(delta)),
      weights_(std::move(weights)),
      dropped_(dropped_dimensions) {
  const Index n = weights_.rows(), k = weights_.cols();
  if (mean_.size() != n || scale_.size() != n || delta_.size() != k || n < 1 || k < 1)
    throw InvalidArgument(detail::message("SfaModel: shapes do not fit: mean ", mean_.size(),
                                          ", scale ", scale_.size(), ", weights ", n, " x ", k,
                                          ", delta ", delta_.size()));
  if (!mean_.allFinite() || !scale_.allFinite() || !weights_.allFinite() || !delta_.allFinite())
    throw InvalidArgument("SfaModel: parts hold NaN or Inf");
  if ((scale_.array() <= 0.0).any())
    throw InvalidArgument("SfaModel: scale holds a value <= 0");
  if (dropped_ < 0)
    throw InvalidArgument(detail::message("SfaModel: dropped_dimensions = ", dropped_, " < 0"));
}

MatrixXd SfaModel::transform(const Eigen::Ref<const MatrixXd>& X) const {
  if (X.cols() != inputs())
    throw InvalidArgument(detail::message("SfaModel::transform: X has ", X.cols(),
                                          " columns, the model ", inputs(), " inputs"));
  // y = ((x - mean) / scale)' W = x' E - mean' E with E = diag(1/scale) W: one GEMM.
  const MatrixXd E = scale_.cwiseInverse().asDiagonal() * weights_;
  const VectorXd offset = E.transpose() * mean_;
  return detail::chunked_affine_product(X, E, offset);
}

// --- SfaAccumulator -----------------------------------------------------------------------

SfaAccumulator::SfaAccumulator(Index features) : features_(features) {
  if (features < 1)
    throw InvalidArgument(detail::message("SfaAccumulator: features = ", features, " must be >= 1"));
  sums_.xx = GramAccumulator(features, 0);
  sums_.dd = GramAccumulator(features, 0);
  sums_.sum = VectorXd::Zero(features);
  sums_.last = VectorXd::Zero(features);
}

void SfaAccumulator::fold(Sums& sums, const MatrixXd& chunk, Index rows, MatrixXd& diff) {
  if (rows == 0) return;
  const Index n = chunk.cols();
  const auto S = chunk.topRows(rows);
  // Differences: the first row against the last row of the previous chunk (if any).
  const Index first = sums.has_last ? 0 : 1;
  const Index d_rows = rows - first;
  if (diff.rows() < rows || diff.cols() != n) {  // short series: small buffers
    diff.resize(rows, n);
    detail::advise_huge_pages(diff.data(), static_cast<std::size_t>(diff.size()) * sizeof(double));
  }
  {
    detail::EigenSerialScope serial;
    if (sums.has_last) diff.row(0) = S.row(0) - sums.last.transpose();
    if (rows > 1) diff.middleRows(1 - first, rows - 1) = S.bottomRows(rows - 1) - S.topRows(rows - 1);
  }
  sums.xx.add(S, MatrixXd(rows, 0));
  if (d_rows > 0) sums.dd.add(diff.topRows(d_rows), MatrixXd(d_rows, 0));
  {
    detail::EigenSerialScope serial;
    sums.sum += S.colwise().sum().transpose();
  }
  sums.last = S.row(rows - 1).transpose();
  sums.has_last = true;
}

void SfaAccumulator::add(const Eigen::Ref<const MatrixXd>& block) {
  if (block.cols() != features_)
    throw InvalidArgument(detail::message("SfaAccumulator::add: block has ", block.cols(),
                                          " columns, expected features = ", features_));
  if (block.rows() == 0) return;
  if (!block.allFinite()) {
    for (Index r = 0; r < block.rows(); ++r)
      for (Index c = 0; c < block.cols(); ++c)
        if (!std::isfinite(block(r, c)))
          throw InvalidArgument(detail::message("SfaAccumulator::add: row ", samples_ + r,
                                                ", column ", c, " = ", block(r, c),
                                                " is not finite"));
  }
  if (samples_ == 0) shift_ = block.row(0).transpose();
  if (!segment_open_) ++segments_, segment_open_ = true;
  // The chunk buffer grows to kSfaChunkRows only when that many rows come: fresh pages cost a
  // fault each, and two full-size buffers (40 MB at n = 317) were most of a 3,000-row fit.
  if (const Index need = std::min(kSfaChunkRows, pending_rows_ + block.rows()); pending_.rows() < need) {
    pending_.conservativeResize(need, features_);
    detail::advise_huge_pages(pending_.data(), static_cast<std::size_t>(pending_.size()) * sizeof(double));
  }
  Index r = 0;
  while (r < block.rows()) {
    const Index take = std::min(block.rows() - r, kSfaChunkRows - pending_rows_);
    pending_.middleRows(pending_rows_, take) =
        block.middleRows(r, take).rowwise() - shift_.transpose();
    pending_rows_ += take;
    r += take;
    if (pending_rows_ == kSfaChunkRows) {
      fold(sums_, pending_, pending_rows_, diff_);
      pending_rows_ = 0;
    }
  }
  samples_ += block.rows();
}

void SfaAccumulator::start_segment() {
  if (!segment_open_) return;
  fold(sums_, pending_, pending_rows_, diff_);
  pending_rows_ = 0;
  sums_.has_last = false;
  segment_open_ = false;
}

Index SfaAccumulator::differences() const noexcept { return samples_ - segments_; }

SfaModel SfaAccumulator::fit(const SfaOptions& options) const {
  options.validate();
  const Index n = features_, T = samples_, n_diff = differences();
  if (n_diff < 1)
    throw InvalidArgument(detail::message("SfaAccumulator::fit: ", T, " samples in ", segments_,
                                          " segments; SFA needs at least one difference (a segment "
                                          "of 2 samples)"));
  if (options.out_dim > n)
    throw InvalidArgument(detail::message("SfaOptions: out_dim = ", options.out_dim,
                                          " exceeds the ", n, " input dimensions"));
  Sums sums = sums_;
  MatrixXd diff;
  fold(sums, pending_, pending_rows_, diff);

  detail::EigenSerialScope serial;  // the n x n algebra below is small; keep it deterministic
  const double inv_T = 1.0 / static_cast<double>(T);
  const VectorXd m = sums.sum * inv_T;  // mean of the shifted rows
  MatrixXd B = sums.xx.xtx() * inv_T - m * m.transpose();
  MatrixXd A = sums.dd.xtx() / static_cast<double>(n_diff);

  // Standardise (thesis: zero mean, unit variance per input). Constant inputs keep scale 1.
  VectorXd scale(n);
  for (Index i = 0; i < n; ++i) {
    const double v = B(i, i);
    scale(i) = v > 0.0 ? std::sqrt(v) : 1.0;
  }
  const VectorXd inv = scale.cwiseInverse();
  B = inv.asDiagonal() * B * inv.asDiagonal();
  A = inv.asDiagonal() * A * inv.asDiagonal();

  // Whitening of the non-degenerate subspace of B.
  MatrixXd V = B;
  const VectorXd s = detail::symmetric_eigen_inplace(V);  // ascending
  const double s_max = s(n - 1);
  if (!s.allFinite() || !(s_max > 0.0))
    throw NumericalError(detail::message("SFA: the input covariance has no positive eigenvalue "
                                         "(largest = ", s_max, "): is the input constant?"));
  Index first_kept = 0;
  while (first_kept < n && s(first_kept) <= options.relative_cutoff * s_max) ++first_kept;
  const Index kept = n - first_kept;
  if (kept < options.out_dim)
    throw NumericalError(detail::message(
        "SFA: out_dim = ", options.out_dim, " exceeds the ", kept,
        " non-degenerate input dimensions (", first_kept,
        " covariance eigenvalues <= relative_cutoff ", options.relative_cutoff, " x largest)"));
  const MatrixXd P =
      V.rightCols(kept) * s.tail(kept).cwiseSqrt().cwiseInverse().asDiagonal();  // n x kept

  // Slowness in the whitened space: ordinary symmetric eigenproblem, ascending.
  MatrixXd U = P.transpose() * A * P;
  const VectorXd lambda = detail::symmetric_eigen_inplace(U);
  const double scale_l = std::max(std::abs(lambda(0)), std::abs(lambda(kept - 1)));
  if (!lambda.allFinite())
    throw NumericalError("SFA: the derivative covariance has NaN eigenvalues");
  if (lambda(0) < -options.negative_tolerance * scale_l)
    throw NumericalError(detail::message("SFA: negative eigenvalue ", lambda(0),
                                         " of the whitened derivative covariance (largest ",
                                         lambda(kept - 1), ")"));
  MatrixXd W = P * U.leftCols(options.out_dim);
  fix_signs(W);
  const VectorXd delta = lambda.head(options.out_dim).cwiseMax(0.0);
  return SfaModel(shift_ + m, std::move(scale), std::move(W), delta, first_kept);
}

SfaModel fit_sfa(const Eigen::Ref<const MatrixXd>& X, const SfaOptions& options) {
  SfaAccumulator acc(X.cols());
  acc.add(X);
  return acc.fit(options);
}

}  // namespace rcnav::kernels
