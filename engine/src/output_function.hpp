#pragma once
// Internal: the post-processing g of one output vector, in place.
#include "rcnav/engine/reservoir_spec.hpp"

namespace rcnav::engine::detail {

// Identity, WTA (2.21) or thresholded WTA (2.22) of y (the outputs of one time step).
template <class V>
void apply_output_function(V&& y, OutputFunction g, double theta) {
  if (g == OutputFunction::Identity || y.size() == 0) return;
  Index best = 0;
  bool unique = true;
  for (Index i = 1; i < y.size(); ++i) {
    if (y(i) > y(best)) {
      best = i;
      unique = true;
    } else if (!(y(i) < y(best))) {
      unique = false;  // a tie with the current maximum (or a NaN): no strict winner yet
    }
  }
  // The loop's ties are only with the running maximum; a strict winner must beat all others.
  if (unique)
    for (Index i = 0; i < y.size(); ++i)
      if (i != best && !(y(best) > y(i))) unique = false;
  const bool winner = unique && (g == OutputFunction::Wta || y(best) > theta);
  for (Index i = 0; i < y.size(); ++i) y(i) = (winner && i == best) ? 1.0 : -1.0;
}

}  // namespace rcnav::engine::detail
