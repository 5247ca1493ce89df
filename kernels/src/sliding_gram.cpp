// SlidingGram: a ring buffer of rows with lazily updated and downdated Gram sums.
#include "rcnav/kernels/sliding_gram.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "detail/ridge_checks.hpp"
#include "rcnav/kernels/error.hpp"

namespace rcnav::kernels {
namespace {

std::string shape(Index r, Index c) { return std::to_string(r) + " x " + std::to_string(c); }

void require_finite(const Eigen::Ref<const MatrixXd>& M, const char* name) {
  if (M.allFinite()) return;
  for (Index c = 0; c < M.cols(); ++c)
    for (Index r = 0; r < M.rows(); ++r)
      if (!std::isfinite(M(r, c)))
        throw InvalidArgument("SlidingGram::push: " + std::string(name) + "(" + std::to_string(r) +
                              ", " + std::to_string(c) + ") = " + detail::format_number(M(r, c)) +
                              " is not finite");
}

}  // namespace

void SlidingGramOptions::validate() const {
  if (capacity < 1)
    throw InvalidArgument("SlidingGramOptions: capacity = " + std::to_string(capacity) +
                          " must be >= 1");
  if (rebuild_after < 0)
    throw InvalidArgument("SlidingGramOptions: rebuild_after = " + std::to_string(rebuild_after) +
                          " must be >= 0 (0 = capacity)");
}

SlidingGram::SlidingGram(Index features, Index outputs, const SlidingGramOptions& options) {
  options.validate();
  if (features < 1)
    throw InvalidArgument("SlidingGram: features = " + std::to_string(features) + " must be >= 1");
  if (outputs < 0)
    throw InvalidArgument("SlidingGram: outputs = " + std::to_string(outputs) + " must be >= 0");
  features_ = features;
  outputs_ = outputs;
  capacity_ = options.capacity;
  rebuild_after_ = options.rebuild_after > 0 ? options.rebuild_after : options.capacity;
  X_.resize(capacity_, features_);
  Y_.resize(capacity_, outputs_);
  mass_.resize(capacity_);
  xtx_ = MatrixXd::Zero(features_, features_);
  xty_ = MatrixXd::Zero(features_, outputs_);
  yty_ = VectorXd::Zero(outputs_);
}

void SlidingGram::push(const Eigen::Ref<const MatrixXd>& X_block,
                       const Eigen::Ref<const MatrixXd>& Y_block) {
  if (X_block.cols() != features_ || Y_block.cols() != outputs_ ||
      X_block.rows() != Y_block.rows())
    throw InvalidArgument("SlidingGram::push: blocks X " + shape(X_block.rows(), X_block.cols()) +
                          " and Y " + shape(Y_block.rows(), Y_block.cols()) +
                          " do not fit features = " + std::to_string(features_) +
                          ", outputs = " + std::to_string(outputs_) + " (same rows needed)");
  const Index k = X_block.rows();
  if (k == 0) return;
  if (size() + k > capacity_)
    throw InvalidArgument("SlidingGram::push: " + std::to_string(k) + " rows do not fit: " +
                          std::to_string(size()) + " held, capacity " +
                          std::to_string(capacity_) + " (pop_oldest first)");
  require_finite(X_block, "X_block");
  require_finite(Y_block, "Y_block");
  // The slots about to be written may still hold popped rows that the sums count: take them
  // out first (rare: only when more rows arrive between syncs than the free space).
  if (end_ + k > counted_begin_ + capacity_) sync();

  for (Index i = 0; i < k; ++i) {
    const Index s = slot(end_ + i);
    X_.row(s) = X_block.row(i);
    Y_.row(s) = Y_block.row(i);
    mass_(s) = X_block.row(i).squaredNorm() + Y_block.row(i).squaredNorm();
  }
  end_ += k;
  gram_current_ = false;
}

void SlidingGram::pop_oldest(Index count) {
  if (count < 0 || count > size())
    throw InvalidArgument("SlidingGram::pop_oldest: count = " + std::to_string(count) +
                          " must be in [0, " + std::to_string(size()) + "] (the rows held)");
  begin_ += count;
  if (count > 0) gram_current_ = false;
}

MatrixXd SlidingGram::window_x() const {
  MatrixXd out(size(), features_);
  for (Index r = begin_; r < end_; ++r) out.row(r - begin_) = X_.row(slot(r));
  return out;
}

MatrixXd SlidingGram::window_y() const {
  MatrixXd out(size(), outputs_);
  for (Index r = begin_; r < end_; ++r) out.row(r - begin_) = Y_.row(slot(r));
  return out;
}

double SlidingGram::mass(Index first, Index last) const {
  double m = 0.0;
  for (Index r = first; r < last; ++r) m += mass_(slot(r));
  return m;
}

GramAccumulator SlidingGram::sums_of(Index first, Index last) const {
  GramAccumulator g(features_, outputs_);
  while (first < last) {  // at most two contiguous pieces of the ring
    const Index s = slot(first);
    const Index n = std::min(last - first, capacity_ - s);
    g.add(X_.middleRows(s, n), Y_.middleRows(s, n));
    first += n;
  }
  return g;
}

void SlidingGram::apply(Index first, Index last, double sign) {
  if (first >= last) return;
  const GramAccumulator g = sums_of(first, last);
  xtx_ += sign * g.xtx();
  xty_ += sign * g.xty();
  yty_ += sign * g.yty();
}

void SlidingGram::sync() {
  if (counted_begin_ == begin_ && counted_end_ == end_) return;
  // Counted rows that were popped leave; held rows not yet counted arrive. Rows pushed and
  // popped between two syncs were never counted and are skipped.
  const Index remove_last = std::min(begin_, counted_end_);
  const Index add_first = std::max(counted_end_, begin_);
  const Index leaving = std::max<Index>(0, remove_last - counted_begin_);
  const double churn =
      churn_ + mass(counted_begin_, remove_last) + mass(add_first, end_);
  if (left_since_rebuild_ + leaving >= rebuild_after_ || churn > kDriftRatio * mass(begin_, end_)) {
    rebuild();
    return;
  }
  apply(add_first, end_, 1.0);
  apply(counted_begin_, remove_last, -1.0);
  churn_ = churn;
  left_since_rebuild_ += leaving;
  counted_begin_ = begin_;
  counted_end_ = end_;
  gram_current_ = false;
}

void SlidingGram::rebuild() {
  const GramAccumulator g = sums_of(begin_, end_);
  xtx_ = g.xtx();
  xty_ = g.xty();
  yty_ = g.yty();
  counted_begin_ = begin_;
  counted_end_ = end_;
  churn_ = 0.0;
  left_since_rebuild_ = 0;
  ++rebuilds_;
  gram_current_ = false;
}

const GramAccumulator& SlidingGram::gram() {
  sync();
  if (!gram_current_) {
    gram_ = GramAccumulator::from_sums(xtx_, xty_, yty_, size());
    gram_current_ = true;
  }
  return gram_;
}

}  // namespace rcnav::kernels
