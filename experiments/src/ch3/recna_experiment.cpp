// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 kernels (eigen-solver
// and reductions inlined here) with -march=native; the values are always written before use.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include "recna_experiment.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>

#include "behaviour_criterion.hpp"
#include "network_controllers.hpp"
#include "recna_figures.hpp"
#include "recna_runs.hpp"
#include "recna_settings.hpp"
#include "recording_data.hpp"
#include "common/state_analysis.hpp"
#include "rcnav/engine/esn.hpp"
#include "rcnav/engine/metrics.hpp"
#include "rcnav/engine/readout.hpp"
#include "rcnav/experiments/configs.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/ridge.hpp"
#include "rcnav/kernels/threading.hpp"
#include "rcnav/sims/map.hpp"

namespace rcnav::experiments::ch3 {
namespace {

using Clock = std::chrono::steady_clock;

// Seed-path heads of the streams that are not reservoirs (reservoir r of size n: {r, n}).
const std::uint64_t kTeacher = hash_name("ch3.recna/teacher");
const std::uint64_t kTest = hash_name("ch3.recna/test");
const std::uint64_t kFigure = hash_name("ch3.recna/figure");

// What one closed-loop run in one world gave.
struct DriveOutcome {
  double captures = 0, collisions = 0;
  bool correct = false;
  std::vector<PeriodVerdict> periods;
};

DriveOutcome judge(const sims::Recording& rec, const RecnaSettings& s) {
  DriveOutcome o;
  o.captures = static_cast<double>(rec.captures());
  o.collisions = static_cast<double>(rec.collisions());
  o.periods = judge_periods(rec, s.schedule, s.criterion);
  o.correct = all_correct(o.periods);
  return o;
}

struct RunOutcome {
  Index size = 0;
  int run = 0;
  double train_nmse = NAN, train_seconds = 0;
  DriveOutcome train_world, gen_world;
};

// What the plotted reservoir records for Figs 3.5-3.9.
struct FigureTrace {
  sims::Recording train_rec, gen_rec;
  std::vector<Index> units;
  std::vector<double> unit_times;
  std::vector<double> unit_values;  // row-major T x units
  std::vector<double> pca_rows;     // row-major T' x n_r
  std::vector<bool> pca_ts;
};

nlohmann::json periods_json(const std::vector<PeriodVerdict>& p) {
  auto j = nlohmann::json::array();
  for (const auto& v : p)
    j.push_back({{"begin", v.begin}, {"end", v.end}, {"behaviour", v.behaviour ? "TS" : "EE"},
                 {"captures", v.captures}, {"collisions", v.collisions}, {"correct", v.correct}});
  return j;
}

ResultRow make_row(const std::string& metric, const std::string& unit, const std::vector<double>& values,
                   std::optional<double> thesis) {
  ResultRow row;
  row.experiment = "ch3.recna";
  row.metric = metric;
  row.unit = unit;
  row.thesis = thesis;
  const auto m = make_statistic(values);
  row.rcnav_mean = m.mean;
  row.rcnav_std = m.std;
  row.n = static_cast<int>(values.size());
  return row;
}

std::vector<double> percent_of(const std::vector<bool>& flags) {
  std::vector<double> v;
  for (bool f : flags) v.push_back(f ? 100.0 : 0.0);
  return v;
}

}  // namespace

ExperimentResult RecnaExperiment::run(const RunContext& context) const {
  const Config& c = context.config;
  const RecnaSettings s = RecnaSettings::from(c);
  const int runs = context.reservoirs > 0 ? context.reservoirs : s.runs;

  const sims::MapSpec train_map = sims::load_world(s.train_world);
  const auto train_geo = std::make_shared<const sims::WorldGeometry>(train_map);
  std::optional<sims::MapSpec> gen_map;
  std::shared_ptr<const sims::WorldGeometry> gen_geo;
  if (!s.gen_world.empty()) {
    gen_map = sims::load_world(s.gen_world);
    gen_geo = std::make_shared<const sims::WorldGeometry>(*gen_map);
  }

  // --- teacher data: EE stage (selector 0) and TS stage (selector 1) in the training world ---
  const sims::Recording ee = teacher_stage(train_geo, s.robot, 0, s.steps_per_behaviour,
                                           derive_seed(context.seed, {kTeacher, 0}));
  const sims::Recording ts = teacher_stage(train_geo, s.robot, 1, s.steps_per_behaviour,
                                           derive_seed(context.seed, {kTeacher, 1}));
  const InputLayout layout{s.robot.sensors, true, true};
  const std::vector<MatrixXd> inputs{recording_inputs(ee, layout), recording_inputs(ts, layout)};
  const std::vector<MatrixXd> targets{recording_targets(ee, 1), recording_targets(ts, 1)};

  // --- reservoirs: every (size, run) is an independent task with its own seeds ---
  const std::size_t n_tasks = s.sizes.size() * static_cast<std::size_t>(runs);
  std::vector<RunOutcome> outcomes(n_tasks);
  FigureTrace trace;
  if (context.progress) context.progress->set_total(static_cast<std::int64_t>(n_tasks) + (s.baseline ? runs : 0));

  tbb::parallel_for(std::size_t{0}, n_tasks, [&](std::size_t task) {
    const SerialKernelScope serial;
    RunOutcome& o = outcomes[task];
    o.size = s.sizes[task / static_cast<std::size_t>(runs)];
    o.run = static_cast<int>(task % static_cast<std::size_t>(runs));
    engine::ReservoirSpec spec = s.spec;
    spec.size = o.size;
    spec.seed = derive_seed(context.seed, {static_cast<std::uint64_t>(o.run), static_cast<std::uint64_t>(o.size)});
    engine::Esn esn = engine::Esn::generate(spec, layout.size(), 1);
    const auto t0 = Clock::now();
    engine::TrainReport report;
    esn.set_readout(engine::train_readout(esn, inputs, targets, {}, &report));
    o.train_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    o.train_nmse = report.train_nmse(0);

    const bool traced = o.size == s.figure_size && o.run == 0;
    EsnController net = sinar_esn_controller(esn, layout);
    // The plotted run records states through a wrapper; actions are the network's own.
    std::int64_t step = 0;
    Rng pick(derive_seed(context.seed, {kFigure}));
    if (traced) {
      std::vector<Index> all(static_cast<std::size_t>(o.size));
      for (Index i = 0; i < o.size; ++i) all[static_cast<std::size_t>(i)] = i;
      for (int k = 0; k < s.state_units && k < o.size; ++k) {
        const auto j = static_cast<std::size_t>(k) +
                       static_cast<std::size_t>(pick.uniform() * static_cast<double>(all.size() - static_cast<std::size_t>(k)));
        std::swap(all[static_cast<std::size_t>(k)], all[std::min(j, all.size() - 1)]);
        trace.units.push_back(all[static_cast<std::size_t>(k)]);
      }
    }
    sims::FunctionController recorder([&](const sims::Observation& obs) {
      const sims::Action a = net.act(obs);
      const auto x = net.state();
      const std::size_t stride = std::max<std::size_t>(1, static_cast<std::size_t>(s.schedule.steps / 4000));
      if (static_cast<std::size_t>(step) % stride == 0) {
        trace.unit_times.push_back(static_cast<double>(step));
        for (Index u : trace.units) trace.unit_values.push_back(x(u));
      }
      if (step % s.pca_stride == 0) {
        trace.pca_rows.insert(trace.pca_rows.end(), x.data(), x.data() + x.size());
        trace.pca_ts.push_back(obs.behaviour > 0.5);
      }
      ++step;
      return a;
    });
    net.reset(0);
    sims::Controller& driver = traced ? static_cast<sims::Controller&>(recorder) : net;
    sims::Recording rec = test_drive(train_geo, s.robot, driver, s.schedule,
                                     derive_seed(context.seed, {kTest, static_cast<std::uint64_t>(o.run), 0}));
    o.train_world = judge(rec, s);
    if (traced) trace.train_rec = std::move(rec);
    if (gen_geo) {
      net.reset(0);
      sims::Recording g = test_drive(gen_geo, s.robot, net, s.schedule,
                                     derive_seed(context.seed, {kTest, static_cast<std::uint64_t>(o.run), 1}));
      o.gen_world = judge(g, s);
      if (traced) trace.gen_rec = std::move(g);
    }
    if (context.progress) context.progress->advance();
  });

  // --- memoryless baseline: a linear readout of [u, 1], same data, same test seeds ---
  std::vector<DriveOutcome> base_runs(s.baseline ? static_cast<std::size_t>(runs) : 0);
  double base_nmse = NAN;
  if (s.baseline) {
    const Index nf = layout.size() + 1;
    kernels::GramAccumulator gram(nf, 1);
    for (std::size_t q = 0; q < inputs.size(); ++q) {
      const Index w = std::min<Index>(s.spec.warmup, inputs[q].rows());
      const Index T = inputs[q].rows() - w;
      MatrixXd Z(T, nf);
      Z << inputs[q].bottomRows(T), VectorXd::Ones(T);
      gram.add(Z, targets[q].bottomRows(T));
    }
    kernels::RidgeOptions ro;
    ro.lambda = s.spec.ridge;
    ro.unpenalized = {nf - 1};
    ro.allow_singular = true;
    const MatrixXd W = kernels::ridge_solve(gram, ro).transpose();  // 1 x nf
    std::vector<double> pred, target;
    for (std::size_t q = 0; q < inputs.size(); ++q) {
      const Index w = std::min<Index>(s.spec.warmup, inputs[q].rows());
      for (Index t = w; t < inputs[q].rows(); ++t) {
        pred.push_back(W.leftCols(nf - 1).row(0).dot(inputs[q].row(t)) + W(0, nf - 1));
        target.push_back(targets[q](t, 0));
      }
    }
    base_nmse = engine::nmse(Eigen::Map<const MatrixXd>(pred.data(), static_cast<Index>(pred.size()), 1),
                             Eigen::Map<const MatrixXd>(target.data(), static_cast<Index>(target.size()), 1))(0);
    tbb::parallel_for(0, runs, [&](int r) {
      const SerialKernelScope serial;
      LinearController lin(W, layout);
      const auto rec = test_drive(train_geo, s.robot, lin, s.schedule,
                                  derive_seed(context.seed, {kTest, static_cast<std::uint64_t>(r), 0}));
      base_runs[static_cast<std::size_t>(r)] = judge(rec, s);
      if (context.progress) context.progress->advance();
    });
  }

  // --- the teachers themselves under the same schedule, criterion and test seeds: what the
  // criterion allows in each world (rcnav's worlds and criterion are not the thesis's) ---
  std::vector<DriveOutcome> teacher_train(static_cast<std::size_t>(runs)), teacher_gen(gen_geo ? runs : 0);
  tbb::parallel_for(0, runs, [&](int r) {
    const SerialKernelScope serial;
    const auto u = static_cast<std::uint64_t>(r);
    teacher_train[static_cast<std::size_t>(r)] =
        judge(teacher_drive(train_geo, s.robot, s.schedule, derive_seed(context.seed, {kTest, u, 0})), s);
    if (gen_geo)
      teacher_gen[static_cast<std::size_t>(r)] =
          judge(teacher_drive(gen_geo, s.robot, s.schedule, derive_seed(context.seed, {kTest, u, 1})), s);
  });
  const auto correct_flags = [](const std::vector<DriveOutcome>& v) {
    std::vector<bool> ok;
    for (const auto& o : v) ok.push_back(o.correct);
    return ok;
  };

  // --- table rows ---
  ExperimentResult result;
  const std::string map_note = "rcnav's S1 map and EE/TS teachers are re-creations (the thesis's INASY controllers and map are not available)";
  struct PerSize {
    std::vector<double> nmse, seconds, captures, collisions, gen_captures, gen_collisions;
    std::vector<bool> correct, gen_correct;
  };
  std::vector<PerSize> per(s.sizes.size());
  for (const auto& o : outcomes) {
    auto& p = per[static_cast<std::size_t>(std::find(s.sizes.begin(), s.sizes.end(), o.size) - s.sizes.begin())];
    p.nmse.push_back(o.train_nmse);
    p.seconds.push_back(o.train_seconds);
    p.captures.push_back(o.train_world.captures);
    p.collisions.push_back(o.train_world.collisions);
    p.correct.push_back(o.train_world.correct);
    if (gen_geo) {
      p.gen_captures.push_back(o.gen_world.captures);
      p.gen_collisions.push_back(o.gen_world.collisions);
      p.gen_correct.push_back(o.gen_world.correct);
    }
  }
  for (std::size_t i = 0; i < s.sizes.size(); ++i) {
    const Index n = s.sizes[i];
    const auto& p = per[i];
    auto add = [&](ResultRow row, const std::string& why) {
      if (row.differs_notably()) row.note = why;
      result.rows.push_back(std::move(row));
    };
    add(make_row(fmt::format("training NMSE (n_r={})", n), "NMSE", p.nmse, thesis_value(c, "train_nmse", n)),
        "the NMSE mostly measures the teacher's own output noise, which differs between INASY and rcnav's teachers");
    add(make_row(fmt::format("training time (n_r={})", n), "s", p.seconds, thesis_value(c, "train_time_s", n)),
        "harvest + solve, one core per run, C++ on this machine vs Matlab on a Core2 Duo");
    add(make_row(fmt::format("target captures (n_r={})", n), "captures", p.captures, thesis_value(c, "captures", n)),
        map_note);
    add(make_row(fmt::format("collisions (n_r={})", n), "collisions", p.collisions, thesis_value(c, "collisions", n)),
        map_note);
    add(make_row(fmt::format("correct behaviour (n_r={})", n), "%", percent_of(p.correct),
                 thesis_value(c, "correct_pct", n)),
        map_note + "; the criterion is rcnav's (docs/ch3.md)");
  }
  if (gen_geo)
    for (std::size_t i = 0; i < s.sizes.size(); ++i) {
      const Index n = s.sizes[i];
      result.rows.push_back(make_row(fmt::format("{} target captures (n_r={})", s.gen_world, n), "captures",
                                     per[i].gen_captures, std::nullopt));
      result.rows.push_back(make_row(fmt::format("{} collisions (n_r={})", s.gen_world, n), "collisions",
                                     per[i].gen_collisions, std::nullopt));
      result.rows.push_back(make_row(fmt::format("{} correct behaviour (n_r={})", s.gen_world, n), "%",
                                     percent_of(per[i].gen_correct), std::nullopt));
    }
  std::vector<double> bcap, bcol;
  std::vector<bool> bok;
  for (const auto& b : base_runs) bcap.push_back(b.captures), bcol.push_back(b.collisions), bok.push_back(b.correct);
  if (s.baseline) {
    result.rows.push_back(make_row("memoryless baseline: training NMSE", "NMSE", {base_nmse}, std::nullopt));
    result.rows.push_back(make_row("memoryless baseline: target captures", "captures", bcap, std::nullopt));
    result.rows.push_back(make_row("memoryless baseline: collisions", "collisions", bcol, std::nullopt));
    auto row = make_row("memoryless baseline: correct behaviour", "%", percent_of(bok), std::nullopt);
    row.note = "thesis: the memoryless MLP failed in every configuration (no number given)";
    result.rows.push_back(row);
  }

  // (A generalisation world named like the training world, as in tests, adds no second rows.)
  const bool distinct_gen = s.gen_world != s.train_world;
  for (const auto& [world, v] : {std::pair{s.train_world, &teacher_train}, std::pair{s.gen_world, &teacher_gen}}) {
    if (v->empty() || (v == &teacher_gen && !distinct_gen)) continue;
    std::vector<double> col;
    for (const auto& o : *v) col.push_back(o.collisions);
    result.rows.push_back(make_row(fmt::format("teachers (reference): {} collisions", world), "collisions", col,
                                   std::nullopt));
    auto row = make_row(fmt::format("teachers (reference): {} correct behaviour", world), "%", percent_of(correct_flags(*v)),
                        std::nullopt);
    row.note = "the EE/TS teachers switched by the selector, same schedule and criterion (not in the thesis)";
    result.rows.push_back(row);
  }

  // --- claims ---
  const auto mean = [](const std::vector<double>& v) { return make_statistic(v).mean; };
  {
    std::string ev;
    for (std::size_t i = 0; i < s.sizes.size(); ++i)
      ev += fmt::format("{}n_r={}: {:.1f}", i ? ", " : "", s.sizes[i], mean(per[i].collisions));
    const bool pass = s.sizes.size() >= 2 && mean(per.back().collisions) < mean(per.front().collisions);
    result.claims.push_back({"more reservoir units give fewer collisions", pass, "mean collisions " + ev});
  }
  {
    std::string ev;
    bool pass = true, any = false;
    for (std::size_t i = 0; i < s.sizes.size(); ++i)
      if (s.sizes[i] >= 400) {
        const double pct = mean(percent_of(per[i].correct));
        ev += fmt::format("{}n_r={}: {:.0f} %", any ? ", " : "", s.sizes[i], pct);
        pass = pass && pct == 100.0;
        any = true;
      }
    if (any) result.claims.push_back({"reservoirs of 400 units and more perform the selected behaviour reliably", pass,
                                      "correct behaviour " + ev});
  }
  if (s.baseline) {
    const double res_ok = mean(percent_of(per.back().correct)), base_ok = mean(percent_of(bok));
    const double res_col = mean(per.back().collisions), base_col = mean(bcol);
    const bool pass = res_ok > base_ok || (res_ok == base_ok && res_col < base_col);
    result.claims.push_back({"the reservoir beats the memoryless baseline", pass,
                             fmt::format("n_r={}: {:.0f} % correct, {:.1f} collisions; baseline: {:.0f} % correct, {:.1f} collisions",
                                         s.sizes.back(), res_ok, res_col, base_ok, base_col)});
  }
  if (gen_geo) {
    const double pct = mean(percent_of(per.back().gen_correct));
    result.claims.push_back({"the controller trained in " + s.train_world + " generalises to " + s.gen_world,
                             pct >= 50.0,
                             fmt::format("n_r={}: {:.0f} % of runs correct after every switch in {} (pass: >= 50 %); "
                                         "the teachers themselves: {:.0f} % in {}, {:.0f} % in {}",
                                         s.sizes.back(), pct, s.gen_world, mean(percent_of(correct_flags(teacher_gen))),
                                         s.gen_world, mean(percent_of(correct_flags(teacher_train))), s.train_world)});
  }

  // --- figures and the state analysis of the plotted reservoir ---
  RecnaFigureData fd;
  fd.train_map = &train_map;
  fd.gen_map = gen_map ? &*gen_map : nullptr;
  fd.ee_teacher = &ee;
  fd.ts_teacher = &ts;
  fd.test_train = &trace.train_rec;
  fd.test_gen = gen_geo ? &trace.gen_rec : nullptr;
  fd.schedule = s.schedule;
  fd.units = trace.units;
  fd.unit_times = trace.unit_times;
  fd.reservoir_size = s.figure_size;
  const auto k_units = static_cast<Index>(trace.units.size());
  if (k_units > 0)
    fd.unit_states = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        trace.unit_values.data(), static_cast<Index>(trace.unit_times.size()), k_units);
  nlohmann::json state_json = nlohmann::json::object();
  const auto pca_n = static_cast<Index>(trace.pca_ts.size());
  if (pca_n >= 3 && s.figure_size >= 3) {
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> X(
        trace.pca_rows.data(), pca_n, s.figure_size);
    const Pca pca = principal_components(X, 3);
    fd.pcs = project(pca, X);
    fd.pcs_ts = trace.pca_ts;
    const double sep = linear_separability(fd.pcs, trace.pca_ts);
    const double explained = pca.variance.sum() / pca.total_variance;
    result.claims.push_back({"the selector moves the reservoir into linearly separable sub-space attractors", sep >= 0.95,
                             fmt::format("a linear boundary on the first 3 PCs ({:.0f} % of the variance) separates {:.1f} % "
                                         "of the EE/TS test states (n_r={}; pass: >= 95 %)",
                                         100.0 * explained, 100.0 * sep, s.figure_size)});
    state_json = {{"pca_explained_variance", explained}, {"pca_separability", sep}, {"pca_samples", pca_n}};
  }
  // Fig. 3.9 and the smoothness claim: EE turning commands of the teacher and of the network.
  for (std::size_t t = 0; t < ee.size() && static_cast<int>(fd.teacher_turn.size()) < s.turning_steps; ++t)
    fd.teacher_turn.push_back(ee.action()[2 * t]);
  for (std::size_t t = 0; t < trace.train_rec.size() && static_cast<int>(fd.network_turn.size()) < s.turning_steps; ++t)
    if (trace.train_rec.behaviour()[t] < 0.5 && !trace.train_rec.held()[t]) fd.network_turn.push_back(trace.train_rec.action()[2 * t]);
  if (fd.teacher_turn.size() > 1 && fd.network_turn.size() > 1) {
    const double jt = mean_abs_step(fd.teacher_turn), jn = mean_abs_step(fd.network_turn);
    result.claims.push_back({"the network's turning output is smoother than the teacher's", jn < jt,
                             fmt::format("mean |change per step| of the EE turn command: network {:.2f} deg, teacher {:.2f} deg",
                                         jn, jt)});
  }
  if (!context.out_dir.empty()) result.figures = write_recna_figures(fd, context.out_dir);

  // --- details ---
  auto& d = result.details();
  d["protocol"] = {{"runs_per_size", runs}, {"sizes", s.sizes}, {"teacher_steps_per_behaviour", s.steps_per_behaviour},
                   {"test_steps", s.schedule.steps}, {"switch_every", s.schedule.switch_every},
                   {"hold_steps", s.schedule.hold_steps}};
  d["teachers"] = {{"ee", {{"captures", ee.captures()}, {"collisions", ee.collisions()}}},
                   {"ts", {{"captures", ts.captures()}, {"collisions", ts.collisions()}}}};
  auto jr = nlohmann::json::array();
  for (const auto& o : outcomes) {
    nlohmann::json j = {{"size", o.size}, {"run", o.run}, {"train_nmse", o.train_nmse}, {"train_seconds", o.train_seconds},
                        {s.train_world, {{"captures", o.train_world.captures}, {"collisions", o.train_world.collisions},
                                         {"correct", o.train_world.correct}, {"periods", periods_json(o.train_world.periods)}}}};
    if (gen_geo)
      j[s.gen_world] = {{"captures", o.gen_world.captures}, {"collisions", o.gen_world.collisions},
                        {"correct", o.gen_world.correct}, {"periods", periods_json(o.gen_world.periods)}};
    jr.push_back(j);
  }
  d["runs"] = jr;
  if (s.baseline) {
    auto jb = nlohmann::json::array();
    for (const auto& b : base_runs)
      jb.push_back({{"captures", b.captures}, {"collisions", b.collisions}, {"correct", b.correct},
                    {"periods", periods_json(b.periods)}});
    d["baseline"] = {{"train_nmse", base_nmse}, {"runs", jb}};
  }
  auto jt = nlohmann::json::object();
  for (const auto& [world, v] : {std::pair{s.train_world, &teacher_train}, std::pair{s.gen_world, &teacher_gen}}) {
    auto arr = nlohmann::json::array();
    for (const auto& o : *v)
      arr.push_back({{"captures", o.captures}, {"collisions", o.collisions}, {"correct", o.correct},
                     {"periods", periods_json(o.periods)}});
    if (!v->empty() && !jt.contains(world)) jt[world] = arr;
  }
  d["teacher_reference"] = jt;
  d["reservoir_states"] = state_json;
  return result;
}

std::shared_ptr<const Experiment> make_recna() { return std::make_shared<RecnaExperiment>(); }

}  // namespace rcnav::experiments::ch3
