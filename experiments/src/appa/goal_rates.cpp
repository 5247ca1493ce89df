#include "appa/goal_rates.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "rcnav/kernels/error.hpp"

namespace rcnav::experiments::appa {

double goal_rate(const std::vector<engine::EpisodeRecord>& episodes, int outcome, Index begin, Index end, Index bin) {
  if (bin < 1) throw InvalidArgument(fmt::format("goal_rate: bin {} must be >= 1", bin));
  if (begin < 0 || end <= begin) throw InvalidArgument(fmt::format("goal_rate: slot [{}, {}) is empty or negative", begin, end));
  Index count = 0;
  for (const auto& e : episodes) {
    const Index last = e.first_timestep + e.length - 1;
    if (e.outcome == outcome && last >= begin && last < end) ++count;
  }
  return static_cast<double>(count) * static_cast<double>(bin) / static_cast<double>(end - begin);
}

std::vector<double> goals_per_bin(const std::vector<engine::EpisodeRecord>& episodes, int outcome, Index total, Index bin) {
  if (bin < 1) throw InvalidArgument(fmt::format("goals_per_bin: bin {} must be >= 1", bin));
  std::vector<double> out;
  for (Index b = 0; b < total; b += bin) out.push_back(goal_rate(episodes, outcome, b, std::min(total, b + bin), bin));
  return out;
}

}  // namespace rcnav::experiments::appa
