// appA.rl, appA.rl.nomem (thesis Appendix A, A.3; Fig. A.6-A.9): approximate policy iteration
// with a reservoir Q-critic in the RL arena, the stimulus cueing the side by which the robot
// must go round the obstacle. Each of the protocol.reservoirs independent runs (its own
// reservoir, exploration and episodes) learns over the whole epsilon schedule; then its final
// policy runs scoring.final_episodes greedy episodes with alternating cues.
// Rows: goals per scoring.bin timesteps via the left and via the right in the first and the
// last epsilon interval (mean +- std over runs), the share of final-policy episodes ending at
// the cued goal, and the stimulus's separability in the first 3 PCs of the final-episode states.
// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 reductions inlined here
// with -march=native (as in ch3/state_analysis.cpp); the values are always written before use.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "appa/arena_environment.hpp"
#include "appa/goal_rates.hpp"
#include "appa/rl_setup.hpp"
#include "common/state_analysis.hpp"
#include "common/figures.hpp"
#include "common/protocol.hpp"
#include "rcnav/experiments/registry.hpp"
#include "rcnav/experiments/svg_plot.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/sims/epuck/worlds.hpp"

namespace rcnav::experiments::appa {
namespace {

using Path = std::vector<sims::Pose>;

// Seed paths of run r under the context seed.
constexpr std::uint64_t kReservoirSeed = 0, kLearningSeed = 1, kFinalSeed = 2;

struct RunOutcome {
  engine::PolicyIterationReport report;
  std::vector<int> final_outcome;   // per final episode
  std::vector<Cue> final_cue;
  std::vector<Path> final_paths;    // the first scoring.trajectories final episodes
  std::vector<Path> early_paths, late_paths;  // the first and the last learning episodes
  std::vector<Cue> early_cues, late_cues;
  // Final-episode states without the stimulus steps (Fig. A.8) and their episodes' cues.
  MatrixXd states;
  std::vector<bool> state_left;
  std::vector<Index> state_episode;
  double separability = NAN;           // linear separability of the cue on PC1-3
  VectorXd pc_cue_corr;                // |corr| of PC1..3 with the cue
  MatrixXd pcs;                        // run 0: states on PC1-3
  double wall_seconds = 0.0;
};

double correlation(const Eigen::Ref<const VectorXd>& a, const std::vector<bool>& labels) {
  VectorXd b(a.size());
  for (Index i = 0; i < a.size(); ++i) b[i] = labels[static_cast<std::size_t>(i)] ? 1.0 : -1.0;
  const VectorXd da = a.array() - a.mean(), db = b.array() - b.mean();
  const double d = std::sqrt(da.squaredNorm() * db.squaredNorm());
  return d > 0 ? da.dot(db) / d : 0.0;
}

RunOutcome learn_one(const RlSetup& setup, const sims::epuck::EpuckWorld& world, std::uint64_t base, int r,
                     bool keep_pcs) {
  const auto t0 = std::chrono::steady_clock::now();
  RunOutcome out;
  engine::PolicyIterationOptions o = setup.learning;
  o.critic.reservoir.seed = reservoir_seed(base, r, kReservoirSeed);
  o.seed = reservoir_seed(base, r, kLearningSeed);
  engine::PolicyIteration pi(o, 8, 1);
  ArenaEnvironment env(world, setup.arena);
  const auto keep = static_cast<std::size_t>(setup.trajectories);
  std::deque<Path> late;
  std::deque<Cue> late_cue;
  out.report = pi.run(env, [&](const engine::StepInfo& s) {
    if (!s.transition->done || keep == 0) return;
    if (out.early_paths.size() < keep) {
      out.early_paths.push_back(env.path());
      out.early_cues.push_back(env.cue());
    }
    late.push_back(env.path());
    late_cue.push_back(env.cue());
    if (late.size() > keep) late.pop_front(), late_cue.pop_front();
  });
  out.late_paths.assign(late.begin(), late.end());
  out.late_cues.assign(late_cue.begin(), late_cue.end());

  std::vector<double> rows;
  const Index n_r = pi.critic().state_size();
  for (Index k = 0; k < setup.final_episodes; ++k) {
    const Cue cue = k % 2 == 0 ? Cue::Left : Cue::Right;
    env.set_cue(cue);
    const auto rec = engine::run_greedy_episode(
        pi.critic(), env, derive_seed(reservoir_seed(base, r, kFinalSeed), {static_cast<std::uint64_t>(k)}),
        setup.arena.max_steps, [&](const engine::StepInfo& s) {
          if (s.forced) return;
          rows.insert(rows.end(), s.state->data(), s.state->data() + n_r);
          out.state_left.push_back(cue == Cue::Left);
          out.state_episode.push_back(k);
        });
    out.final_outcome.push_back(rec.outcome);
    out.final_cue.push_back(cue);
    if (static_cast<std::size_t>(k) < keep) out.final_paths.push_back(env.path());
  }
  const auto T = static_cast<Index>(out.state_left.size());
  out.states = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(rows.data(), T, n_r);
  const bool both = std::count(out.state_left.begin(), out.state_left.end(), true) > 0 &&
                    std::count(out.state_left.begin(), out.state_left.end(), false) > 0;
  if (T >= 4 && n_r >= 3 && both) {
    const auto pca = principal_components(out.states, 3);
    const MatrixXd P = project(pca, out.states);
    out.separability = linear_separability(P, out.state_left);
    out.pc_cue_corr.resize(3);
    for (Index k = 0; k < 3; ++k) out.pc_cue_corr[k] = std::abs(correlation(P.col(k), out.state_left));
    if (keep_pcs) out.pcs = P;
  }
  if (!keep_pcs) out.states.resize(0, 0);
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

// Share (0..1) of final episodes with cue `cue` that ended at that cue's goal; NaN if none.
double cued_share(const RunOutcome& o, std::optional<Cue> cue) {
  int n = 0, hit = 0;
  for (std::size_t k = 0; k < o.final_outcome.size(); ++k) {
    if (cue && o.final_cue[k] != *cue) continue;
    ++n;
    const int want = o.final_cue[k] == Cue::Left ? kGoalLeft : kGoalRight;
    hit += o.final_outcome[k] == want;
  }
  return n > 0 ? static_cast<double>(hit) / n : NAN;
}

std::vector<Segment> arena_walls(const sims::MapSpec& map) { return wall_segments(map); }

SvgPlot trajectory_plot(const std::string& title, const sims::MapSpec& map, const std::vector<Path>& paths,
                        const std::vector<Cue>& cues) {
  SvgPlot p(title, "x (cm)", "y (cm)");
  p.equal_aspect().add_segments(arena_walls(map));
  for (std::size_t k = 0; k < paths.size(); ++k) {
    Series s;
    s.color = cues[k] == Cue::Left ? "#000000" : "#1f5fd0";
    for (const auto& q : paths[k]) s.x.push_back(q.x), s.y.push_back(q.y);
    p.add(std::move(s));
  }
  return p;
}

class ArenaRl final : public CatalogueExperiment {
 public:
  ArenaRl(std::string id, bool memory) : CatalogueExperiment(std::move(id)), memory_(memory) {}

  ExperimentResult run(const RunContext& c) const override {
    const RlSetup setup = rl_setup_from_config(c.config);
    const auto world = sims::epuck::load_epuck_world(setup.map);
    const int n = reservoir_count(c);
    std::vector<RunOutcome> runs(static_cast<std::size_t>(n));
    const auto t0 = std::chrono::steady_clock::now();
    for_each_reservoir(n, c.progress, [&](int r) {
      runs[static_cast<std::size_t>(r)] = learn_one(setup, world, c.seed, r, r == 0);
    });
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    const auto& sched = setup.learning.schedule;
    const Index total = sched.total();
    const Index first_end = sched.ends.front();
    const Index last_begin = sched.ends.size() > 1 ? sched.ends[sched.ends.size() - 2] : 0;
    const Index bin = setup.bin;
    std::vector<double> l_first, r_first, l_last, r_last, share, share_l, share_r, sep, corr3, best_pc;
    std::vector<std::vector<double>> bins_l, bins_r;
    for (const auto& o : runs) {
      const auto& e = o.report.episodes;
      l_first.push_back(goal_rate(e, kGoalLeft, 0, first_end, bin));
      r_first.push_back(goal_rate(e, kGoalRight, 0, first_end, bin));
      l_last.push_back(goal_rate(e, kGoalLeft, last_begin, total, bin));
      r_last.push_back(goal_rate(e, kGoalRight, last_begin, total, bin));
      bins_l.push_back(goals_per_bin(e, kGoalLeft, total, bin));
      bins_r.push_back(goals_per_bin(e, kGoalRight, total, bin));
      share.push_back(100.0 * cued_share(o, std::nullopt));
      share_l.push_back(100.0 * cued_share(o, Cue::Left));
      share_r.push_back(100.0 * cued_share(o, Cue::Right));
      sep.push_back(100.0 * o.separability);
      if (o.pc_cue_corr.size() == 3) {
        corr3.push_back(o.pc_cue_corr[2]);
        Index k = 0;
        o.pc_cue_corr.maxCoeff(&k);
        best_pc.push_back(static_cast<double>(k + 1));
      } else {
        corr3.push_back(NAN);
        best_pc.push_back(NAN);
      }
    }

    ExperimentResult res;
    const Config& cfg = c.config;
    const std::string per = fmt::format("goals per {} timesteps", bin);
    const std::string first_txt = fmt::format("first interval [0, {}), epsilon {}", first_end, sched.values.front());
    const std::string last_txt = fmt::format("last interval [{}, {}), epsilon {}", last_begin, total, sched.values.back());
    const Statistic L0 = make_statistic(l_first), R0 = make_statistic(r_first);
    const Statistic L1 = make_statistic(l_last), R1 = make_statistic(r_last);
    res.rows.push_back(make_row(id(), per + " via the left, " + first_txt, "goals", L0, cfg, ""));
    res.rows.push_back(make_row(id(), per + " via the right, " + first_txt, "goals", R0, cfg, ""));
    res.rows.push_back(make_row(id(), per + " via the left, " + last_txt, "goals", L1, cfg, ""));
    res.rows.push_back(make_row(id(), per + " via the right, " + last_txt, "goals", R1, cfg, ""));
    const Statistic S = make_statistic(share), SL = make_statistic(share_l), SR = make_statistic(share_r);
    res.rows.push_back(make_row(id(), "final policy: episodes ending at the cued goal", "%", S, cfg, ""));
    res.rows.push_back(make_row(id(), "final policy, cue left: episodes ending at the left goal", "%", SL, cfg, ""));
    res.rows.push_back(make_row(id(), "final policy, cue right: episodes ending at the right goal", "%", SR, cfg, ""));
    const Statistic SEP = make_statistic(sep), C3 = make_statistic(corr3);
    res.rows.push_back(make_row(id(), "final-episode states: cue separated linearly on PC1-3", "%", SEP, cfg, ""));
    res.rows.push_back(make_row(id(), "final-episode states: |corr(PC3, cue)|", "", C3, cfg, ""));

    // Claims.
    const double follow = 100.0 * setup.follow_share;
    if (memory_) {
      res.claims.push_back({"both goal rates increase as exploration decreases", L1.mean > L0.mean && R1.mean > R0.mean,
                            fmt::format("{}: left {} -> {}, right {} -> {} (first vs last epsilon interval, {} runs)", per,
                                        fixed(L0.mean, 2), fixed(L1.mean, 2), fixed(R0.mean, 2), fixed(R1.mean, 2), n)});
      res.claims.push_back({"the final policy follows the stimulus", SL.mean >= follow && SR.mean >= follow,
                            fmt::format("final greedy episodes at the cued goal: cue left {} %, cue right {} % (pass: both >= {} %)",
                                        fixed(SL.mean), fixed(SR.mean), fixed(follow, 0))});
      res.claims.push_back({"the first 3 PCs of the final-episode states separate the remembered stimulus", SEP.mean >= 95.0,
                            fmt::format("a linear boundary on PC1-3 separates {} % of the states by cue (mean of {} runs; pass: >= 95 %); "
                                        "|corr| with the cue: PC3 {}, the best PC is PC{} in run 0",
                                        fixed(SEP.mean), SEP.n, fixed(C3.mean, 2), best_pc.empty() ? NAN : best_pc[0])});
    } else {
      res.claims.push_back({"without memory the task is not learned", !(SL.mean >= follow && SR.mean >= follow),
                            fmt::format("final greedy episodes at the cued goal: cue left {} %, cue right {} % (pass: not both >= {} %)",
                                        fixed(SL.mean), fixed(SR.mean), fixed(follow, 0))});
      int prefer_l = 0, prefer_r = 0;
      for (std::size_t k = 0; k < runs.size(); ++k) {
        if (l_last[k] >= setup.prefer_ratio * r_last[k] && l_last[k] > 0) ++prefer_l;
        if (r_last[k] >= setup.prefer_ratio * l_last[k] && r_last[k] > 0) ++prefer_r;
      }
      res.claims.push_back({"without memory the robot prefers one side", 2 * std::max(prefer_l, prefer_r) > n,
                            fmt::format("at the end of learning one side's goals >= {} x the other's: left in {} and right in {} "
                                        "of {} runs (pass: one side in more than half)",
                                        fixed(setup.prefer_ratio), prefer_l, prefer_r, n)});
    }

    // Figures: goal rates against time (Fig. A.6), trajectories (Figs. A.7, A.10), PCs (Fig. A.8).
    const std::string tag = memory_ ? "a" : "b";
    {
      SvgPlot p(fmt::format("Fig. A.6({}): {} ({} runs, mean)", tag, per, n), "timestep", per);
      Series sl{"left", {}, {}, "#000000"}, sr{"right", {}, {}, "#1f5fd0"};
      for (std::size_t b = 0; b < bins_l.front().size(); ++b) {
        std::vector<double> vl, vr;
        for (std::size_t k = 0; k < runs.size(); ++k) vl.push_back(bins_l[k][b]), vr.push_back(bins_r[k][b]);
        const double t = static_cast<double>(b) * static_cast<double>(bin);
        sl.x.push_back(t), sr.x.push_back(t);
        sl.y.push_back(make_statistic(vl).mean), sr.y.push_back(make_statistic(vr).mean);
      }
      p.add(sl).add(sr);
      const std::string file = fmt::format("figA_6{}_goal_rates.svg", tag);
      p.save((c.out_dir / file).string());
      res.figures.push_back({file, fmt::format("Fig. A.6({}): goals via the left (black) and right (blue) per {} timesteps", tag, bin)});
    }
    const auto& r0 = runs.front();
    const auto& map = world.map();
    if (!r0.early_paths.empty()) {
      trajectory_plot("first learning episodes (run 0; black: cue left, blue: cue right)", map, r0.early_paths, r0.early_cues)
          .save((c.out_dir / ("figA_7" + tag + "_early.svg")).string());
      trajectory_plot("last learning episodes (run 0)", map, r0.late_paths, r0.late_cues)
          .save((c.out_dir / ("figA_7" + tag + "_late.svg")).string());
      trajectory_plot("final greedy policy (run 0)", map, r0.final_paths,
                      std::vector<Cue>(r0.final_cue.begin(), r0.final_cue.begin() + static_cast<long>(r0.final_paths.size())))
          .save((c.out_dir / ("figA_10" + tag + "_final.svg")).string());
      res.figures.push_back({"figA_7" + tag + "_early.svg", "Fig. A.7: trajectories of the first learning episodes (run 0)"});
      res.figures.push_back({"figA_7" + tag + "_late.svg", "Fig. A.7: trajectories of the last learning episodes (run 0)"});
      res.figures.push_back({"figA_10" + tag + "_final.svg", "Fig. A.10: the final greedy policy's trajectories (run 0)"});
    }
    if (r0.pcs.rows() > 0) {
      SvgPlot p("Fig. A.8: PC1-3 of the final-episode states (run 0, stimulus steps removed)", "step", "PC");
      const char* colours[3] = {"#888888", "#1f5fd0", "#c02020"};
      for (Index k = 0; k < 3; ++k) {
        Series s{fmt::format("PC{}", k + 1), {}, {}, colours[k]};
        for (Index t = 0; t < r0.pcs.rows(); ++t) s.x.push_back(static_cast<double>(t)), s.y.push_back(r0.pcs(t, k));
        p.add(std::move(s));
      }
      p.save((c.out_dir / "figA_8_pcs.svg").string());
      res.figures.push_back({"figA_8_pcs.svg", "Fig. A.8: PC1 (grey), PC2 (blue), PC3 (red) over the final episodes of run 0"});
    }

    // Details: per-run numbers, outcome counts, throughput.
    double s_env = 0, s_critic = 0, s_refit = 0, run_wall = 0;
    Index steps = 0;
    nlohmann::json per_run = nlohmann::json::array();
    for (const auto& o : runs) {
      s_env += o.report.seconds_environment, s_critic += o.report.seconds_critic, s_refit += o.report.seconds_refit;
      steps += o.report.timesteps;
      run_wall += o.wall_seconds;
      nlohmann::json counts = nlohmann::json::object();
      for (const auto& e : o.report.episodes) counts[outcome_name(e.outcome)] = counts.value(outcome_name(e.outcome), 0) + 1;
      nlohmann::json final_counts = nlohmann::json::object();
      for (int v : o.final_outcome) final_counts[outcome_name(v)] = final_counts.value(outcome_name(v), 0) + 1;
      per_run.push_back({{"episodes", o.report.episodes.size()},
                         {"outcomes", counts},
                         {"final_outcomes", final_counts},
                         {"refits", o.report.refits.size()},
                         {"pc_cue_corr", std::vector<double>(o.pc_cue_corr.data(), o.pc_cue_corr.data() + o.pc_cue_corr.size())}});
    }
    const double busy = s_env + s_critic + s_refit;
    res.details() = {{"critic_memory", critic_memory_name(setup.learning.critic.memory)},
                   {"timesteps_per_run", total},
                   {"runs", per_run},
                   {"left_last", l_last},
                   {"right_last", r_last},
                   {"best_pc", best_pc},
                   {"timing",
                    {{"wall_seconds", wall},
                     {"timesteps", steps},
                     {"timesteps_per_cpu_second", busy > 0 ? steps / busy : NAN},
                     {"share_environment", busy > 0 ? s_env / busy : NAN},
                     {"share_critic", busy > 0 ? s_critic / busy : NAN},
                     {"share_refit", busy > 0 ? s_refit / busy : NAN},
                     {"run_seconds_sum", run_wall}}}};
    return res;
  }

 private:
  bool memory_;
};

}  // namespace

std::shared_ptr<const Experiment> make_rl() { return std::make_shared<ArenaRl>("appA.rl", true); }
std::shared_ptr<const Experiment> make_rl_nomem() { return std::make_shared<ArenaRl>("appA.rl.nomem", false); }

}  // namespace rcnav::experiments::appa
