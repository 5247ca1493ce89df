// Approximate policy iteration with the reservoir Q-critic: the episode loop, the training
// window and the refits.
#include "rcnav/engine/policy_iteration.hpp"

#include <chrono>
#include <cmath>
#include <deque>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/ridge.hpp"
#include "rcnav/kernels/sliding_gram.hpp"

namespace rcnav::engine {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

void require_sizes(const QCritic& critic, const Environment& env) {
  if (env.sensor_count() != critic.sensors() || env.cue_count() != critic.cues())
    throw InvalidArgument(fmt::format(
        "environment: {} sensors and {} cues, the critic was made for {} and {}",
        env.sensor_count(), env.cue_count(), critic.sensors(), critic.cues()));
}

Index checked_forced(const QCritic& critic, Index action) {
  if (action < 0 || action >= critic.action_count())
    throw InvalidArgument(fmt::format("forced_action: {} must be in [0, {})", action,
                                      critic.action_count()));
  return action;
}

// Rows of the window held beyond the critic's needs between two refits: episodes that end
// after a refit add their rows before the next one pops old rows.
constexpr Index kWindowSlack = 1024;

// The running episode: its sample rows (columns of z), rewards and which steps are kept.
struct EpisodeBuffer {
  MatrixXd z;  // features x capacity, columns 0..size-1 used
  std::vector<double> rewards;
  std::vector<Index> timesteps;
  std::vector<char> keep;

  void clear() {
    rewards.clear();
    timesteps.clear();
    keep.clear();
  }
  Index size() const { return static_cast<Index>(rewards.size()); }
  void add(const VectorXd& features, double reward, Index timestep, bool kept) {
    const Index i = size();
    if (i >= z.cols()) z.conservativeResize(features.size(), std::max<Index>(64, 2 * z.cols()));
    z.col(i) = features;
    rewards.push_back(reward);
    timesteps.push_back(timestep);
    keep.push_back(kept ? 1 : 0);
  }
};

}  // namespace

double EpsilonSchedule::at(Index timestep) const {
  for (std::size_t k = 0; k < ends.size(); ++k)
    if (timestep < ends[k]) return values[k];
  return values.empty() ? 0.0 : values.back();
}

void EpsilonSchedule::validate() const {
  if (values.empty() || values.size() != ends.size())
    throw InvalidArgument(fmt::format("schedule: {} values and {} ends, need as many (>= 1)",
                                      values.size(), ends.size()));
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (!(values[k] >= 0.0 && values[k] <= 1.0))
      throw InvalidArgument(fmt::format("schedule.values[{}]: {} must be in [0, 1]", k, values[k]));
    const Index previous = k == 0 ? 0 : ends[k - 1];
    if (ends[k] <= previous)
      throw InvalidArgument(fmt::format("schedule.ends[{}]: {} must be > {}", k, ends[k], previous));
  }
}

void PolicyIterationOptions::validate() const {
  critic.validate();
  schedule.validate();
  returns.validate();
  if (refit_every < 1)
    throw InvalidArgument(fmt::format("refit_every: {} must be >= 1", refit_every));
  if (window < 1) throw InvalidArgument(fmt::format("window: {} must be >= 1", window));
  if (rebuild_after < 0)
    throw InvalidArgument(fmt::format("rebuild_after: {} must be >= 0", rebuild_after));
}

Index greedy_action(const Eigen::Ref<const VectorXd>& scores, Rng* rng) {
  if (scores.size() == 0) throw InvalidArgument("greedy_action: no scores");
  const double best = scores.maxCoeff();
  Index tied = 0;
  for (Index a = 0; a < scores.size(); ++a) tied += scores(a) == best ? 1 : 0;
  Index pick = 0;  // which of the tied actions, in index order
  if (rng != nullptr && tied > 1)
    pick = static_cast<Index>(rng->below(static_cast<std::uint64_t>(tied)));
  for (Index a = 0; a < scores.size(); ++a)
    if (scores(a) == best && pick-- == 0) return a;
  return 0;  // unreachable: NaN scores never compare equal, but the weights are finite
}

PolicyIteration::PolicyIteration(const PolicyIterationOptions& options, Index sensors, Index cues)
    : options_((options.validate(), options)), critic_(options.critic, sensors, cues) {}

PolicyIterationReport PolicyIteration::run(Environment& env, const StepObserver& observer) {
  require_sizes(critic_, env);
  const PolicyIterationOptions& o = options_;
  critic_.set_weights(VectorXd::Zero(critic_.features()));
  const ReadoutLayout layout = critic_.layout();
  kernels::RidgeOptions ridge;
  ridge.lambda = critic_.options().reservoir.ridge;
  if (layout.parts.bias) ridge.unpenalized.push_back(layout.bias_offset());

  kernels::SlidingGramOptions gram_options;
  gram_options.capacity = o.window + o.refit_every + kWindowSlack;
  gram_options.rebuild_after = o.rebuild_after;
  kernels::SlidingGram window(critic_.features(), 1, gram_options);
  std::deque<Index> row_time;  // timestep of each window row, oldest first

  Rng explore(derive_seed(o.seed, {rl_seed::Exploration}));
  CriticState state(critic_);
  EpisodeBuffer buffer;
  PolicyIterationReport report;
  Observation current, next;
  EpisodeRecord episode;
  Index t = 0;

  auto pop_stale = [&](Index now) {
    Index stale = 0;
    while (!row_time.empty() && row_time.front() < now - o.window) {
      row_time.pop_front();
      ++stale;
    }
    window.pop_oldest(stale);
  };
  auto start_episode = [&] {
    buffer.clear();
    episode = EpisodeRecord{};
    episode.index = static_cast<Index>(report.episodes.size());
    episode.first_timestep = t;
    env.reset(derive_seed(o.seed, {rl_seed::Episode, static_cast<std::uint64_t>(episode.index)}),
              current);
    if (o.reset_state) state.reset();
  };
  auto finish_episode = [&](const Transition& last) {
    const Clock::time_point start = Clock::now();
    const VectorXd y = monte_carlo_targets(buffer.rewards, last.tail_reward, o.returns);
    std::vector<Index> rows;
    for (Index i = 0; i < buffer.size(); ++i)
      if (buffer.keep[static_cast<std::size_t>(i)] &&
          buffer.timesteps[static_cast<std::size_t>(i)] >= t - o.window)
        rows.push_back(i);
    const Index k = static_cast<Index>(rows.size());
    if (k > 0) {
      MatrixXd X(k, critic_.features()), Y(k, 1);
      for (Index r = 0; r < k; ++r) {
        X.row(r) = buffer.z.col(rows[static_cast<std::size_t>(r)]).transpose();
        Y(r, 0) = y(rows[static_cast<std::size_t>(r)]);
      }
      if (window.size() + k > window.capacity()) pop_stale(t);
      window.push(X, Y);
      for (Index r : rows) row_time.push_back(buffer.timesteps[static_cast<std::size_t>(r)]);
    }
    episode.length = buffer.size();
    episode.outcome = last.outcome;
    episode.samples = k;
    report.episodes.push_back(episode);
    report.seconds_refit += seconds_since(start);
  };
  auto refit = [&] {
    const Clock::time_point start = Clock::now();
    pop_stale(t);
    report.refits.push_back(RefitRecord{t, window.size()});
    if (window.size() > 0) {
      MatrixXd w;
      try {
        w = kernels::ridge_solve(window.gram(), ridge);
      } catch (const NumericalError& e) {
        throw NumericalError(fmt::format("refit at timestep {} ({} samples): {}", t,
                                         window.size(), e.what()));
      }
      critic_.set_weights(w.col(0));
    }
    report.seconds_refit += seconds_since(start);
  };

  const Index total = o.schedule.total();
  start_episode();
  while (t < total) {
    const double epsilon = o.schedule.at(t);
    Clock::time_point start = Clock::now();
    const VectorXd& q = state.look_ahead(current.sensors, current.cues);
    Index action = 0;
    bool explored = false;
    const bool forced = current.forced_action.has_value();
    if (forced) {
      action = checked_forced(critic_, *current.forced_action);
    } else if (explore.uniform() < epsilon) {
      action = static_cast<Index>(explore.below(static_cast<std::uint64_t>(critic_.action_count())));
      explored = true;
    } else {
      action = greedy_action(q, &explore);
    }
    state.advance(action);
    report.seconds_critic += seconds_since(start);

    start = Clock::now();
    const Transition tr = env.step(action, next);
    report.seconds_environment += seconds_since(start);
    buffer.add(state.features(), tr.reward, t, !(explored && o.exclude_explored));
    episode.reward_sum += tr.reward;
    episode.explored += explored ? 1 : 0;
    if (observer) {
      const StepInfo info{t, episode.index, buffer.size() - 1, epsilon, &current, action,
                          explored, forced, &q, &state.state(), &tr};
      observer(info);
    }
    std::swap(current, next);
    ++t;
    if (tr.done) {
      finish_episode(tr);
      if (t < total) start_episode();
    }
    if (t % o.refit_every == 0) refit();
  }
  report.timesteps = t;
  return report;
}

EpisodeRecord run_greedy_episode(const QCritic& critic, Environment& env, std::uint64_t seed,
                                 Index max_steps, const StepObserver& observer) {
  require_sizes(critic, env);
  if (max_steps < 1) throw InvalidArgument(fmt::format("max_steps: {} must be >= 1", max_steps));
  CriticState state(critic);
  Observation current, next;
  env.reset(seed, current);
  EpisodeRecord record;
  for (Index s = 0; s < max_steps; ++s) {
    const VectorXd& q = state.look_ahead(current.sensors, current.cues);
    const bool forced = current.forced_action.has_value();
    const Index action = forced ? checked_forced(critic, *current.forced_action)
                                : greedy_action(q, nullptr);
    state.advance(action);
    const Transition tr = env.step(action, next);
    record.reward_sum += tr.reward;
    record.length = s + 1;
    record.outcome = tr.outcome;
    if (observer) {
      const StepInfo info{s, 0, s, 0.0, &current, action, false, forced, &q, &state.state(), &tr};
      observer(info);
    }
    std::swap(current, next);
    if (tr.done) break;
  }
  return record;
}

}  // namespace rcnav::engine
