// ch5.hrc.E4, ch5.hrc.E5, ch5.hrc.noprev: the hierarchical RC navigator (HRC) of thesis
// chapter 5 (Fig. 5.4, equations 5.1-5.5, Tables 5.1-5.3) on the simulated e-puck 3. Per random
// reservoir pair: stage 1 fits the localisation module (current and previous room, WTA) on a
// supervised recording; its test CR is scored on a third recording; stage 2 fits the navigation
// module on a second recording with the localisation module's predictions as inputs; the
// trained graph then drives the robot in closed loop over the test routes (one batched rollout
// per pair) and, in E4, through the kidnapping of Fig. 5.8(c). ch5.hrc.noprev drives the same
// routes with a navigation module that does not see the predicted previous room, beside the
// full model (same localisation module, same navigation reservoir seed).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "ch5/hrc_parts.hpp"
#include "common/classification_task.hpp"
#include "common/figures.hpp"
#include "common/protocol.hpp"
#include "rcnav/experiments/registry.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"

namespace rcnav::experiments::ch5 {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

enum class Kind { Full, NoPrevious };

// What one reservoir pair gives.
struct PairResult {
  double cr_current = NAN, cr_previous = NAN;
  std::vector<int> truth, pred;              // current room per module step (reservoir 0, for the figure)
  std::vector<int> truth_prev, pred_prev;
  std::vector<RouteOutcome> routes, routes_noprev;
  std::vector<sims::Recording> route_recs;   // reservoir 0 only
  std::vector<KidnapOutcome> kidnaps;
  double t_fit_loc = 0, t_test_loc = 0, t_fit_nav = 0, t_routes = 0, t_kidnap = 0;
  std::int64_t route_steps = 0;
};

// A trajectory in the thesis's style: the path coloured from green (start) to blue (end), a
// circle at the start and a cross at the end.
void add_trajectory(SvgPlot& plot, const sims::Recording& rec, std::size_t begin, const std::string& label) {
  const std::size_t T = rec.size();
  if (T <= begin + 1) return;
  constexpr int kChunks = 8;
  for (int k = 0; k < kChunks; ++k) {
    const std::size_t a = begin + (T - begin) * static_cast<std::size_t>(k) / kChunks;
    const std::size_t b = std::min(T - 1, begin + (T - begin) * static_cast<std::size_t>(k + 1) / kChunks);
    Series s{k == 0 ? label : "", {}, {}, fmt::format("#00{:02x}{:02x}", 160 - 20 * k, 32 * k + 31), false};
    for (std::size_t t = a; t <= b; t += 4) s.x.push_back(rec.pose_at(t).x), s.y.push_back(rec.pose_at(t).y);
    s.x.push_back(rec.pose_at(b).x), s.y.push_back(rec.pose_at(b).y);
    plot.add(std::move(s));
  }
  const auto p0 = rec.pose_at(begin), p1 = rec.pose_at(T - 1);
  plot.add_segments({{p1.x - 2, p1.y - 2, p1.x + 2, p1.y + 2, "#000", 1.5}, {p1.x - 2, p1.y + 2, p1.x + 2, p1.y - 2, "#000", 1.5}});
  Series start{"", {p0.x}, {p0.y}, "#000000", true};
  plot.add(std::move(start));
}

std::string room_list(const std::vector<int>& rooms) {
  std::string s;
  for (int r : rooms) s += (s.empty() ? "" : "-") + std::to_string(r);
  return s;
}

class Hrc final : public CatalogueExperiment {
 public:
  Hrc(std::string id, Kind kind, std::string why) : CatalogueExperiment(std::move(id)), kind_(kind), why_(std::move(why)) {}

  ExperimentResult run(const RunContext& c) const override {
    const Config& cfg = c.config;
    const auto t_start = Clock::now();
    const HrcWorld w = load_hrc_world(cfg);
    HrcOptions opts = hrc_options_from_config(cfg);
    engine::ReservoirSpec loc = reservoir_from_config(cfg, "loc");
    engine::ReservoirSpec nav = reservoir_from_config(cfg, "nav");
    const int n = reservoir_count(c);
    const int pairs = std::min<int>(n, static_cast<int>(cfg.integer_in("protocol.nav_reservoirs", 0, 100000)));
    RouteRunOptions ro;
    ro.max_steps = cfg.integer_in("routes.max_steps", 1, 100'000'000);
    ro.warmup_steps = cfg.integer_in("routes.warmup_steps", 0, 1'000'000);
    ro.batched = cfg.boolean("routes.batched");
    const auto tasks = route_tasks(w, static_cast<int>(cfg.integer_in("routes.count", 1, 100000)),
                                   cfg.number_in("routes.jitter_cm", 0.0, 20.0), cfg.number_in("routes.jitter_deg", 0.0, 180.0),
                                   data_seed(c, {4}));
    const int kidnap_trials = static_cast<int>(cfg.integer_in("kidnap.trials", 0, 10000));
    const std::int64_t window = cfg.integer_in("scoring.transition_window", 1, 1'000'000);

    // The three supervised recordings (stage 1, stage 2, localisation test).
    auto t0 = Clock::now();
    const SupervisedData s1 = record_supervised(w, data_seed(c, {kRecording}), cfg.integer_in("data.loc_steps", 100, 100'000'000));
    const SupervisedData s2 = record_supervised(w, data_seed(c, {kSecondRecording}), cfg.integer_in("data.nav_steps", 100, 100'000'000));
    const SupervisedData test = record_supervised(w, data_seed(c, {3}), cfg.integer_in("data.test_steps", 100, 100'000'000));
    const double t_record = seconds_since(t0);

    std::vector<PairResult> out(static_cast<std::size_t>(n));
    t0 = Clock::now();
    for_each_reservoir(n, c.progress, [&](int r) {
      PairResult& pr = out[static_cast<std::size_t>(r)];
      engine::ReservoirSpec l = loc, v = nav;
      l.seed = reservoir_seed(c.seed, r, 1);
      v.seed = reservoir_seed(c.seed, r, 2);
      engine::ReservoirGraph g = engine::ReservoirGraph::generate(hrc_spec(w, l, v, opts));
      auto tt = Clock::now();
      g.fit_module("loc", std::span(&s1.external, 1), std::span(&s1.rooms, 1));
      pr.t_fit_loc = seconds_since(tt);
      tt = Clock::now();
      score_localisation(g, w, test, opts.loc_rate, loc.warmup, pr, r == 0);
      pr.t_test_loc = seconds_since(tt);
      if (r >= pairs) return;
      tt = Clock::now();
      g.fit_module("nav", std::span(&s2.external, 1), std::span(&s2.wheels, 1));
      pr.t_fit_nav = seconds_since(tt);
      tt = Clock::now();
      auto recs = run_routes(g, w, tasks, ro);
      for (std::size_t i = 0; i < tasks.size(); ++i) {
        pr.routes.push_back(judge_route(w, recs[i], tasks[i].from, tasks[i].to, ro.warmup_steps));
        pr.route_steps += static_cast<std::int64_t>(recs[i].size());
      }
      pr.t_routes = seconds_since(tt);
      if (r == 0) pr.route_recs = std::move(recs);
      if (kind_ == Kind::NoPrevious) {
        HrcOptions no = opts;
        no.previous_room = false;
        engine::ReservoirGraph h = engine::ReservoirGraph::generate(hrc_spec(w, l, v, no));
        h.set_readouts(h.index("loc"), g.readouts(g.index("loc")));  // same weights (same spec, sizes, seed)
        h.fit_module("nav", std::span(&s2.external, 1), std::span(&s2.wheels, 1));
        const auto recs2 = run_routes(h, w, tasks, ro);
        for (std::size_t i = 0; i < tasks.size(); ++i)
          pr.routes_noprev.push_back(judge_route(w, recs2[i], tasks[i].from, tasks[i].to, ro.warmup_steps));
      }
      tt = Clock::now();
      for (int k = 0; k < kidnap_trials; ++k) pr.kidnaps.push_back(run_kidnap(g, w, kidnap_task(cfg, w, c, k), ro));
      pr.t_kidnap = seconds_since(tt);
      if (r != 0)
        for (auto& kd : pr.kidnaps) kd.before = {}, kd.after = {};
    });
    const double t_loop = seconds_since(t0);

    ExperimentResult res;
    const std::string env = cfg.string("world.map");
    std::vector<double> cur, prev;
    for (const auto& p : out) cur.push_back(p.cr_current), prev.push_back(p.cr_previous);
    auto add = [&](const std::string& metric, const std::string& unit, const Statistic& s, std::string_view key) {
      auto row = make_row(id(), metric, unit, s, cfg, key);
      note_if_notable(row, why_);
      res.rows.push_back(row);
      return s;
    };
    add("localisation test CR, current room", "%", make_statistic(cur), "thesis.cr_current");
    add("localisation test CR, previous room", "%", make_statistic(prev), "thesis.cr_previous");
    const std::size_t R = tasks.size();
    if (pairs > 0) {
      const auto full = add_route_rows(res, out, pairs, R, false, cfg, w);
      if (kind_ == Kind::NoPrevious) {
        const auto ablated = add_route_rows(res, out, pairs, R, true, cfg, w);
        const int a = full.completed + full.shortest, b = ablated.completed + ablated.shortest;
        res.claims.push_back({"without the predicted previous room, navigation performance drops (" + env + ")", b < a,
                              fmt::format("completed + shortest: {} + {} of {} route runs with y_p, {} + {} without", full.completed,
                                          full.shortest, full.runs, ablated.completed, ablated.shortest)});
      } else if (env == "E4") {
        res.claims.push_back({"every E4 route completes by the shortest path", full.shortest == full.runs,
                              fmt::format("{} of {} route runs by a shortest path, {} completed ({} routes x {} reservoir pairs)",
                                          full.shortest, full.runs, full.completed, R, pairs)});
        res.claims.push_back({"no collision on any E4 route", full.collided == 0,
                              fmt::format("{} of {} route runs touched a wall", full.collided, full.runs)});
      } else {
        res.claims.push_back({"E5: every task completes, with some detours", full.completed == full.runs && full.shortest < full.runs,
                              fmt::format("{} of {} route runs completed, {} by a shortest path", full.completed, full.runs,
                                          full.shortest)});
      }
    }
    if (kidnap_trials > 0 && pairs > 0) add_kidnap_rows(res, out, pairs, kidnap_trials, cfg, w);
    add_transition_claim(res, out[0], window, env);
    add_figures(res, c, w, s1, out[0], tasks, env);

    // Timing (not in the table: it varies between runs). *_task: wall seconds inside the
    // reservoir tasks, summed over pairs (on a busy machine more than their CPU time).
    double fit_loc = 0, test_loc = 0, fit_nav = 0, routes = 0, kidnap = 0;
    std::int64_t steps = 0;
    for (const auto& p : out)
      fit_loc += p.t_fit_loc, test_loc += p.t_test_loc, fit_nav += p.t_fit_nav, routes += p.t_routes, kidnap += p.t_kidnap,
          steps += p.route_steps;
    // Per route (index into route_list), over the pairs: completed and shortest counts.
    std::vector<int> completed_per_route(R, 0), shortest_per_route(R, 0);
    for (int r = 0; r < pairs; ++r)
      for (std::size_t i = 0; i < out[static_cast<std::size_t>(r)].routes.size(); ++i)
        completed_per_route[i] += out[static_cast<std::size_t>(r)].routes[i].completed,
            shortest_per_route[i] += out[static_cast<std::size_t>(r)].routes[i].shortest;
    res.details() = {{"areas", w.areas},
                   {"completed_per_route", completed_per_route},
                   {"shortest_per_route", shortest_per_route},
                   {"goals", w.goals},
                   {"routes", R},
                   {"route_list", route_names(tasks)},
                   {"reservoirs", n},
                   {"nav_reservoir_pairs", pairs},
                   {"training_routes", {{"stage1", s1.routes}, {"stage2", s2.routes}, {"test", test.routes}}},
                   {"supervisor_collision_steps", {{"stage1", s1.recording.collisions()}, {"stage2", s2.recording.collisions()}}},
                   {"cr_current_per_reservoir", cur},
                   {"cr_previous_per_reservoir", prev},
                   {"closed_loop_robot_steps", steps},
                   {"timing_s",
                    {{"recording", t_record},
                     {"fit_loc_task", fit_loc},
                     {"test_loc_task", test_loc},
                     {"fit_nav_task", fit_nav},
                     {"routes_task", routes},
                     {"kidnap_task", kidnap},
                     {"reservoir_loop_wall", t_loop},
                     {"closed_loop_steps_per_task_s", routes > 0 ? static_cast<double>(steps) / routes : 0.0},
                     {"total_wall", seconds_since(t_start)}}}};
    return res;
  }

 private:
  struct Counts {
    int runs = 0, completed = 0, shortest = 0, collided = 0;
  };

  // Current/previous room CR on the test recording: module step k of the localisation module
  // (its input window ends at base step k d) is scored against the true rooms at base step k d;
  // the first `warmup` module steps (the reservoir's transient from x = 0, as in training) and,
  // for the previous room, steps before the first room change are not scored.
  static void score_localisation(const engine::ReservoirGraph& g, const HrcWorld& w, const SupervisedData& test, int rate,
                                 Index warmup, PairResult& pr, bool keep) {
    const MatrixXd y = g.predict(g.index("loc"), test.external);
    const Index A = static_cast<Index>(w.areas.size());
    const auto pc = predicted_labels(y.leftCols(A), w.areas), pp = predicted_labels(y.rightCols(A), w.areas);
    std::int64_t nc = 0, okc = 0, np = 0, okp = 0;
    for (Index k = warmup; k < y.rows(); ++k) {
      const auto t = static_cast<std::size_t>(k * rate);
      const int tc = test.current[t], tp = test.previous[t];
      ++nc, okc += pc[static_cast<std::size_t>(k)] == tc;
      if (tp > 0) ++np, okp += pp[static_cast<std::size_t>(k)] == tp;
      if (keep) {
        pr.truth.push_back(tc), pr.pred.push_back(pc[static_cast<std::size_t>(k)]);
        pr.truth_prev.push_back(tp), pr.pred_prev.push_back(pp[static_cast<std::size_t>(k)]);
      }
    }
    pr.cr_current = nc > 0 ? 100.0 * static_cast<double>(okc) / static_cast<double>(nc) : NAN;
    pr.cr_previous = np > 0 ? 100.0 * static_cast<double>(okp) / static_cast<double>(np) : NAN;
  }

  static KidnapTask kidnap_task(const Config& cfg, const HrcWorld& w, const RunContext& c, int k) {
    KidnapTask t;
    t.from = static_cast<int>(cfg.integer("kidnap.from"));
    t.via = static_cast<int>(cfg.integer("kidnap.via"));
    const int to = static_cast<int>(cfg.integer("kidnap.to_room"));
    t.delay = cfg.integer_in("kidnap.delay_steps", 0, 1'000'000);
    const auto* a = w.world.nav.start(t.from);
    const auto* b = w.world.nav.start(to);
    if (a == nullptr || b == nullptr || w.world.nav.start(t.via) == nullptr)
      throw InvalidArgument(fmt::format("kidnap: rooms {}, {}, {} need [[start]] poses in {}", t.from, t.via, to, cfg.string("world.map")));
    Rng rng(data_seed(c, {5, static_cast<std::uint64_t>(k)}));
    const double j = cfg.number_in("routes.jitter_cm", 0.0, 20.0), jd = cfg.number_in("routes.jitter_deg", 0.0, 180.0) * M_PI / 180.0;
    t.start = a->pose;
    t.start.x += rng.uniform(-j, j), t.start.y += rng.uniform(-j, j), t.start.heading += rng.uniform(-jd, jd);
    t.kidnap = b->pose;
    t.kidnap.x += rng.uniform(-j, j), t.kidnap.y += rng.uniform(-j, j), t.kidnap.heading += rng.uniform(-jd, jd);
    t.seed = data_seed(c, {6, static_cast<std::uint64_t>(k)});
    return t;
  }

  Counts add_route_rows(ExperimentResult& res, const std::vector<PairResult>& out, int pairs, std::size_t R, bool ablated,
                        const Config& cfg, const HrcWorld& w) const {
    Counts total;
    std::vector<double> comp, shortest, coll, time;
    for (int r = 0; r < pairs; ++r) {
      const auto& routes = ablated ? out[static_cast<std::size_t>(r)].routes_noprev : out[static_cast<std::size_t>(r)].routes;
      Counts k;
      for (const auto& o : routes) {
        ++k.runs, k.completed += o.completed, k.shortest += o.shortest, k.collided += o.collision_steps > 0;
        if (o.completed) time.push_back(static_cast<double>(o.steps) * w.robot.model.control_dt);
      }
      comp.push_back(100.0 * k.completed / k.runs), shortest.push_back(100.0 * k.shortest / k.runs),
          coll.push_back(100.0 * k.collided / k.runs);
      total.runs += k.runs, total.completed += k.completed, total.shortest += k.shortest, total.collided += k.collided;
    }
    const std::string tag = ablated ? " (no previous room)" : "";
    auto add = [&](const std::string& metric, const std::string& unit, const Statistic& s, std::string_view key) {
      auto row = make_row(id(), metric, unit, s, cfg, ablated ? std::string_view{} : key);
      note_if_notable(row, why_);
      res.rows.push_back(row);
    };
    add(fmt::format("task completion{}, {} of {} route runs ({} routes x {} pairs)", tag, total.completed, total.runs, R, pairs), "%",
        make_statistic(comp), "thesis.completion");
    add(fmt::format("shortest path{}, {} of {} route runs", tag, total.shortest, total.runs), "%", make_statistic(shortest),
        "thesis.shortest");
    add(fmt::format("route runs with a collision{}, {} of {}", tag, total.collided, total.runs), "%", make_statistic(coll),
        "thesis.collisions");
    add(fmt::format("time to goal{} (completed runs)", tag), "s", make_statistic(time), "");
    return total;
  }

  void add_kidnap_rows(ExperimentResult& res, const std::vector<PairResult>& out, int pairs, int trials, const Config& cfg,
                       const HrcWorld& w) const {
    int runs = 0, reached = 0, recovered = 0, direct = 0;
    std::vector<double> rate, time;
    for (int r = 0; r < pairs; ++r) {
      int ok = 0, tries = 0;
      for (const auto& k : out[static_cast<std::size_t>(r)].kidnaps) {
        ++runs, reached += k.reached_via;
        if (!k.reached_via) continue;  // never got to the kidnapping
        ++tries, ok += k.recovered, recovered += k.recovered, direct += k.direct;
        if (k.recovered) time.push_back(static_cast<double>(k.steps_after) * w.robot.model.control_dt);
      }
      if (tries > 0) rate.push_back(100.0 * ok / tries);
    }
    const int kidnapped = reached;
    res.rows.push_back(make_row(id(), fmt::format("kidnapping: recovered, {} of {} kidnapped runs ({} trials x {} pairs; {} reached room {})",
                                                  recovered, kidnapped, trials, pairs, reached, cfg.integer("kidnap.via")),
                                "%", make_statistic(rate), cfg, "thesis.kidnap_recovery"));
    res.rows.push_back(make_row(id(), fmt::format("kidnapping: direct way back (shortest), {} of {}", direct, kidnapped), "%",
                                {kidnapped > 0 ? 100.0 * direct / kidnapped : NAN, NAN, kidnapped}, cfg, ""));
    res.rows.push_back(make_row(id(), "kidnapping: time from the kidnap to the goal (recovered runs)", "s", make_statistic(time), cfg, ""));
    res.claims.push_back({"the robot recovers from kidnapping without being trained on it",
                          kidnapped > 0 && 10 * recovered >= 9 * kidnapped,
                          fmt::format("{} of {} kidnapped runs reached room {} (rule: at least 90 %), {} by the direct way", recovered,
                                      kidnapped, cfg.integer("kidnap.from"), direct)});
  }

  // As ch4's room experiments: more than half of the wrong test steps (reservoir 0, current
  // room) lie within `window` module steps of a true room change, and a larger share of them
  // than of all test steps.
  static void add_transition_claim(ExperimentResult& res, const PairResult& p, std::int64_t window, const std::string& env) {
    const auto near = steps_to_label_change(p.truth);
    std::size_t wrong = 0, wrong_near = 0, all_near = 0;
    for (std::size_t t = 0; t < p.truth.size(); ++t) {
      const bool is_near = near[t] <= window;
      all_near += is_near;
      if (p.pred[t] != p.truth[t]) ++wrong, wrong_near += is_near;
    }
    const double share = wrong > 0 ? 100.0 * static_cast<double>(wrong_near) / static_cast<double>(wrong) : 0.0;
    const double base = p.truth.empty() ? 0.0 : 100.0 * static_cast<double>(all_near) / static_cast<double>(p.truth.size());
    res.claims.push_back({"localisation errors gather at room transitions (" + env + ")",
                          wrong > 0 && 2 * wrong_near > wrong && share > base,
                          fmt::format("{:.1f} % of the {} wrong test steps (current room, reservoir 0) lie within {} module steps "
                                      "of a room change, where {:.1f} % of all test steps lie",
                                      share, wrong, window, base)});
  }

  void add_figures(ExperimentResult& res, const RunContext& c, const HrcWorld& w, const SupervisedData& s1, const PairResult& p,
                   const std::vector<RouteTask>& tasks, const std::string& env) const {
    if (kind_ != Kind::Full) return;
    const bool e4 = env == "E4";
    const auto& spec = w.world.map();
    // Fig. 5.6: the first supervised routes of the training recording.
    {
      const std::size_t T = std::min<std::size_t>(s1.recording.size(), e4 ? 12000 : 20000);
      SvgPlot plot(fmt::format("Fig. 5.6({}): supervised training trajectory in {} (first {} steps)", e4 ? "a" : "b", env, T), "x (cm)", "y (cm)");
      plot.add_segments(wall_segments(spec)).equal_aspect();
      Series s{"route supervisor", {}, {}, "#2ca02c", false};
      for (std::size_t t = 0; t < T; t += 4) s.x.push_back(s1.recording.pose_at(t).x), s.y.push_back(s1.recording.pose_at(t).y);
      plot.add(std::move(s));
      const std::string file = fmt::format("fig5_6{}_training_{}.svg", e4 ? "a" : "b", env);
      plot.save((c.out_dir / file).string());
      res.figures.push_back({file, fmt::format("Fig. 5.6({}): a supervised training trajectory in {}", e4 ? "a" : "b", env)});
    }
    // Fig. 5.7: predicted vs true room against time (test, reservoir 0).
    for (const bool previous : {false, true}) {
      const std::string what = previous ? "previous" : "current";
      const std::string file = fmt::format("fig5_7_{}_room_{}.svg", what, env);
      label_time_plot(fmt::format("Fig. 5.7: {} room in {} (test, reservoir 0, module steps)", what, env), "room",
                      previous ? p.truth_prev : p.truth, previous ? p.pred_prev : p.pred, 1)
          .save((c.out_dir / file).string());
      res.figures.push_back({file, fmt::format("Fig. 5.7: true (grey) and predicted {} room in {} (black; red = wrong)", what, env)});
    }
    // Figs. 5.8 / 5.9: closed-loop routes of reservoir pair 0.
    if (p.route_recs.empty()) return;
    struct Wanted { std::string fig; std::vector<std::pair<int, int>> routes; };
    const std::vector<Wanted> wanted = e4 ? std::vector<Wanted>{{"5_8a", {{1, 3}}}, {"5_8b", {{3, 2}}}}
                                          : std::vector<Wanted>{{"5_9a", {{1, 7}}}, {"5_9b", {{7, 1}}}, {"5_9c", {{9, 1}}}, {"5_9d", {{1, 3}, {3, 9}}}};
    for (const auto& f : wanted) {
      std::string what;
      std::vector<std::size_t> shown;
      for (const auto& [from, to] : f.routes)
        for (std::size_t i = 0; i < tasks.size(); ++i)
          if (tasks[i].from == from && tasks[i].to == to) {
            const auto o = judge_route(w, p.route_recs[i], from, to, 0);
            what += fmt::format("{}{} -> {} via {} ({})", what.empty() ? "" : "; ", from, to, room_list(o.rooms),
                                o.shortest ? "shortest" : o.completed ? "completed" : "not completed");
            shown.push_back(i);
            break;
          }
      if (shown.empty()) continue;
      const std::string fig = "Fig. " + f.fig.substr(0, 1) + "." + f.fig.substr(2, 1) + "(" + f.fig.substr(3) + ")";
      SvgPlot plot(fig + ": HRC in closed loop, " + what, "x (cm)", "y (cm)");
      plot.add_segments(wall_segments(spec)).equal_aspect();
      for (const std::size_t i : shown)
        add_trajectory(plot, p.route_recs[i], 0, fmt::format("{} -> {}", tasks[i].from, tasks[i].to));
      const std::string file = "fig" + f.fig + "_" + env + ".svg";
      plot.save((c.out_dir / file).string());
      res.figures.push_back({file, fig + ": " + what + " (reservoir pair 0; green -> blue over time, circle start, cross end)"});
    }
    if (e4 && !p.kidnaps.empty() && p.kidnaps[0].reached_via) {
      const auto& k = p.kidnaps[0];
      SvgPlot plot(fmt::format("Fig. 5.8(c): kidnapping in E4 ({}, {:.0f} s after the kidnap)", k.recovered ? "recovered" : "not recovered",
                               static_cast<double>(k.steps_after) * w.robot.model.control_dt),
                   "x (cm)", "y (cm)");
      plot.add_segments(wall_segments(spec)).equal_aspect();
      add_trajectory(plot, k.before, 0, "before the kidnap");
      add_trajectory(plot, k.after, 0, "after the kidnap");
      const std::string file = "fig5_8c_kidnap_E4.svg";
      plot.save((c.out_dir / file).string());
      res.figures.push_back({file, "Fig. 5.8(c): room 1 -> 3, goal back to 1, kidnapped to room 2 (reservoir pair 0, trial 0)"});
    }
  }

  static std::vector<std::string> route_names(const std::vector<RouteTask>& tasks) {
    std::vector<std::string> s;
    for (const auto& t : tasks) s.push_back(fmt::format("{}->{}", t.from, t.to));
    return s;
  }

  Kind kind_;
  std::string why_;
};

constexpr const char* kWhy =
    "rcnav's E4/E5 maps, Braitenberg supervisor and e-puck 3 are re-creations (the thesis publishes neither maps nor "
    "coefficients), and the online downsampling and goal encoding are rcnav's choices (docs/ch5.md)";

}  // namespace

std::shared_ptr<const Experiment> make_hrc_e4() { return std::make_shared<Hrc>("ch5.hrc.E4", Kind::Full, kWhy); }
std::shared_ptr<const Experiment> make_hrc_e5() { return std::make_shared<Hrc>("ch5.hrc.E5", Kind::Full, kWhy); }
std::shared_ptr<const Experiment> make_hrc_noprev() { return std::make_shared<Hrc>("ch5.hrc.noprev", Kind::NoPrevious, kWhy); }

}  // namespace rcnav::experiments::ch5
