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
#include "recna_claims.hpp"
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

// The training and generalisation worlds.
struct Worlds {
  sims::MapSpec train_map;
  std::shared_ptr<const sims::WorldGeometry> train_geo;
  std::optional<sims::MapSpec> gen_map;
  std::shared_ptr<const sims::WorldGeometry> gen_geo;  // null: no generalisation test
};

Worlds load_worlds(const RecnaSettings& s) {
  Worlds w{sims::load_world(s.train_world), nullptr, std::nullopt, nullptr};
  w.train_geo = std::make_shared<const sims::WorldGeometry>(w.train_map);
  if (!s.gen_world.empty()) {
    w.gen_map = sims::load_world(s.gen_world);
    w.gen_geo = std::make_shared<const sims::WorldGeometry>(*w.gen_map);
  }
  return w;
}

// The EE stage (selector 0) and TS stage (selector 1) in the training world, as training data.
struct TeacherData {
  sims::Recording ee, ts;
  InputLayout layout;
  std::vector<MatrixXd> inputs, targets;
};

TeacherData record_teachers(const RecnaSettings& s, const Worlds& w, std::uint64_t seed) {
  TeacherData t{teacher_stage(w.train_geo, s.robot, 0, s.steps_per_behaviour, derive_seed(seed, {kTeacher, 0})),
                teacher_stage(w.train_geo, s.robot, 1, s.steps_per_behaviour, derive_seed(seed, {kTeacher, 1})),
                InputLayout{s.robot.sensors, true, true},
                {},
                {}};
  t.inputs = {recording_inputs(t.ee, t.layout), recording_inputs(t.ts, t.layout)};
  t.targets = {recording_targets(t.ee, 1), recording_targets(t.ts, 1)};
  return t;
}

// The plotted reservoir's randomly chosen units for Fig. 3.6 (a partial Fisher-Yates shuffle).
std::vector<Index> pick_plotted_units(Index size, int count, std::uint64_t seed) {
  Rng pick(derive_seed(seed, {kFigure}));
  std::vector<Index> all(static_cast<std::size_t>(size)), units;
  for (Index i = 0; i < size; ++i) all[static_cast<std::size_t>(i)] = i;
  for (int k = 0; k < count && k < size; ++k) {
    const auto j = static_cast<std::size_t>(k) +
                   static_cast<std::size_t>(pick.uniform() * static_cast<double>(all.size() - static_cast<std::size_t>(k)));
    std::swap(all[static_cast<std::size_t>(k)], all[std::min(j, all.size() - 1)]);
    units.push_back(all[static_cast<std::size_t>(k)]);
  }
  return units;
}

// Wraps the plotted network so that its test drive records states for Figs 3.6 and 3.7; the
// actions are the network's own.
sims::FunctionController trace_recorder(EsnController& net, const RecnaSettings& s, FigureTrace& trace) {
  return sims::FunctionController([&net, &s, &trace, step = std::int64_t{0}](const sims::Observation& obs) mutable {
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
}

// One (size, run) task: train the reservoir on the teacher data, then drive it in closed loop in
// the training world and the generalisation world. The plotted reservoir fills `trace`.
RunOutcome train_and_drive(const RecnaSettings& s, const Worlds& w, const TeacherData& t, Index size, int run,
                           std::uint64_t seed, FigureTrace* trace) {
  RunOutcome o;
  o.size = size;
  o.run = run;
  engine::ReservoirSpec spec = s.spec;
  spec.size = o.size;
  spec.seed = derive_seed(seed, {static_cast<std::uint64_t>(o.run), static_cast<std::uint64_t>(o.size)});
  engine::Esn esn = engine::Esn::generate(spec, t.layout.size(), 1);
  const auto t0 = Clock::now();
  engine::TrainReport report;
  esn.set_readout(engine::train_readout(esn, t.inputs, t.targets, {}, &report));
  o.train_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  o.train_nmse = report.train_nmse(0);

  EsnController net = sinar_esn_controller(esn, t.layout);
  const auto u = static_cast<std::uint64_t>(o.run);
  net.reset(0);
  if (trace) {
    trace->units = pick_plotted_units(o.size, s.state_units, seed);
    sims::FunctionController recorder = trace_recorder(net, s, *trace);
    trace->train_rec = test_drive(w.train_geo, s.robot, recorder, s.schedule, derive_seed(seed, {kTest, u, 0}));
    o.train_world = judge(trace->train_rec, s);
  } else {
    o.train_world = judge(test_drive(w.train_geo, s.robot, net, s.schedule, derive_seed(seed, {kTest, u, 0})), s);
  }
  if (w.gen_geo) {
    net.reset(0);
    sims::Recording g = test_drive(w.gen_geo, s.robot, net, s.schedule, derive_seed(seed, {kTest, u, 1}));
    o.gen_world = judge(g, s);
    if (trace) trace->gen_rec = std::move(g);
  }
  return o;
}

// Every (size, run) is an independent task with its own seeds.
std::vector<RunOutcome> run_reservoirs(const RecnaSettings& s, const Worlds& w, const TeacherData& t, int runs,
                                       const RunContext& context, FigureTrace& trace) {
  const std::size_t n_tasks = s.sizes.size() * static_cast<std::size_t>(runs);
  std::vector<RunOutcome> outcomes(n_tasks);
  tbb::parallel_for(std::size_t{0}, n_tasks, [&](std::size_t task) {
    const SerialKernelScope serial;
    const Index size = s.sizes[task / static_cast<std::size_t>(runs)];
    const int run = static_cast<int>(task % static_cast<std::size_t>(runs));
    const bool traced = size == s.figure_size && run == 0;
    outcomes[task] = train_and_drive(s, w, t, size, run, context.seed, traced ? &trace : nullptr);
    if (context.progress) context.progress->advance();
  });
  return outcomes;
}

// The memoryless baseline: a linear readout of [u, 1], same data, same test seeds.
struct Baseline {
  double train_nmse = NAN;
  std::vector<DriveOutcome> runs;
};

MatrixXd fit_linear_readout(const RecnaSettings& s, const TeacherData& t) {
  const Index nf = t.layout.size() + 1;
  kernels::GramAccumulator gram(nf, 1);
  for (std::size_t q = 0; q < t.inputs.size(); ++q) {
    const Index w = std::min<Index>(s.spec.warmup, t.inputs[q].rows());
    const Index T = t.inputs[q].rows() - w;
    MatrixXd Z(T, nf);
    Z << t.inputs[q].bottomRows(T), VectorXd::Ones(T);
    gram.add(Z, t.targets[q].bottomRows(T));
  }
  kernels::RidgeOptions ro;
  ro.lambda = s.spec.ridge;
  ro.unpenalized = {nf - 1};
  ro.allow_singular = true;
  return kernels::ridge_solve(gram, ro).transpose();  // 1 x nf
}

double linear_train_nmse(const RecnaSettings& s, const TeacherData& t, const MatrixXd& W) {
  const Index nf = t.layout.size() + 1;
  std::vector<double> pred, target;
  for (std::size_t q = 0; q < t.inputs.size(); ++q) {
    const Index w = std::min<Index>(s.spec.warmup, t.inputs[q].rows());
    for (Index r = w; r < t.inputs[q].rows(); ++r) {
      pred.push_back(W.leftCols(nf - 1).row(0).dot(t.inputs[q].row(r)) + W(0, nf - 1));
      target.push_back(t.targets[q](r, 0));
    }
  }
  return engine::nmse(Eigen::Map<const MatrixXd>(pred.data(), static_cast<Index>(pred.size()), 1),
                      Eigen::Map<const MatrixXd>(target.data(), static_cast<Index>(target.size()), 1))(0);
}

Baseline run_memoryless_baseline(const RecnaSettings& s, const Worlds& w, const TeacherData& t, int runs,
                                 const RunContext& context) {
  Baseline b;
  b.runs.resize(static_cast<std::size_t>(runs));
  const MatrixXd W = fit_linear_readout(s, t);
  b.train_nmse = linear_train_nmse(s, t, W);
  tbb::parallel_for(0, runs, [&](int r) {
    const SerialKernelScope serial;
    LinearController lin(W, t.layout);
    const auto rec = test_drive(w.train_geo, s.robot, lin, s.schedule,
                                derive_seed(context.seed, {kTest, static_cast<std::uint64_t>(r), 0}));
    b.runs[static_cast<std::size_t>(r)] = judge(rec, s);
    if (context.progress) context.progress->advance();
  });
  return b;
}

// The teachers themselves under the same schedule, criterion and test seeds: what the
// criterion allows in each world (rcnav's worlds and criterion are not the thesis's).
struct TeacherReference {
  std::vector<DriveOutcome> train, gen;
};

TeacherReference drive_teachers(const RecnaSettings& s, const Worlds& w, int runs, std::uint64_t seed) {
  TeacherReference ref{std::vector<DriveOutcome>(static_cast<std::size_t>(runs)),
                       std::vector<DriveOutcome>(w.gen_geo ? runs : 0)};
  tbb::parallel_for(0, runs, [&](int r) {
    const SerialKernelScope serial;
    const auto u = static_cast<std::uint64_t>(r);
    ref.train[static_cast<std::size_t>(r)] =
        judge(teacher_drive(w.train_geo, s.robot, s.schedule, derive_seed(seed, {kTest, u, 0})), s);
    if (w.gen_geo)
      ref.gen[static_cast<std::size_t>(r)] =
          judge(teacher_drive(w.gen_geo, s.robot, s.schedule, derive_seed(seed, {kTest, u, 1})), s);
  });
  return ref;
}

std::vector<bool> correct_flags(const std::vector<DriveOutcome>& v) {
  std::vector<bool> ok;
  for (const auto& o : v) ok.push_back(o.correct);
  return ok;
}

double mean_of(const std::vector<double>& v) { return make_statistic(v).mean; }

// The runs of one reservoir size, column by column.
struct PerSize {
  std::vector<double> nmse, seconds, captures, collisions, gen_captures, gen_collisions;
  std::vector<bool> correct, gen_correct;
};

std::vector<PerSize> group_by_size(const RecnaSettings& s, const std::vector<RunOutcome>& outcomes, bool has_gen) {
  std::vector<PerSize> per(s.sizes.size());
  for (const auto& o : outcomes) {
    auto& p = per[static_cast<std::size_t>(std::find(s.sizes.begin(), s.sizes.end(), o.size) - s.sizes.begin())];
    p.nmse.push_back(o.train_nmse);
    p.seconds.push_back(o.train_seconds);
    p.captures.push_back(o.train_world.captures);
    p.collisions.push_back(o.train_world.collisions);
    p.correct.push_back(o.train_world.correct);
    if (has_gen) {
      p.gen_captures.push_back(o.gen_world.captures);
      p.gen_collisions.push_back(o.gen_world.collisions);
      p.gen_correct.push_back(o.gen_world.correct);
    }
  }
  return per;
}

// Table 3.3 per size, then the generalisation world's rows.
void add_size_rows(ExperimentResult& result, const Config& c, const RecnaSettings& s, const std::vector<PerSize>& per,
                   bool has_gen) {
  const std::string map_note = "rcnav's S1 map and EE/TS teachers are re-creations (the thesis's INASY controllers and map are not available)";
  auto add = [&](ResultRow row, const std::string& why) {
    if (row.differs_notably()) row.note = why;
    result.rows.push_back(std::move(row));
  };
  for (std::size_t i = 0; i < s.sizes.size(); ++i) {
    const Index n = s.sizes[i];
    const auto& p = per[i];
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
  if (has_gen)
    for (std::size_t i = 0; i < s.sizes.size(); ++i) {
      const Index n = s.sizes[i];
      result.rows.push_back(make_row(fmt::format("{} target captures (n_r={})", s.gen_world, n), "captures",
                                     per[i].gen_captures, std::nullopt));
      result.rows.push_back(make_row(fmt::format("{} collisions (n_r={})", s.gen_world, n), "collisions",
                                     per[i].gen_collisions, std::nullopt));
      result.rows.push_back(make_row(fmt::format("{} correct behaviour (n_r={})", s.gen_world, n), "%",
                                     percent_of(per[i].gen_correct), std::nullopt));
    }
}

struct BaselineColumns {
  std::vector<double> captures, collisions;
  std::vector<bool> correct;
};

BaselineColumns baseline_columns(const Baseline& b) {
  BaselineColumns col;
  for (const auto& r : b.runs)
    col.captures.push_back(r.captures), col.collisions.push_back(r.collisions), col.correct.push_back(r.correct);
  return col;
}

void add_baseline_rows(ExperimentResult& result, const Baseline& b, const BaselineColumns& col) {
  result.rows.push_back(make_row("memoryless baseline: training NMSE", "NMSE", {b.train_nmse}, std::nullopt));
  result.rows.push_back(make_row("memoryless baseline: target captures", "captures", col.captures, std::nullopt));
  result.rows.push_back(make_row("memoryless baseline: collisions", "collisions", col.collisions, std::nullopt));
  auto row = make_row("memoryless baseline: correct behaviour", "%", percent_of(col.correct), std::nullopt);
  row.note = "thesis: the memoryless MLP failed in every configuration (no number given)";
  result.rows.push_back(row);
}

void add_teacher_rows(ExperimentResult& result, const RecnaSettings& s, const TeacherReference& ref) {
  // (A generalisation world named like the training world, as in tests, adds no second rows.)
  const bool distinct_gen = s.gen_world != s.train_world;
  for (const auto& [world, v] : {std::pair{s.train_world, &ref.train}, std::pair{s.gen_world, &ref.gen}}) {
    if (v->empty() || (v == &ref.gen && !distinct_gen)) continue;
    std::vector<double> col;
    for (const auto& o : *v) col.push_back(o.collisions);
    result.rows.push_back(make_row(fmt::format("teachers (reference): {} collisions", world), "collisions", col,
                                   std::nullopt));
    auto row = make_row(fmt::format("teachers (reference): {} correct behaviour", world), "%", percent_of(correct_flags(*v)),
                        std::nullopt);
    row.note = "the EE/TS teachers switched by the selector, same schedule and criterion (not in the thesis)";
    result.rows.push_back(row);
  }
}

void add_collision_trend_claim(ExperimentResult& result, const RecnaSettings& s, const std::vector<PerSize>& per) {
  std::vector<std::vector<double>> collisions;
  for (const auto& p : per) collisions.push_back(p.collisions);
  result.claims.push_back(collision_trend_claim(s.sizes, collisions));
}

void add_reliability_claim(ExperimentResult& result, const RecnaSettings& s, const std::vector<PerSize>& per) {
  std::string ev;
  bool pass = true, any = false;
  for (std::size_t i = 0; i < s.sizes.size(); ++i)
    if (s.sizes[i] >= 400) {
      const double pct = mean_of(percent_of(per[i].correct));
      ev += fmt::format("{}n_r={}: {:.0f} %", any ? ", " : "", s.sizes[i], pct);
      pass = pass && pct == 100.0;
      any = true;
    }
  if (any) result.claims.push_back({"reservoirs of 400 units and more perform the selected behaviour reliably", pass,
                                    "correct behaviour " + ev});
}

void add_baseline_claim(ExperimentResult& result, const RecnaSettings& s, const std::vector<PerSize>& per,
                        const BaselineColumns& col) {
  const double res_ok = mean_of(percent_of(per.back().correct)), base_ok = mean_of(percent_of(col.correct));
  const double res_col = mean_of(per.back().collisions), base_col = mean_of(col.collisions);
  const bool pass = res_ok > base_ok || (res_ok == base_ok && res_col < base_col);
  result.claims.push_back({"the reservoir beats the memoryless baseline", pass,
                           fmt::format("n_r={}: {:.0f} % correct, {:.1f} collisions; baseline: {:.0f} % correct, {:.1f} collisions",
                                       s.sizes.back(), res_ok, res_col, base_ok, base_col)});
}

void add_generalisation_claim(ExperimentResult& result, const RecnaSettings& s, const std::vector<PerSize>& per,
                              const TeacherReference& ref) {
  const double pct = mean_of(percent_of(per.back().gen_correct));
  result.claims.push_back({"the controller trained in " + s.train_world + " generalises to " + s.gen_world,
                           pct >= 50.0,
                           fmt::format("n_r={}: {:.0f} % of runs correct after every switch in {} (pass: >= 50 %); "
                                       "the teachers themselves: {:.0f} % in {}, {:.0f} % in {}",
                                       s.sizes.back(), pct, s.gen_world, mean_of(percent_of(correct_flags(ref.gen))),
                                       s.gen_world, mean_of(percent_of(correct_flags(ref.train))), s.train_world)});
}

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Figs 3.6 and 3.7 from the plotted reservoir, and the separability claim on its PCA states.
nlohmann::json add_state_analysis(ExperimentResult& result, const RecnaSettings& s, const FigureTrace& trace,
                                  RecnaFigureData& fd) {
  fd.units = trace.units;
  fd.unit_times = trace.unit_times;
  fd.reservoir_size = s.figure_size;
  const auto k_units = static_cast<Index>(trace.units.size());
  if (k_units > 0)
    fd.unit_states = Eigen::Map<const RowMajor>(trace.unit_values.data(), static_cast<Index>(trace.unit_times.size()), k_units);
  nlohmann::json state_json = nlohmann::json::object();
  const auto pca_n = static_cast<Index>(trace.pca_ts.size());
  if (pca_n >= 3 && s.figure_size >= 3) {
    const Eigen::Map<const RowMajor> X(trace.pca_rows.data(), pca_n, s.figure_size);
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
  return state_json;
}

// Fig. 3.9 and the smoothness claim: EE turning commands of the teacher and of the network.
void add_smoothness_claim(ExperimentResult& result, const RecnaSettings& s, const TeacherData& t,
                          const FigureTrace& trace, RecnaFigureData& fd) {
  for (std::size_t i = 0; i < t.ee.size() && static_cast<int>(fd.teacher_turn.size()) < s.turning_steps; ++i)
    fd.teacher_turn.push_back(t.ee.action()[2 * i]);
  for (std::size_t i = 0; i < trace.train_rec.size() && static_cast<int>(fd.network_turn.size()) < s.turning_steps; ++i)
    if (trace.train_rec.behaviour()[i] < 0.5 && !trace.train_rec.held()[i]) fd.network_turn.push_back(trace.train_rec.action()[2 * i]);
  if (fd.teacher_turn.size() > 1 && fd.network_turn.size() > 1) {
    const double jt = mean_abs_step(fd.teacher_turn), jn = mean_abs_step(fd.network_turn);
    result.claims.push_back({"the network's turning output is smoother than the teacher's", jn < jt,
                             fmt::format("mean |change per step| of the EE turn command: network {:.2f} deg, teacher {:.2f} deg",
                                         jn, jt)});
  }
}

nlohmann::json drive_json(const DriveOutcome& o) {
  return {{"captures", o.captures}, {"collisions", o.collisions}, {"correct", o.correct}, {"periods", periods_json(o.periods)}};
}

nlohmann::json runs_json(const RecnaSettings& s, const std::vector<RunOutcome>& outcomes, bool has_gen) {
  auto jr = nlohmann::json::array();
  for (const auto& o : outcomes) {
    nlohmann::json j = {{"size", o.size}, {"run", o.run}, {"train_nmse", o.train_nmse}, {"train_seconds", o.train_seconds},
                        {s.train_world, drive_json(o.train_world)}};
    if (has_gen) j[s.gen_world] = drive_json(o.gen_world);
    jr.push_back(j);
  }
  return jr;
}

nlohmann::json teacher_reference_json(const RecnaSettings& s, const TeacherReference& ref) {
  auto jt = nlohmann::json::object();
  for (const auto& [world, v] : {std::pair{s.train_world, &ref.train}, std::pair{s.gen_world, &ref.gen}}) {
    auto arr = nlohmann::json::array();
    for (const auto& o : *v) arr.push_back(drive_json(o));
    if (!v->empty() && !jt.contains(world)) jt[world] = arr;
  }
  return jt;
}

void write_details(ExperimentResult& result, const RecnaSettings& s, int runs, const TeacherData& t,
                   const std::vector<RunOutcome>& outcomes, const Baseline* baseline, const TeacherReference& ref,
                   bool has_gen, nlohmann::json state_json) {
  auto& d = result.details();
  d["protocol"] = {{"runs_per_size", runs}, {"sizes", s.sizes}, {"teacher_steps_per_behaviour", s.steps_per_behaviour},
                   {"test_steps", s.schedule.steps}, {"switch_every", s.schedule.switch_every},
                   {"hold_steps", s.schedule.hold_steps}};
  d["teachers"] = {{"ee", {{"captures", t.ee.captures()}, {"collisions", t.ee.collisions()}}},
                   {"ts", {{"captures", t.ts.captures()}, {"collisions", t.ts.collisions()}}}};
  d["runs"] = runs_json(s, outcomes, has_gen);
  if (baseline) {
    auto jb = nlohmann::json::array();
    for (const auto& b : baseline->runs) jb.push_back(drive_json(b));
    d["baseline"] = {{"train_nmse", baseline->train_nmse}, {"runs", jb}};
  }
  d["teacher_reference"] = teacher_reference_json(s, ref);
  d["reservoir_states"] = std::move(state_json);
}

}  // namespace

ExperimentResult RecnaExperiment::run(const RunContext& context) const {
  const Config& c = context.config;
  const RecnaSettings s = RecnaSettings::from(c);
  const int runs = context.reservoirs > 0 ? context.reservoirs : s.runs;
  const Worlds w = load_worlds(s);
  const bool has_gen = w.gen_geo != nullptr;
  const TeacherData t = record_teachers(s, w, context.seed);

  if (context.progress)
    context.progress->set_total(static_cast<std::int64_t>(s.sizes.size()) * runs + (s.baseline ? runs : 0));
  FigureTrace trace;
  const std::vector<RunOutcome> outcomes = run_reservoirs(s, w, t, runs, context, trace);
  const std::optional<Baseline> baseline =
      s.baseline ? std::optional<Baseline>(run_memoryless_baseline(s, w, t, runs, context)) : std::nullopt;
  const TeacherReference ref = drive_teachers(s, w, runs, context.seed);

  ExperimentResult result;
  const std::vector<PerSize> per = group_by_size(s, outcomes, has_gen);
  const BaselineColumns base_col = baseline ? baseline_columns(*baseline) : BaselineColumns{};
  add_size_rows(result, c, s, per, has_gen);
  if (baseline) add_baseline_rows(result, *baseline, base_col);
  add_teacher_rows(result, s, ref);

  add_collision_trend_claim(result, s, per);
  add_reliability_claim(result, s, per);
  if (baseline) add_baseline_claim(result, s, per, base_col);
  if (has_gen) add_generalisation_claim(result, s, per, ref);

  RecnaFigureData fd;
  fd.train_map = &w.train_map;
  fd.gen_map = w.gen_map ? &*w.gen_map : nullptr;
  fd.ee_teacher = &t.ee;
  fd.ts_teacher = &t.ts;
  fd.test_train = &trace.train_rec;
  fd.test_gen = has_gen ? &trace.gen_rec : nullptr;
  fd.schedule = s.schedule;
  nlohmann::json state_json = add_state_analysis(result, s, trace, fd);
  add_smoothness_claim(result, s, t, trace, fd);
  if (!context.out_dir.empty()) result.figures = write_recna_figures(fd, context.out_dir);

  write_details(result, s, runs, t, outcomes, baseline ? &*baseline : nullptr, ref, has_gen, std::move(state_json));
  return result;
}

std::shared_ptr<const Experiment> make_recna() { return std::make_shared<RecnaExperiment>(); }

}  // namespace rcnav::experiments::ch3
