#pragma once
// Goal counts of a learning run (Fig. A.6): goals reached per `bin` timesteps via the left and
// the right side. An episode counts in the time slot of its last step.
#include <vector>

#include "rcnav/engine/policy_iteration.hpp"

namespace rcnav::experiments::appa {

// Goals with `outcome` among the episodes whose last step lies in [begin, end), scaled to
// goals per `bin` timesteps: count * bin / (end - begin). InvalidArgument unless
// 0 <= begin < end and bin >= 1.
double goal_rate(const std::vector<engine::EpisodeRecord>& episodes, int outcome, Index begin, Index end, Index bin);

// goal_rate over consecutive slots [k bin, (k + 1) bin) of [0, total): ceil(total / bin)
// values (the last slot may be shorter; it is scaled to `bin`).
std::vector<double> goals_per_bin(const std::vector<engine::EpisodeRecord>& episodes, int outcome, Index total, Index bin);

}  // namespace rcnav::experiments::appa
