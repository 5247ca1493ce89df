#include "sensor_inputs.hpp"

#include <fmt/format.h>

#include "rcnav/kernels/error.hpp"

namespace rcnav::experiments::ch3 {

void fill_inputs(const InputLayout& layout, const sims::Observation& obs, double* u) {
  const auto n = static_cast<std::size_t>(layout.sensors);
  if (obs.distance.size() != n || (layout.colour && obs.colour.size() != n))
    throw InvalidArgument(fmt::format("observation has {} distance / {} colour readings, the network expects {}",
                                      obs.distance.size(), obs.colour.size(), n));
  for (std::size_t i = 0; i < n; ++i) *u++ = obs.distance[i];
  if (layout.colour)
    for (std::size_t i = 0; i < n; ++i) *u++ = obs.colour[i];
  if (layout.behaviour) *u = obs.behaviour;
}

}  // namespace rcnav::experiments::ch3
