#pragma once
// Finite-horizon Monte-Carlo targets of (A.4) for the Q-critic:
//
//   yhat[t] = r[t] + gamma r[t+1] + gamma^2 r[t+2] + ... + gamma^h r[t+h]
//
// that is h + 1 rewards, as the equation is printed; r[t] is the reward of the step taken at t.
// The thesis does not say what stands for the rewards past the end of an episode when fewer
// than h remain (docs/appA.md); TailRule chooses.
#include <span>

#include "rcnav/kernels/types.hpp"

namespace rcnav::engine {

enum class TailRule {
  // The end state is absorbing and keeps paying the episode's tail reward (Transition::
  // tail_reward) each step up to the horizon: 0 at the goal, -1 after a collision or a time-out.
  // With gamma = 1 the target is then -min(h + 1, steps to the goal), a shortest-path value
  // that never rewards ending early by crashing. The default.
  Absorbing,
  // Only the rewards seen are summed (min(h, remaining steps)); REPRODUCTION.md's suggestion.
  // With -1 per step it makes an early collision look better than a late goal.
  Truncated,
};

struct ReturnOptions {
  Index horizon = 40;   // h (A.3.1)
  double gamma = 1.0;   // discount (A.3.1: a shortest-path problem)
  TailRule tail = TailRule::Absorbing;

  // Throws InvalidArgument naming the field: horizon < 0, gamma outside [0, 1] or NaN.
  void validate() const;
};

// Targets of one episode: rewards[t] for t = 0..T-1, tail_reward per step after the end (used
// by TailRule::Absorbing). Returns T values. InvalidArgument for a non-finite reward or tail.
VectorXd monte_carlo_targets(std::span<const double> rewards, double tail_reward,
                             const ReturnOptions& options);

}  // namespace rcnav::engine
