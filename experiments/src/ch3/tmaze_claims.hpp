#pragma once
// Claim checks of ch3.tmaze, apart from the experiment so a test can feed them.
#include <string>
#include <vector>

#include "rcnav/experiments/result.hpp"

namespace rcnav::experiments::ch3 {

// One table cell (maze x robot model): mean(left, right) success % at the lowest and the
// highest test noise.
struct NoiseCell {
  std::string name;  // e.g. "B-7"
  double low_noise = 0.0, high_noise = 0.0;
  double drop() const noexcept { return low_noise - high_noise; }
};

// "more noise hurts maze B with 7 sensors most" (Sec. 3.3.3: "up to 13 %"): cells[target]'s drop
// from the lowest to the highest noise is positive and larger than every other cell's.
Claim noise_hurts_most_claim(const std::vector<NoiseCell>& cells, std::size_t target, double low_pct, double high_pct);

}  // namespace rcnav::experiments::ch3
