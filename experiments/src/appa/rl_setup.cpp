#include "appa/rl_setup.hpp"

#include <string>

#include <fmt/format.h>

#include "common/epuck_recording.hpp"
#include "common/protocol.hpp"
#include "rcnav/kernels/error.hpp"

namespace rcnav::experiments::appa {

engine::CriticMemory parse_critic_memory(const std::string& text) {
  if (text == "reservoir") return engine::CriticMemory::Reservoir;
  if (text == "no_recurrence") return engine::CriticMemory::NoRecurrence;
  if (text == "feedforward") return engine::CriticMemory::Feedforward;
  throw InvalidArgument("critic.memory: '" + text + "' is not reservoir, no_recurrence or feedforward");
}

const char* critic_memory_name(engine::CriticMemory memory) noexcept {
  switch (memory) {
    case engine::CriticMemory::NoRecurrence: return "no_recurrence";
    case engine::CriticMemory::Feedforward: return "feedforward";
    default: return "reservoir";
  }
}

RlSetup rl_setup_from_config(const Config& c) {
  RlSetup s;
  s.map = c.string("arena.map");
  s.arena.robot = epuck_options_from_config(c);
  s.arena.stimulus = c.number_in("arena.stimulus", 1e-9, 1e9);
  s.arena.stimulus_steps = c.integer_in("arena.stimulus_steps", 0, 1000);
  s.arena.max_steps = c.integer_in("arena.max_steps", 1, 100000);
  s.arena.hold_steps = static_cast<int>(c.integer_in("arena.hold_steps", 1, 1000));
  s.arena.heading_deg = c.number_in("arena.heading_deg", -360.0, 360.0);
  s.arena.heading_noise_deg = c.number_in("arena.heading_noise_deg", 0.0, 360.0);
  s.arena.validate();

  auto& L = s.learning;
  L.critic.reservoir = reservoir_from_config(c);
  L.critic.memory = parse_critic_memory(c.string("critic.memory"));
  L.schedule.values = c.numbers("learning.epsilon");
  L.schedule.ends.clear();
  for (auto e : c.integers("learning.epsilon_ends")) L.schedule.ends.push_back(static_cast<Index>(e));
  try {
    L.schedule.validate();
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(std::string("learning.epsilon / learning.epsilon_ends: ") + e.what());
  }
  L.refit_every = c.integer_in("learning.refit_every", 1, 100'000'000);
  L.window = c.integer_in("learning.window", 1, 100'000'000);
  L.returns.horizon = c.integer_in("learning.horizon", 0, 100000);
  L.returns.gamma = c.number_in("learning.gamma", 0.0, 1.0);
  const std::string tail = c.string("learning.tail");
  if (tail == "absorbing") L.returns.tail = engine::TailRule::Absorbing;
  else if (tail == "truncated") L.returns.tail = engine::TailRule::Truncated;
  else throw InvalidArgument("learning.tail: '" + tail + "' is not absorbing or truncated");
  L.exclude_explored = c.boolean("learning.exclude_explored");
  L.validate();

  s.bin = c.integer_in("scoring.bin", 1, 100'000'000);
  s.final_episodes = c.integer_in("scoring.final_episodes", 2, 100000);
  s.follow_share = c.number_in("scoring.follow_share", 0.0, 1.0);
  s.prefer_ratio = c.number_in("scoring.prefer_ratio", 1.0, 1e9);
  s.trajectories = c.integer_in("scoring.trajectories", 0, 100000);
  return s;
}

}  // namespace rcnav::experiments::appa
