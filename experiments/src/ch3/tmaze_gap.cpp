#include "ch3/tmaze_gap.hpp"

#include "rcnav/sims/colour.hpp"

namespace rcnav::experiments::ch3 {

std::optional<int> cue_to_turn_gap(const sims::Recording& rec, bool left, double turn_deg) {
  const auto nc = static_cast<std::size_t>(rec.n_colour());
  std::optional<std::size_t> last_seen;
  for (std::size_t t = 0; t < rec.size(); ++t)
    for (std::size_t i = 0; i < nc; ++i)
      if (sims::colour_from_code(rec.colour()[t * nc + i]) == sims::Colour::Red) last_seen = t;
  if (!last_seen) return std::nullopt;
  const double toward = left ? 1.0 : -1.0;
  for (std::size_t t = *last_seen + 1; t < rec.size(); ++t)
    if (toward * rec.action()[2 * t] >= turn_deg) return static_cast<int>(t - *last_seen);
  return std::nullopt;
}

}  // namespace rcnav::experiments::ch3
