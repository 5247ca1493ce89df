#include "recording_data.hpp"

#include <cmath>

#include <fmt/format.h>

#include "rcnav/kernels/error.hpp"

namespace rcnav::experiments::ch3 {

MatrixXd recording_inputs(const sims::Recording& rec, const InputLayout& layout) {
  const Index T = static_cast<Index>(rec.size());
  const Index n = layout.sensors;
  if (rec.n_distance() != n || (layout.colour && rec.n_colour() != n))
    throw InvalidArgument(fmt::format("recording has {} distance / {} colour sensors, the network expects {}",
                                      rec.n_distance(), rec.n_colour(), n));
  MatrixXd u(T, layout.size());
  for (Index t = 0; t < T; ++t) {
    Index c = 0;
    for (Index i = 0; i < n; ++i) u(t, c++) = rec.distance()[static_cast<std::size_t>(t * n + i)];
    if (layout.colour)
      for (Index i = 0; i < n; ++i) u(t, c++) = rec.colour()[static_cast<std::size_t>(t * n + i)];
    if (layout.behaviour) u(t, c) = rec.behaviour()[static_cast<std::size_t>(t)];
  }
  return u;
}

MatrixXd recording_targets(const sims::Recording& rec, Index outputs) {
  if (outputs < 1 || outputs > 2) throw InvalidArgument(fmt::format("outputs: {} must be 1 or 2", outputs));
  const Index T = static_cast<Index>(rec.size());
  MatrixXd y(T, outputs);
  for (Index t = 0; t < T; ++t)
    for (Index j = 0; j < outputs; ++j) y(t, j) = rec.action()[static_cast<std::size_t>(2 * t + j)];
  return y;
}

double mean_abs_step(const std::vector<double>& signal) {
  if (signal.size() < 2) return NAN;
  double s = 0.0;
  for (std::size_t t = 1; t < signal.size(); ++t) s += std::abs(signal[t] - signal[t - 1]);
  return s / static_cast<double>(signal.size() - 1);
}

}  // namespace rcnav::experiments::ch3
