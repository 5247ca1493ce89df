#pragma once
// The T-maze's cue-to-turn gap (thesis 3.3.3, Figs 3.12 and 3.13): how many steps the network
// carries the sign's side between losing sight of the sign and starting to turn at the junction.
#include <optional>

#include "rcnav/sims/recording.hpp"

namespace rcnav::experiments::ch3 {

// Steps from the last step at which any colour sensor sees the red sign (colour class Red of the
// noisy code) to the first later step whose commanded turn goes toward `left` ? left : right by
// at least `turn_deg` degrees (+ = left). Empty when the sign is never seen or no such turn follows.
std::optional<int> cue_to_turn_gap(const sims::Recording& rec, bool left, double turn_deg);

}  // namespace rcnav::experiments::ch3
