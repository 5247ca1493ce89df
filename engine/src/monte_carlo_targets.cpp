// Finite-horizon Monte-Carlo targets (A.4). A direct sum per step: episodes are short (60
// steps, h = 40), and a running-sum recursion would only add rounding.
#include "rcnav/engine/monte_carlo_targets.hpp"

#include <cmath>

#include <fmt/format.h>

#include "rcnav/kernels/error.hpp"

namespace rcnav::engine {

void ReturnOptions::validate() const {
  if (horizon < 0) throw InvalidArgument(fmt::format("horizon: {} must be >= 0", horizon));
  if (!(gamma >= 0.0 && gamma <= 1.0))
    throw InvalidArgument(fmt::format("gamma: {} must be in [0, 1]", gamma));
}

VectorXd monte_carlo_targets(std::span<const double> rewards, double tail_reward,
                             const ReturnOptions& options) {
  options.validate();
  const Index T = static_cast<Index>(rewards.size());
  for (Index t = 0; t < T; ++t)
    if (!std::isfinite(rewards[static_cast<std::size_t>(t)]))
      throw InvalidArgument(fmt::format("rewards[{}]: {} is not finite", t,
                                        rewards[static_cast<std::size_t>(t)]));
  if (!std::isfinite(tail_reward))
    throw InvalidArgument(fmt::format("tail_reward: {} is not finite", tail_reward));
  const bool absorbing = options.tail == TailRule::Absorbing;
  VectorXd y(T);
  for (Index t = 0; t < T; ++t) {
    double sum = 0.0, discount = 1.0;
    for (Index k = 0; k <= options.horizon; ++k) {
      const Index j = t + k;
      if (j < T)
        sum += discount * rewards[static_cast<std::size_t>(j)];
      else if (absorbing)
        sum += discount * tail_reward;
      else
        break;
      discount *= options.gamma;
    }
    y(t) = sum;
  }
  return y;
}

}  // namespace rcnav::engine
