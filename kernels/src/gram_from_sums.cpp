// GramAccumulator::from_sums: wraps sums computed elsewhere (the sliding window's totals) so
// that ridge_solve and RidgePath take them like any accumulated Gram matrix.
#include <string>
#include <utility>

#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/ridge.hpp"

namespace rcnav::kernels {

GramAccumulator GramAccumulator::from_sums(MatrixXd xtx, MatrixXd xty, VectorXd yty,
                                           Index samples) {
  const Index n = xtx.rows();
  if (n < 1 || xtx.cols() != n)
    throw InvalidArgument("GramAccumulator::from_sums: xtx is " + std::to_string(xtx.rows()) +
                          " x " + std::to_string(xtx.cols()) + ", must be square with >= 1 rows");
  if (xty.rows() != n || yty.size() != xty.cols())
    throw InvalidArgument("GramAccumulator::from_sums: xty is " + std::to_string(xty.rows()) +
                          " x " + std::to_string(xty.cols()) + " and yty has " +
                          std::to_string(yty.size()) + " values; need " + std::to_string(n) +
                          " rows and one yty value per xty column");
  if (samples < 0)
    throw InvalidArgument("GramAccumulator::from_sums: samples = " + std::to_string(samples) +
                          " must be >= 0");
  for (Index j = 0; j < n; ++j)  // keep the invariant: X'X is stored full and symmetric
    for (Index i = j + 1; i < n; ++i) xtx(i, j) = xtx(j, i);
  if (!xtx.allFinite() || !xty.allFinite() || !yty.allFinite())
    throw InvalidArgument("GramAccumulator::from_sums: the sums are not finite");
  GramAccumulator g;
  g.xtx_ = std::move(xtx);
  g.xty_ = std::move(xty);
  g.yty_ = std::move(yty);
  g.samples_ = samples;
  return g;
}

}  // namespace rcnav::kernels
