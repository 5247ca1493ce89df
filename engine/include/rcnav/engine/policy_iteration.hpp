#pragma once
// Approximate policy iteration with a reservoir Q-critic (Appendix A, Fig. A.1):
//
//   policy improvement  epsilon-greedy episodes on the current critic: the greedy action is the
//                       argmax of the frozen-state look-ahead (A.6);
//   policy evaluation   every I timesteps the readout is refit by ridge regression on the
//                       samples of the last E timesteps, targets by (A.4), samples of
//                       exploratory actions left out.
//
// Bookkeeping (docs/appA.md gives the reasons):
//  - a sample is the row z = (x[t+1], u[t], 1) of the action taken at t; its target is known
//    when its episode ends, so samples enter the window at episode ends;
//  - the window holds the kept samples of timesteps [t - E, t) and its Gram sums are updated
//    and downdated (kernels::SlidingGram), not summed again at each refit;
//  - the refit happens when the timestep count reaches a multiple of I, also inside an episode
//    (the readout has no feedback, so the running episode's states do not change); samples of
//    the running episode are not in it yet; with no sample the readout stays as it was;
//  - before the first refit the readout is zero, every Q ties, and ties are broken uniformly
//    at random: the initial greedy policy is the uniform random one;
//  - each episode starts from x = 0 (reset_state) and draws its environment randomness from
//    its own seed; exploration has its own stream: one seed gives the same run anywhere;
//  - a run ends after schedule.total() timesteps; a running episode is then dropped.
#include <cstdint>
#include <functional>
#include <vector>

#include "rcnav/engine/monte_carlo_targets.hpp"
#include "rcnav/engine/q_critic.hpp"
#include "rcnav/engine/rl_environment.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/types.hpp"

namespace rcnav::engine {

// Exploration rate over time (A.3.1), read as value k for timesteps ends[k-1] <= t < ends[k]
// (ends[-1] = 0): epsilon = 0.9 "during the first 40.000 timesteps", and the run ends with the
// last interval at 330,000 (REPRODUCTION.md reading 1).
struct EpsilonSchedule {
  std::vector<double> values = {0.9, 0.8, 0.6, 0.5, 0.4, 0.3, 0.1, 0.01};
  std::vector<Index> ends = {40000, 140000, 190000, 220000, 240000, 260000, 310000, 330000};

  // epsilon at timestep t >= 0 (the last value past the end).
  double at(Index timestep) const;
  Index total() const { return ends.empty() ? 0 : ends.back(); }
  // Throws InvalidArgument naming the field: empty or different lengths, a value outside
  // [0, 1], ends not strictly increasing from >= 1.
  void validate() const;
};

struct PolicyIterationOptions {
  QCriticOptions critic;           // Table A.1 reservoir, actions {-1, 0, 1}
  EpsilonSchedule schedule;
  ReturnOptions returns;           // h = 40, gamma = 1, absorbing tail
  Index refit_every = 1500;        // I: A.3.1's "every 1.500 timesteps" (A.2.1 says 1000)
  Index window = 50000;            // E, in timesteps: A.3.1 (A.2.1 says 40,000)
  Index rebuild_after = 0;         // SlidingGramOptions::rebuild_after; 0 = its capacity
  bool reset_state = true;         // x = 0 at each episode start
  bool exclude_explored = true;    // leave samples of exploratory actions out (A.3.1)
  std::uint64_t seed = 1;          // exploration and episode seeds (the reservoir: critic's spec)

  // Throws InvalidArgument naming the field (refit_every < 1, window < 1, rebuild_after < 0,
  // or a bad critic, schedule or returns option).
  void validate() const;
};

// Seed-path purposes under PolicyIterationOptions::seed.
namespace rl_seed {
inline constexpr std::uint64_t Exploration = 1;  // Rng(derive_seed(seed, {Exploration}))
inline constexpr std::uint64_t Episode = 2;      // env.reset(derive_seed(seed, {Episode, e}))
}  // namespace rl_seed

struct EpisodeRecord {
  Index index = 0;           // 0, 1, ... in the run
  Index first_timestep = 0;  // timestep of its first step
  Index length = 0;          // steps
  double reward_sum = 0.0;   // sum of its rewards (undiscounted)
  int outcome = 0;           // Transition::outcome of its last step
  Index explored = 0;        // steps with an exploratory (random) action
  Index samples = 0;         // steps that entered the training window
};

struct RefitRecord {
  Index timestep = 0;  // refit after this many timesteps
  Index samples = 0;   // rows in the window
};

// One step as it happened, for observers (trajectories, states for PCA). References are valid
// during the call only.
struct StepInfo {
  Index timestep = 0;             // 0-based over the run
  Index episode = 0;
  Index step = 0;                 // within the episode
  double epsilon = 0.0;
  const Observation* observation = nullptr;  // what the agent saw before acting
  Index action = 0;
  bool explored = false;
  bool forced = false;
  const VectorXd* scores = nullptr;  // Q of every action from the look-ahead
  const VectorXd* state = nullptr;   // x[t+1] after the action
  const Transition* transition = nullptr;
};
using StepObserver = std::function<void(const StepInfo&)>;

struct PolicyIterationReport {
  std::vector<EpisodeRecord> episodes;  // completed episodes, in order
  std::vector<RefitRecord> refits;
  Index timesteps = 0;
  // Wall time spent in the environment, the critic (look-ahead and steps) and refits
  // (window updates and ridge solves), for throughput reports; never asserted.
  double seconds_environment = 0.0, seconds_critic = 0.0, seconds_refit = 0.0;
};

// The greedy action of a look-ahead: the argmax of scores. Ties go to a uniform choice among
// the tied actions drawn from rng, or to the lowest index without rng.
Index greedy_action(const Eigen::Ref<const VectorXd>& scores, Rng* rng);

class PolicyIteration {
 public:
  // Validates the options and generates the critic. sensors, cues: the environment's sizes.
  PolicyIteration(const PolicyIterationOptions& options, Index sensors, Index cues);

  const PolicyIterationOptions& options() const noexcept { return options_; }
  const QCritic& critic() const noexcept { return critic_; }

  // Runs the whole schedule (schedule.total() timesteps) in env, starting from a zero readout.
  // InvalidArgument if env's sizes differ from the critic's or a forced action is out of range.
  PolicyIterationReport run(Environment& env, const StepObserver& observer = {});

 private:
  PolicyIterationOptions options_;
  QCritic critic_;
};

// One episode with the greedy policy of `critic` (epsilon = 0, ties to the lowest index), from
// x = 0, at most max_steps steps (a time-out reports outcome = the last step's and length =
// max_steps). Returns the record (samples = 0).
EpisodeRecord run_greedy_episode(const QCritic& critic, Environment& env, std::uint64_t seed,
                                 Index max_steps, const StepObserver& observer = {});

}  // namespace rcnav::engine
