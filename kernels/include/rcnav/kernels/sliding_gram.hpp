#pragma once
// SlidingGram: the Gram sums X'X, X'Y and Y'Y of a sliding window of rows, kept current by a
// rank-k update when rows arrive at the new end and a rank-k downdate when rows leave at the
// old end, instead of summing the whole window again after every change.
//
// Why: approximate policy iteration (Appendix A) refits a ridge readout on the most recent
// E = 50,000 samples every I = 1,500 new ones. An update plus a downdate costs O(I n^2); a sum
// over the window O(E n^2), 17 times more at those sizes.
//
// Rounding: a downdate subtracts sums that were once added, so the rounding errors of rows
// long gone stay behind and grow with the rows that passed through. Two rules replace the
// updated sums by an exact rebuild from the stored rows at the next sync():
//  - periodic: once `rebuild_after` rows have left since the last rebuild (by default the
//    capacity: once per turnover of a full window, which adds about half the update cost);
//  - drift guard: once the squared norms of the rows added and removed since the last rebuild
//    exceed kDriftRatio times those of the rows now held. This catches cancellation (large
//    rows that left, small ones that stay) long before the periodic rule would.
//
// Laziness: push() and pop_oldest() only move rows into and out of a ring buffer; sync()
// (called by gram()) folds in one update of every row pushed and one downdate of every row
// popped since the last sync, so the products stay large blocks.
//
// Threads: the block sums are GramAccumulator::add's (rcnav::kernel_threads(), bit-identical
// for any thread count), applied in a fixed order, so the totals do not depend on threads.
// Memory: capacity x (features + outputs) doubles for the rows.
#include "rcnav/kernels/ridge.hpp"
#include "rcnav/kernels/types.hpp"

namespace rcnav::kernels {

struct SlidingGramOptions {
  Index capacity = 0;       // most rows held at once (the ring buffer), >= 1
  Index rebuild_after = 0;  // exact rebuild once this many rows left since the last; 0 = capacity

  // Throws InvalidArgument naming the field (capacity < 1, rebuild_after < 0).
  void validate() const;
};

class SlidingGram {
 public:
  // Rebuild once the rows added and removed since the last rebuild carry this many times the
  // squared norm of the rows held: the error left by cancellation is then at most about
  // kDriftRatio * 1e-16 of the sums, far inside the 1e-9 the tests ask.
  static constexpr double kDriftRatio = 1e3;

  // features >= 1, outputs >= 0 (InvalidArgument otherwise). Allocates the ring buffer.
  SlidingGram(Index features, Index outputs, const SlidingGramOptions& options);

  // Appends rows (the newest last): X_block rows x features, Y_block rows x outputs.
  // InvalidArgument, with the window unchanged, for mismatched shapes, a NaN/Inf entry (named)
  // or when size() + rows > capacity() (pop_oldest first).
  void push(const Eigen::Ref<const MatrixXd>& X_block, const Eigen::Ref<const MatrixXd>& Y_block);
  // Removes the `count` oldest rows; 0 <= count <= size(), else InvalidArgument.
  void pop_oldest(Index count);

  Index features() const noexcept { return features_; }
  Index outputs() const noexcept { return outputs_; }
  Index capacity() const noexcept { return capacity_; }
  Index size() const noexcept { return end_ - begin_; }
  // Rows ever pushed: the rows held are numbers [pushed() - size(), pushed()).
  Index pushed() const noexcept { return end_; }

  // The rows held, oldest first (copies; for checks).
  MatrixXd window_x() const;
  MatrixXd window_y() const;

  // Sums of exactly the rows held (samples() == size()), synced first. The reference stays
  // valid until the next push, pop_oldest, sync or rebuild.
  const GramAccumulator& gram();
  // Brings the sums up to date (update, downdate, or a rebuild by the rules above).
  void sync();
  // Recomputes the sums from the stored rows.
  void rebuild();
  // Exact rebuilds so far (by either rule, by rebuild(), and the empty-window case).
  Index rebuilds() const noexcept { return rebuilds_; }

 private:
  // Adds (sign = +1) or subtracts (sign = -1) the sums of rows [first, last).
  void apply(Index first, Index last, double sign);
  // Sums of rows [first, last) into a fresh accumulator (one or two contiguous ring pieces).
  GramAccumulator sums_of(Index first, Index last) const;
  double mass(Index first, Index last) const;  // sum of squared row norms of X and Y
  Index slot(Index row) const noexcept { return row % capacity_; }

  Index features_ = 0, outputs_ = 0, capacity_ = 0, rebuild_after_ = 0;
  MatrixXd X_, Y_;    // the ring: row r lives in slot(r)
  VectorXd mass_;     // squared norm of each stored row (x and y parts)
  Index begin_ = 0, end_ = 0;                  // rows held: [begin_, end_)
  Index counted_begin_ = 0, counted_end_ = 0;  // rows in the sums: [counted_begin_, counted_end_)
  MatrixXd xtx_, xty_;
  VectorXd yty_;
  double churn_ = 0.0;         // squared norms added and removed since the last rebuild
  Index left_since_rebuild_ = 0;
  Index rebuilds_ = 0;
  GramAccumulator gram_;       // from_sums of the totals, refreshed by gram()
  bool gram_current_ = false;
};

}  // namespace rcnav::kernels
