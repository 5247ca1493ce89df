#pragma once
// The configuration of the Appendix A experiments, read from their TOML tables:
//   [robot]     variant, dynamics, slip_noise (common/epuck_recording.hpp)
//   [arena]     map, stimulus, stimulus_steps, max_steps, hold_steps, heading_deg, heading_noise_deg
//   [reservoir] ReservoirSpec fields (Table A.1)
//   [critic]    memory = "reservoir" | "no_recurrence" (Wrr = 0) | "feedforward" (Wrr = 0, leak 1)
//   [learning]  epsilon, epsilon_ends, refit_every, window, horizon, gamma, tail, exclude_explored
//   [scoring]   bin, final_episodes, follow_share, prefer_ratio, trajectories
#include <string>

#include "appa/arena_environment.hpp"
#include "rcnav/engine/policy_iteration.hpp"
#include "rcnav/experiments/config.hpp"

namespace rcnav::experiments::appa {

struct RlSetup {
  std::string map;                      // arena world name
  ArenaOptions arena;
  engine::PolicyIterationOptions learning;  // critic, schedule, returns, I, E (seeds set per run)
  Index bin = 2000;                     // goal counts per `bin` timesteps (Fig. A.6)
  Index final_episodes = 40;            // greedy episodes of the final policy per run, cues alternating
  double follow_share = 0.75;           // claim: share of cued-goal endings per cue at least this
  double prefer_ratio = 2.0;            // claim: one side's goals at least this many times the other's
  Index trajectories = 20;              // episodes drawn per trajectory figure
};

// Reads and validates every key above; InvalidArgument naming the key and the value.
RlSetup rl_setup_from_config(const Config& config);

engine::CriticMemory parse_critic_memory(const std::string& text);  // InvalidArgument naming critic.memory
const char* critic_memory_name(engine::CriticMemory memory) noexcept;

}  // namespace rcnav::experiments::appa
