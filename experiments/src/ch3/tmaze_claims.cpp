#include "ch3/tmaze_claims.hpp"

#include <fmt/format.h>

namespace rcnav::experiments::ch3 {

Claim noise_hurts_most_claim(const std::vector<NoiseCell>& cells, std::size_t target, double low_pct, double high_pct) {
  bool pass = target < cells.size() && cells[target].drop() > 0.0;
  std::string ev;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (target < cells.size() && i != target) pass = pass && cells[target].drop() > cells[i].drop();
    ev += fmt::format("{}{}: {:.1f} -> {:.1f} %", i ? "; " : "", cells[i].name, cells[i].low_noise, cells[i].high_noise);
  }
  const std::string name = target < cells.size() ? cells[target].name : std::string("(missing)");
  return {"more sensor noise hurts maze " + name + " most", pass,
          fmt::format("mean(left, right) success at {:g} -> {:g} % noise: {} (pass: {}'s drop positive and the "
                      "largest of all cells)",
                      low_pct, high_pct, ev, name)};
}

}  // namespace rcnav::experiments::ch3
