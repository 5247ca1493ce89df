// The reservoir Q-critic and approximate policy iteration of Appendix A. Independent truths:
// the leaky step written out with dense matrices, one-column steps per action, Monte-Carlo
// targets computed by hand, a refit rebuilt from the steps an observer saw (ridge_fit on those
// rows), and a T-maze corridor whose optimal policy is known and needs memory of the cue.
// GCC 12 false positive inside its AVX-512 intrinsics (Eigen products, -march=native).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <vector>

#include "random_data.hpp"
#include "rcnav/engine/monte_carlo_targets.hpp"
#include "rcnav/engine/policy_iteration.hpp"
#include "rcnav/engine/q_critic.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/ridge.hpp"
#include "rcnav/kernels/threading.hpp"
#pragma GCC diagnostic pop

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_engine_q_critic {

using namespace rcnav;
using namespace rcnav::engine;
using rcnav::test::random_matrix;

namespace {

double rel_diff(const MatrixXd& a, const MatrixXd& b) {
  return (a - b).norm() / std::max(1e-300, b.norm());
}

// A T-maze corridor (the memory task of chapter 3 in its simplest form). The cue (+1: go left,
// -1: go right) is shown during the first cue_steps steps, while the walker is moved forward
// whatever it chooses (forced action, as Appendix A's "only slowly forward"). The corridor has
// `length` cells; in it forward (action 1) advances one cell and a turn bumps into the wall
// (no move). At the junction left (0) or right (2) ends the episode: the cued side is the goal
// (reward 0, absorbing with 0), the other side a failure (tail -1); forward bumps. Every other
// step costs -1; after max_steps the episode times out (tail -1). Sensors: (position / length,
// at junction), the same for both cues, so the junction choice needs memory of the cue.
// Optimal policy: forward to the junction, then the cued side (return -(length - 1 + ...)).
class Corridor : public Environment {
 public:
  enum Outcome { None = 0, GoalLeft = 1, GoalRight = 2, WrongSide = 3, TimeOut = 4 };

  Corridor(Index length, Index cue_steps, Index max_steps = 0)
      : length_(length), cue_steps_(cue_steps), max_steps_(max_steps > 0 ? max_steps : 4 * length) {}
  Index sensor_count() const override { return 2; }
  Index cue_count() const override { return 1; }

  void reset(std::uint64_t seed, Observation& first) override {
    Rng rng(seed);
    cue_ = forced_cue_ != 0.0 ? forced_cue_ : rng.sign();
    pos_ = 0;
    steps_ = 0;
    observe(first);
  }

  Transition step(Index action, Observation& next) override {
    Transition tr;
    tr.reward = -1.0;
    tr.tail_reward = -1.0;
    const bool forced = steps_ < cue_steps_;
    ++steps_;
    const bool left = action == 0, right = action == 2;
    if (pos_ == length_ && (left || right)) {
      tr.done = true;
      const bool goal = (left && cue_ > 0) || (right && cue_ < 0);
      tr.reward = goal ? 0.0 : -1.0;
      tr.tail_reward = tr.reward;
      tr.outcome = goal ? (left ? GoalLeft : GoalRight) : WrongSide;
    } else {
      if (pos_ < length_ && (forced || action == 1)) ++pos_;
      if (steps_ >= max_steps_) {
        tr.done = true;
        tr.outcome = TimeOut;
      }
    }
    observe(next);
    return tr;
  }

  void force_cue(double cue) { forced_cue_ = cue; }

 private:
  void observe(Observation& o) const {
    o.sensors.resize(2);
    o.sensors << static_cast<double>(pos_) / static_cast<double>(length_),
        pos_ == length_ ? 1.0 : 0.0;
    o.cues.resize(1);
    o.cues(0) = steps_ < cue_steps_ ? cue_ : 0.0;
    if (steps_ < cue_steps_)
      o.forced_action = 1;
    else
      o.forced_action.reset();
  }

  Index length_, cue_steps_, max_steps_;
  Index pos_ = 0, steps_ = 0;
  double cue_ = 1.0, forced_cue_ = 0.0;
};

QCriticOptions small_critic(Index size, CriticMemory memory = CriticMemory::Reservoir) {
  QCriticOptions o;
  o.reservoir.size = size;
  o.reservoir.seed = 7;
  o.memory = memory;
  return o;
}

// Greedy episodes of both cues: how many reach the goal, and with which outcomes.
struct GreedyScore {
  int goals = 0, episodes = 0;
  std::map<int, int> outcomes;
};
GreedyScore greedy_score(const QCritic& critic, Corridor& env) {
  GreedyScore s;
  for (double cue : {1.0, -1.0}) {
    env.force_cue(cue);
    const EpisodeRecord r = run_greedy_episode(critic, env, 1, 100);
    ++s.episodes;
    ++s.outcomes[r.outcome];
    s.goals += r.outcome == Corridor::GoalLeft || r.outcome == Corridor::GoalRight ? 1 : 0;
  }
  env.force_cue(0.0);
  return s;
}

}  // namespace

TEST_CASE("table_a1_spec and the critic's sizes follow Table A.1", "[q_critic]") {
  const ReservoirSpec s = table_a1_spec();
  CHECK(s.size == 400);
  CHECK(s.reservoir_fraction == 0.1);
  CHECK(s.spectral_radius == 0.9);
  CHECK(s.leak == 0.1);
  CHECK(s.input_scaling == 0.14);
  CHECK(s.input_fraction == 0.5);
  CHECK(s.bias);
  CHECK(s.bias_fraction == 1.0);
  CHECK(s.bias_scaling == 0.2);
  CHECK(!s.feedback);
  CHECK(s.readout_input);
  CHECK(s.leak_form == LeakForm::After);

  const QCritic c(QCriticOptions{}, 8, 1);
  CHECK(c.inputs() == 10);                // n_i = 8 sensors + action + stimulus
  CHECK(c.features() == 400 + 10 + 1);    // z = (x, u, 1)
  CHECK(c.action_count() == 3);
  CHECK(c.esn().op().W.nonzeros() == 16000);  // round(0.1 * 400^2)
  CHECK(c.esn().op().Win.nonzeros() == 2000);  // round(0.5 * 400 * 10)
  CHECK((c.esn().op().bias.array() != 0.0).all());
  CHECK(c.weights().isZero(0.0));
}

TEST_CASE("the memoryless critics have Wrr = 0 and the same input weights", "[q_critic]") {
  const QCritic full(small_critic(50), 3, 1);
  const QCritic norec(small_critic(50, CriticMemory::NoRecurrence), 3, 1);
  const QCritic ff(small_critic(50, CriticMemory::Feedforward), 3, 1);
  CHECK(full.esn().op().W.nonzeros() > 0);
  for (const QCritic* c : {&norec, &ff}) {
    CHECK(c->esn().op().W.to_dense().isZero(0.0));
    CHECK(c->esn().op().Win.to_dense() == full.esn().op().Win.to_dense());
    CHECK(c->esn().op().bias == full.esn().op().bias);
  }
  CHECK(norec.esn().op().leak(0) == 0.1);
  CHECK(ff.esn().op().leak(0) == 1.0);
}

TEST_CASE("look-ahead scores equal three separate steps from the same state", "[q_critic]") {
  const QCritic critic0(small_critic(60), 8, 1);
  QCritic critic = critic0;
  critic.set_weights(random_matrix(critic.features(), 1, 5).col(0));
  CriticState state(critic);
  const VectorXd x = random_matrix(60, 1, 6, 0.8).col(0);
  state.set_state(x);
  const VectorXd sensors = random_matrix(8, 1, 8).col(0).cwiseAbs();
  VectorXd cue(1);
  cue << 1.5;

  const VectorXd q = state.look_ahead(sensors, cue);
  REQUIRE(q.size() == 3);
  CHECK(state.state() == x);  // frozen: x[t] is not moved by the look-ahead

  const auto& op = critic.esn().op();
  const MatrixXd W = op.W.to_dense(), Win = op.Win.to_dense();
  for (Index a = 0; a < 3; ++a) {
    VectorXd u(10);
    critic.write_input(sensors, a, cue, u);
    CHECK(u(8) == critic.options().actions[static_cast<std::size_t>(a)]);
    // A separate one-column step of the kernel from the same x.
    MatrixXd X1 = x, U1 = u, Y1(0, 1), Xn(60, 1);
    kernels::StepWorkspace<double> ws;
    kernels::reservoir_step<double>(op, X1, U1, Y1, Xn, ws);
    VectorXd z(critic.features());
    z << Xn.col(0), u, 1.0;
    CHECK(std::abs(critic.weights().dot(z) - q(a)) <= 1e-12 * (1.0 + std::abs(q(a))));
    CHECK((state.candidates().col(a) - Xn.col(0)).cwiseAbs().maxCoeff() <= 1e-14);
    // (2.9) written out: x' = (1 - alpha) x + alpha tanh(W x + Win u + b).
    const VectorXd hand =
        0.9 * x + 0.1 * (W * x + Win * u + op.bias).array().tanh().matrix();
    CHECK((Xn.col(0) - hand).cwiseAbs().maxCoeff() <= 1e-14);
  }

  state.advance(2);
  CHECK(state.state() == state.candidates().col(2));
  CHECK(state.features().head(60) == state.state());
  CHECK(state.features()(60 + 8) == 1.0);  // the action input of the chosen action
  CHECK(state.features()(critic.features() - 1) == 1.0);
  CHECK_THROWS_WITH(state.advance(0), Catch::Contains("no look-ahead"));
  (void)state.look_ahead(sensors, cue);
  CHECK_THROWS_WITH(state.advance(3), Catch::Contains("action: 3 must be in [0, 3)"));
  CHECK_THROWS_WITH(state.look_ahead(VectorXd::Zero(7), cue), Catch::Contains("sensors: 7 values"));
}

TEST_CASE("Monte-Carlo targets of hand-computed episodes", "[q_critic]") {
  ReturnOptions o;
  o.horizon = 2;
  o.gamma = 0.5;
  // A goal episode: -1, -1, -1, then 0 at the goal (absorbing with 0).
  const std::vector<double> goal = {-1, -1, -1, 0};
  const VectorXd g = monte_carlo_targets(goal, 0.0, o);
  REQUIRE(g.size() == 4);
  CHECK(g(0) == -1.75);  // -1 - 0.5 - 0.25
  CHECK(g(1) == -1.5);   // -1 - 0.5 + 0.25 * 0
  CHECK(g(2) == -1.0);   // -1 + 0.5 * 0 + tail 0
  CHECK(g(3) == 0.0);
  // A collision after 3 steps, tail -1, gamma = 1.
  o.gamma = 1.0;
  const std::vector<double> crash = {-1, -1, -1};
  CHECK(monte_carlo_targets(crash, -1.0, o) == (VectorXd(3) << -3, -3, -3).finished());
  o.tail = TailRule::Truncated;
  CHECK(monte_carlo_targets(crash, -1.0, o) == (VectorXd(3) << -3, -2, -1).finished());
  // Thesis settings (h = 40, gamma = 1): 50 steps of -1 then the goal.
  ReturnOptions thesis;
  std::vector<double> long_goal(50, -1.0);
  long_goal.push_back(0.0);
  const VectorXd lg = monte_carlo_targets(long_goal, 0.0, thesis);
  CHECK(lg(0) == -41.0);   // h + 1 = 41 rewards of -1
  CHECK(lg(9) == -41.0);
  CHECK(lg(10) == -40.0);  // rewards 10..50: 40 of -1 and the goal's 0
  CHECK(lg(49) == -1.0);
  CHECK(lg(50) == 0.0);
  CHECK(monte_carlo_targets(std::vector<double>{}, 0.0, thesis).size() == 0);

  ReturnOptions bad;
  bad.horizon = -1;
  CHECK_THROWS_WITH(bad.validate(), Catch::Contains("horizon: -1"));
  bad = ReturnOptions{};
  bad.gamma = 1.5;
  CHECK_THROWS_WITH(bad.validate(), Catch::Contains("gamma: 1.5"));
  CHECK_THROWS_WITH(monte_carlo_targets(std::vector<double>{-1, NAN}, 0.0, thesis),
                    Catch::Contains("rewards[1]"));
  CHECK_THROWS_WITH(monte_carlo_targets(crash, INFINITY, thesis), Catch::Contains("tail_reward"));
}

TEST_CASE("the epsilon schedule is read as 'value k until end k'", "[q_critic]") {
  const EpsilonSchedule s;
  CHECK(s.total() == 330000);
  CHECK(s.at(0) == 0.9);
  CHECK(s.at(39999) == 0.9);
  CHECK(s.at(40000) == 0.8);
  CHECK(s.at(309999) == 0.1);
  CHECK(s.at(310000) == 0.01);
  CHECK(s.at(329999) == 0.01);
  EpsilonSchedule bad;
  bad.values.pop_back();
  CHECK_THROWS_WITH(bad.validate(), Catch::Contains("7 values and 8 ends"));
  bad = EpsilonSchedule{};
  bad.values[2] = 1.2;
  CHECK_THROWS_WITH(bad.validate(), Catch::Contains("schedule.values[2]: 1.2"));
  bad = EpsilonSchedule{};
  bad.ends[3] = bad.ends[2];
  CHECK_THROWS_WITH(bad.validate(), Catch::Contains("schedule.ends[3]"));
}

TEST_CASE("greedy ties are broken at random with an rng and to the lowest index without",
          "[q_critic]") {
  const VectorXd q = (VectorXd(3) << 0.5, 2.0, 2.0).finished();
  CHECK(greedy_action(q, nullptr) == 1);
  Rng rng(3);
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 400; ++i) ++counts[greedy_action(q, &rng)];
  CHECK(counts[0] == 0);
  CHECK(counts[1] > 150);
  CHECK(counts[2] > 150);
  CHECK(greedy_action((VectorXd(3) << -1.0, -3.0, -2.0).finished(), &rng) == 0);
}

TEST_CASE("a refit equals ridge on the kept samples of the window, rebuilt from the steps",
          "[q_critic]") {
  PolicyIterationOptions o;
  o.critic = small_critic(20);
  o.critic.reservoir.ridge = 1e-3;
  o.schedule.values = {0.6, 0.3};
  o.schedule.ends = {1500, 3000};
  o.refit_every = 500;
  o.window = 1200;
  o.seed = 11;
  PolicyIteration learner(o, 2, 1);
  Corridor env(6, 2);

  // What the observer saw: per step the row z = (x[t+1], u[t], 1), reward, exploration.
  struct Step {
    VectorXd z;
    double reward;
    bool explored;
    Index timestep;
  };
  std::vector<std::vector<Step>> episodes(1);
  const QCritic& critic = learner.critic();
  const PolicyIterationReport report = learner.run(env, [&](const StepInfo& s) {
    VectorXd u(critic.inputs());
    critic.write_input(s.observation->sensors, s.action, s.observation->cues, u);
    VectorXd z(critic.features());
    z << *s.state, u, 1.0;
    episodes.back().push_back({z, s.transition->reward, s.explored, s.timestep});
    CHECK(s.forced == (s.step < 2));
    if (s.forced) {
      CHECK(s.action == 1);
      CHECK(!s.explored);
    }
    if (s.transition->done) episodes.emplace_back();
  });
  REQUIRE(report.timesteps == 3000);
  REQUIRE(report.refits.size() == 6);
  episodes.pop_back();  // the running episode at the end never entered the window
  REQUIRE(episodes.size() == report.episodes.size());

  // Rebuild the last refit (at t = 3000): kept samples of timesteps [1800, 3000) in completed
  // episodes, targets by (A.4) with the absorbing tail (goal: 0, otherwise -1).
  std::vector<VectorXd> rows;
  std::vector<double> targets;
  Index kept_total = 0;
  for (std::size_t e = 0; e < episodes.size(); ++e) {
    const auto& ep = episodes[e];
    std::vector<double> rewards;
    for (const Step& s : ep) rewards.push_back(s.reward);
    const int outcome = report.episodes[e].outcome;
    const bool goal = outcome == Corridor::GoalLeft || outcome == Corridor::GoalRight;
    const VectorXd y = monte_carlo_targets(rewards, goal ? 0.0 : -1.0, o.returns);
    Index kept = 0, explored = 0;
    for (std::size_t i = 0; i < ep.size(); ++i) {
      explored += ep[i].explored ? 1 : 0;
      if (ep[i].explored) continue;
      ++kept;
      if (ep[i].timestep >= 3000 - o.window) {
        rows.push_back(ep[i].z);
        targets.push_back(y(static_cast<Index>(i)));
      }
    }
    CHECK(report.episodes[e].explored == explored);
    CHECK(report.episodes[e].length == static_cast<Index>(ep.size()));
    // Early episodes were wholly inside the window when they ended; every kept step entered.
    if (report.episodes[e].first_timestep + report.episodes[e].length <= o.window)
      CHECK(report.episodes[e].samples == kept);
    kept_total += kept;
  }
  CHECK(kept_total < 3000);  // exploratory steps were left out
  REQUIRE(report.refits.back().samples == static_cast<Index>(rows.size()));
  MatrixXd X(static_cast<Index>(rows.size()), critic.features()), Y(X.rows(), 1);
  for (Index r = 0; r < X.rows(); ++r) {
    X.row(r) = rows[static_cast<std::size_t>(r)].transpose();
    Y(r, 0) = targets[static_cast<std::size_t>(r)];
  }
  kernels::RidgeOptions ridge;
  ridge.lambda = 1e-3;
  ridge.unpenalized = {critic.features() - 1};
  const MatrixXd w = kernels::ridge_fit(X, Y, ridge);
  CHECK(rel_diff(critic.weights(), w.col(0)) < 1e-8);
}

TEST_CASE("only exploratory steps: no sample, the readout stays zero", "[q_critic]") {
  PolicyIterationOptions o;
  o.critic = small_critic(20);
  o.schedule.values = {1.0};
  o.schedule.ends = {1000};
  o.refit_every = 250;
  o.window = 1000;
  PolicyIteration learner(o, 2, 1);
  Corridor env(4, 0);  // no forced steps
  const PolicyIterationReport r = learner.run(env);
  REQUIRE(r.refits.size() == 4);
  for (const RefitRecord& f : r.refits) CHECK(f.samples == 0);
  for (const EpisodeRecord& e : r.episodes) {
    CHECK(e.explored == e.length);
    CHECK(e.samples == 0);
  }
  CHECK(learner.critic().weights().isZero(0.0));

  o.exclude_explored = false;  // the thesis leaves them out; kept, every step is a sample
  PolicyIteration keeping(o, 2, 1);
  const PolicyIterationReport k = keeping.run(env);
  for (const EpisodeRecord& e : k.episodes) CHECK(e.samples == e.length);
  CHECK(k.refits.back().samples > 0);
  CHECK(!keeping.critic().weights().isZero(0.0));
}

TEST_CASE("a run is the same for a seed, with 1 or 2 threads", "[q_critic]") {
  PolicyIterationOptions o;
  o.critic = small_critic(40);
  o.schedule.values = {0.5, 0.1};
  o.schedule.ends = {1000, 2000};
  o.refit_every = 300;
  o.window = 1500;
  o.seed = 5;
  auto run = [&](int threads) {
    set_thread_count(threads);
    PolicyIteration learner(o, 2, 1);
    Corridor env(5, 1);
    const PolicyIterationReport r = learner.run(env);
    std::vector<double> summary;
    for (const EpisodeRecord& e : r.episodes)
      summary.insert(summary.end(), {double(e.length), e.reward_sum, double(e.outcome),
                                     double(e.explored), double(e.samples)});
    return std::make_pair(summary, learner.critic().weights());
  };
  const auto one = run(1);
  const auto two = run(2);
  set_thread_count(0);
  CHECK(one.first == two.first);
  CHECK(one.second == two.second);
  o.seed = 6;
  CHECK(run(1).first != one.first);
  set_thread_count(0);
}

TEST_CASE("the corridor's cue is learned by the reservoir critic, not by the memoryless one",
          "[q_critic]") {
  // Optimal policy: forward through the corridor, then the cued side. The junction looks the
  // same for both cues, so a critic without memory reaches at most one of the two goals: a
  // structural bound. The reservoir critic must remember the cue for at least 7 steps. The
  // reservoir is Table A.1's except size 200, input scaling 1.0 and leak 0.3: at 0.14 the cue
  // of this 2-sensor world moves the state too little to be read after the delay (measured:
  // 6 of 16 goals over 8 seeds, against 15 of 16 with these values); ridge 1e-2 keeps the
  // readout from extrapolating wildly to state-actions the greedy policy never tried.
  // Learning is statistical, so 4 independent runs (reservoir and seeds) are asked for a
  // majority, not each one.
  const Index length = 8, cue_steps = 2;
  Corridor env(length, cue_steps);
  auto learn = [&](CriticMemory memory, std::uint64_t seed) {
    PolicyIterationOptions o;
    o.schedule.values = {0.9, 0.5, 0.2, 0.05};
    o.schedule.ends = {3000, 6000, 9000, 12000};
    o.refit_every = 500;
    o.window = 4000;
    o.seed = 21 + seed;
    o.critic = small_critic(200, memory);
    o.critic.reservoir.seed = 7 + seed;
    o.critic.reservoir.input_scaling = 1.0;
    o.critic.reservoir.leak = 0.3;
    o.critic.reservoir.ridge = 1e-2;
    PolicyIteration learner(o, 2, 1);
    (void)learner.run(env);
    return greedy_score(learner.critic(), env);
  };
  int solved = 0, goals = 0;
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    const GreedyScore mem = learn(CriticMemory::Reservoir, seed);
    const GreedyScore ff = learn(CriticMemory::Feedforward, seed);
    INFO("seed " << seed << ": reservoir " << mem.goals << " of 2 goals, feedforward "
                 << ff.goals << " of 2");
    CHECK(ff.goals <= 1);
    solved += mem.goals == 2 ? 1 : 0;
    goals += mem.goals;
  }
  INFO("reservoir runs solving both cues: " << solved << " of 4 (" << goals << " goals of 8)");
  CHECK(solved >= 3);
}

TEST_CASE("bad critic and learner options are rejected naming the field", "[q_critic]") {
  QCriticOptions c;
  c.actions = {0.0};
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("actions: 1 values"));
  c.actions = {0.0, NAN};
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("actions[1]"));
  c = QCriticOptions{};
  c.reservoir.feedback = true;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("reservoir.feedback"));
  c = QCriticOptions{};
  c.reservoir.readout_state = false;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("reservoir.readout_state"));
  c = QCriticOptions{};
  c.reservoir.leak = 0.0;
  CHECK_THROWS_WITH(c.validate(), Catch::Contains("leak"));
  CHECK_THROWS_WITH(QCritic(QCriticOptions{}, -1, 1), Catch::Contains("sensors: -1"));

  PolicyIterationOptions o;
  o.refit_every = 0;
  CHECK_THROWS_WITH(o.validate(), Catch::Contains("refit_every: 0"));
  o = PolicyIterationOptions{};
  o.window = 0;
  CHECK_THROWS_WITH(o.validate(), Catch::Contains("window: 0"));
  o = PolicyIterationOptions{};
  o.returns.horizon = -2;
  CHECK_THROWS_WITH(PolicyIteration(o, 8, 1), Catch::Contains("horizon: -2"));

  o = PolicyIterationOptions{};
  o.critic = small_critic(10);
  o.schedule.values = {0.5};
  o.schedule.ends = {10};
  PolicyIteration learner(o, 3, 1);
  Corridor env(3, 0);  // 2 sensors, the learner expects 3
  CHECK_THROWS_WITH(learner.run(env), Catch::Contains("environment: 2 sensors and 1 cues"));
}

}  // namespace rcnav_test_engine_q_critic
