#include "tmaze_experiment.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>

#include "common/protocol.hpp"
#include "network_controllers.hpp"
#include "plots.hpp"
#include "recording_data.hpp"
#include "tmaze_claims.hpp"
#include "tmaze_gap.hpp"
#include "rcnav/engine/esn.hpp"
#include "rcnav/engine/readout.hpp"
#include "rcnav/experiments/configs.hpp"
#include "rcnav/experiments/svg_plot.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/threading.hpp"
#include "rcnav/sims/map.hpp"
#include "rcnav/sims/sinar/robot.hpp"
#include "rcnav/sims/sinar/tmaze.hpp"

namespace rcnav::experiments::ch3 {
namespace {

using sims::sinar::Side;

const std::uint64_t kData = hash_name("ch3.tmaze/data");
const std::uint64_t kTest = hash_name("ch3.tmaze/test");

struct TmazeSettings {
  std::vector<std::string> worlds, labels;
  std::vector<int> test_steps;
  std::vector<int> sensors;
  double train_noise = 0.05;
  std::vector<double> test_noise;
  double turn_noise_deg = 2.0, speed_noise = 0.5;
  int episodes = 50, max_steps = 200;
  sims::sinar::TmazeEpisodeOptions episode;
  engine::ReservoirSpec spec;
  int reservoirs = 10, runs = 30;

  static TmazeSettings from(const Config& c, int reservoirs_override) {
    TmazeSettings s;
    s.worlds = c.strings("mazes.worlds");
    s.labels = c.strings("mazes.labels");
    for (auto n : c.integers("mazes.test_steps")) {
      if (n < 1 || n > 100000) throw InvalidArgument(fmt::format("mazes.test_steps: {} must be in [1, 100000]", n));
      s.test_steps.push_back(static_cast<int>(n));
    }
    if (s.worlds.empty() || s.labels.size() != s.worlds.size() || s.test_steps.size() != s.worlds.size())
      throw InvalidArgument(fmt::format("mazes: worlds, labels and test_steps need the same (nonzero) length, got {}, {}, {}",
                                        s.worlds.size(), s.labels.size(), s.test_steps.size()));
    for (auto n : c.integers("robot.sensors")) {
      if (n < 1 || n > 360) throw InvalidArgument(fmt::format("robot.sensors: {} must be in [1, 360]", n));
      s.sensors.push_back(static_cast<int>(n));
    }
    if (s.sensors.empty()) throw InvalidArgument("robot.sensors: needs at least one robot model");
    s.train_noise = c.number_in("robot.train_noise", 0.0, 1.0);
    for (double v : c.numbers("robot.test_noise")) {
      if (!(v >= 0.0 && v <= 1.0)) throw InvalidArgument(fmt::format("robot.test_noise: {} is outside [0, 1]", v));
      s.test_noise.push_back(v);
    }
    if (s.test_noise.empty()) throw InvalidArgument("robot.test_noise: needs at least one noise level");
    s.turn_noise_deg = c.number_in("robot.turn_noise_deg", 0.0, 90.0);
    s.speed_noise = c.number_in("robot.speed_noise", 0.0, 17.0);
    s.episodes = static_cast<int>(c.integer_in("data.episodes", 2, 100000));
    s.max_steps = static_cast<int>(c.integer_in("data.max_steps", 1, 100000));
    s.episode.warmup = static_cast<int>(c.integer_in("episode.warmup", 0, 100000));
    s.episode.start_jitter = c.number_in("episode.start_jitter", 0.0, 1000.0);
    s.episode.heading_jitter_deg = c.number_in("episode.heading_jitter_deg", 0.0, 180.0);
    s.episode.validate();
    // Table 3.4: every [reservoir] key is a ReservoirSpec field.
    s.spec = reservoir_from_config(c);
    s.spec.warmup = s.episode.warmup;  // the still warm-up is what the readout never sees
    s.spec.feedback = false;
    s.spec.validate();
    s.reservoirs = reservoirs_override > 0 ? reservoirs_override
                                           : static_cast<int>(c.integer_in("protocol.reservoirs", 1, 10000));
    s.runs = static_cast<int>(c.integer_in("protocol.runs", 2, 100000));
    if (s.runs % 2 != 0) throw InvalidArgument(fmt::format("protocol.runs: {} must be even (half left, half right)", s.runs));
    return s;
  }

  sims::sinar::RobotOptions robot(int n_sensors, double noise) const {
    auto o = sims::sinar::sinar2();
    o.sensors = n_sensors;
    o.noise = {noise, noise};
    o.turn_noise_deg = turn_noise_deg;
    o.speed_noise = speed_noise;
    o.validate();
    return o;
  }
};

// One maze x robot model: the training data and what its reservoirs did.
struct Condition {
  std::size_t maze = 0, model = 0;
  std::vector<sims::Recording> examples;  // rule-driver runs, warm-up included
  std::vector<Side> example_sides;
  std::vector<double> driver_steps;
  // [reservoir][noise] -> successes by side, and end positions (plotted).
  std::vector<std::vector<std::array<int, 2>>> wins;
  std::vector<std::vector<std::vector<std::array<double, 3>>>> ends;  // x, y, side
  sims::Recording example_test;  // reservoir 0, first left run, first noise level
  // [reservoir][noise] -> cue-to-turn gaps (steps) of the successful runs (tmaze_gap.hpp).
  std::vector<std::vector<std::vector<double>>> gaps;
};

// A turn command this large toward the goal's side starts the turn: the rule driver's turning
// rate at the junction, which the network learnt to imitate.
double turn_start_deg() { return sims::sinar::TmazeDriverOptions{}.turn_rate_deg; }

Side side_of_run(int run) { return run % 2 == 0 ? Side::Left : Side::Right; }

struct Mazes {
  std::vector<sims::MapSpec> maps;
  std::vector<std::shared_ptr<const sims::WorldGeometry>> geos;
};

Mazes load_mazes(const TmazeSettings& s) {
  Mazes m;
  for (const auto& w : s.worlds) {
    m.maps.push_back(sims::load_world(w));
    m.geos.push_back(std::make_shared<const sims::WorldGeometry>(m.maps.back()));
    (void)sims::sinar::TmazeLayout::from_map(m.maps.back());  // fails early on a map without T-maze regions
  }
  return m;
}

// Training data of condition k: rule-driver runs, alternating sign sides.
void record_examples(const TmazeSettings& s, const Mazes& mz, std::size_t k, std::uint64_t seed, Condition& q) {
  q.maze = k / s.sensors.size();
  q.model = k % s.sensors.size();
  const auto layout = sims::sinar::TmazeLayout::from_map(mz.maps[q.maze]);
  sims::sinar::SinarSim sim(mz.geos[q.maze], s.robot(s.sensors[q.model], s.train_noise), 0);
  for (int e = 0; e < s.episodes; ++e) {
    const Side side = side_of_run(e);
    sims::sinar::TmazeDriver driver(layout, side);
    auto run = sims::sinar::run_tmaze_episode(sim, driver, side,
                                              derive_seed(seed, {kData, q.maze, q.model, static_cast<std::uint64_t>(e)}),
                                              s.max_steps, true, s.episode);
    q.driver_steps.push_back(run.steps);
    q.examples.push_back(std::move(run.recording));
    q.example_sides.push_back(side);
  }
}

// Reservoir r of condition `k`: trained on the condition's examples, then tested at every noise
// level; fills q.wins[r] and q.ends[r] (and the example test run of reservoir 0).
void train_and_test_reservoir(const TmazeSettings& s, const Mazes& mz, std::size_t k, std::size_t r, std::uint64_t seed,
                              Condition& q) {
  const InputLayout layout{s.sensors[q.model], true, false};
  std::vector<MatrixXd> inputs, targets;
  for (const auto& rec : q.examples) {
    inputs.push_back(recording_inputs(rec, layout));
    targets.push_back(recording_targets(rec, 2));
  }
  engine::ReservoirSpec spec = s.spec;
  spec.seed = derive_seed(seed, {r, k});
  engine::Esn esn = engine::Esn::generate(spec, layout.size(), 2);
  esn.set_readout(engine::train_readout(esn, inputs, targets));
  EsnController net = sinar_esn_controller(esn, layout);
  for (std::size_t v = 0; v < s.test_noise.size(); ++v) {
    sims::sinar::SinarSim sim(mz.geos[q.maze], s.robot(s.sensors[q.model], s.test_noise[v]), 0);
    for (int run = 0; run < s.runs; ++run) {
      const Side side = side_of_run(run);
      auto out = sims::sinar::run_tmaze_episode(
          sim, net, side, derive_seed(seed, {kTest, q.maze, q.model, r, v, static_cast<std::uint64_t>(run)}),
          s.test_steps[q.maze], false, s.episode);
      q.wins[r][v][side == Side::Left ? 0 : 1] += out.success ? 1 : 0;
      if (out.success)
        if (const auto gap = cue_to_turn_gap(out.recording, side == Side::Left, turn_start_deg()))
          q.gaps[r][v].push_back(static_cast<double>(*gap));
      const auto p = sim.pose();
      q.ends[r][v].push_back({p.x, p.y, side == Side::Left ? 0.0 : 1.0});
      if (r == 0 && v == 0 && run == 0) q.example_test = std::move(out.recording);
    }
  }
}

// Every condition's examples, then every (condition, reservoir) as an independent task.
std::vector<Condition> run_conditions(const TmazeSettings& s, const Mazes& mz, const RunContext& context) {
  const std::size_t n_cond = s.worlds.size() * s.sensors.size();
  const auto n_res = static_cast<std::size_t>(s.reservoirs);
  std::vector<Condition> cond(n_cond);
  tbb::parallel_for(std::size_t{0}, n_cond, [&](std::size_t k) {
    const SerialKernelScope serial;
    record_examples(s, mz, k, context.seed, cond[k]);
  });
  for (auto& q : cond) {
    q.wins.assign(n_res, std::vector<std::array<int, 2>>(s.test_noise.size(), {0, 0}));
    q.ends.assign(n_res, std::vector<std::vector<std::array<double, 3>>>(s.test_noise.size()));
    q.gaps.assign(n_res, std::vector<std::vector<double>>(s.test_noise.size()));
  }
  if (context.progress) context.progress->set_total(static_cast<std::int64_t>(n_cond) * s.reservoirs);
  tbb::parallel_for(std::size_t{0}, n_cond * n_res, [&](std::size_t task) {
    const SerialKernelScope serial;
    train_and_test_reservoir(s, mz, task / n_res, task % n_res, context.seed, cond[task / n_res]);
    if (context.progress) context.progress->advance();
  });
  return cond;
}

// Per-reservoir success percentages of one condition, one side, one noise level.
std::vector<double> success_pct(const TmazeSettings& s, std::size_t v, const Condition& q, int side) {
  const int half = s.runs / 2;
  std::vector<double> p;
  for (const auto& w : q.wins) p.push_back(100.0 * w[v][static_cast<std::size_t>(side)] / half);
  return p;
}

// Mean of left and right success in one table cell.
double cell_success(const TmazeSettings& s, const std::vector<Condition>& cond, std::size_t v, std::size_t maze,
                    std::size_t model) {
  const auto& q = cond[maze * s.sensors.size() + model];
  return 0.5 * (make_statistic(success_pct(s, v, q, 0)).mean + make_statistic(success_pct(s, v, q, 1)).mean);
}

// One row per table cell (maze x model x side), per noise level.
void add_success_rows(ExperimentResult& result, const Config& c, const TmazeSettings& s,
                      const std::vector<Condition>& cond) {
  for (std::size_t v = 0; v < s.test_noise.size(); ++v) {
    const double noise_pct = 100.0 * s.test_noise[v];
    const std::string tkey = fmt::format("thesis.pct_noise{:.0f}", noise_pct);
    const std::vector<double> thesis = c.has(tkey) ? c.numbers(tkey) : std::vector<double>{};
    for (const auto& q : cond)
      for (int side = 0; side < 2; ++side) {
        const auto m = make_statistic(success_pct(s, v, q, side));
        ResultRow row;
        row.experiment = "ch3.tmaze";
        row.metric = fmt::format("maze {}, {} sensors, {} goal, {:g} % noise", s.labels[q.maze], s.sensors[q.model],
                                 side == 0 ? "left" : "right", noise_pct);
        row.unit = "%";
        // The thesis arrays follow maze A, B x 3, 7 sensors x left, right.
        const std::size_t idx = (q.maze * 2 + (s.sensors[q.model] == 7 ? 1 : 0)) * 2 + static_cast<std::size_t>(side);
        if (s.sensors[q.model] == 3 || s.sensors[q.model] == 7)
          if (idx < thesis.size() && q.maze < 2) row.thesis = thesis[idx];
        row.rcnav_mean = m.mean;
        row.rcnav_std = m.std;
        row.n = s.reservoirs;
        if (row.differs_notably())
          row.note = "rcnav's T-mazes, signs and rule driver are re-creations of the missing figures";
        result.rows.push_back(row);
      }
  }
}

void add_driver_rows(ExperimentResult& result, const Config& c, const TmazeSettings& s,
                     const std::vector<Condition>& cond) {
  for (std::size_t m = 0; m < s.worlds.size(); ++m) {
    std::vector<double> steps;
    for (const auto& q : cond)
      if (q.maze == m) steps.insert(steps.end(), q.driver_steps.begin(), q.driver_steps.end());
    const auto ms = make_statistic(steps);
    ResultRow row;
    row.experiment = "ch3.tmaze";
    row.metric = fmt::format("rule-driver run length, maze {}", s.labels[m]);
    row.unit = "steps";
    if (c.has("thesis.driver_steps") && m < c.numbers("thesis.driver_steps").size()) {
      row.thesis = c.numbers("thesis.driver_steps")[m];
      row.thesis_std = c.numbers("thesis.driver_steps_std")[m];
    }
    row.rcnav_mean = ms.mean;
    row.rcnav_std = ms.std;
    row.n = static_cast<int>(steps.size());
    result.rows.push_back(row);
  }
}

// Cue-to-turn gaps of every successful run of condition q at noise level v (all reservoirs).
std::vector<double> pooled_gaps(const Condition& q, std::size_t v) {
  std::vector<double> g;
  for (const auto& per_noise : q.gaps) g.insert(g.end(), per_noise[v].begin(), per_noise[v].end());
  return g;
}

// One row per condition at the first noise level; the thesis's example gaps (Figs 3.12, 3.13)
// belong to 7 sensors at 1 % noise.
void add_gap_rows(ExperimentResult& result, const Config& c, const TmazeSettings& s, const std::vector<Condition>& cond) {
  const std::vector<double> thesis = c.has("thesis.cue_turn_gap") ? c.numbers("thesis.cue_turn_gap") : std::vector<double>{};
  for (const auto& q : cond) {
    const auto m = make_statistic(pooled_gaps(q, 0));
    ResultRow row;
    row.experiment = "ch3.tmaze";
    row.metric = fmt::format("cue-to-turn gap of successful runs, maze {}, {} sensors, {:g} % noise", s.labels[q.maze],
                             s.sensors[q.model], 100.0 * s.test_noise[0]);
    row.unit = "steps";
    if (s.sensors[q.model] == 7 && q.maze < thesis.size()) row.thesis = thesis[q.maze];
    row.rcnav_mean = m.mean;
    row.rcnav_std = m.std;
    row.n = m.n;
    if (row.differs_notably())
      row.note = "the thesis's number is one example run; rcnav's T-mazes and signs are re-creations of the missing figures";
    result.rows.push_back(row);
  }
}

std::size_t model_index(const TmazeSettings& s, int sensors) {
  return static_cast<std::size_t>(std::find(s.sensors.begin(), s.sensors.end(), sensors) - s.sensors.begin());
}

// Cell by cell (maze x noise), mean(left, right) success of 7 sensors against 3.
void add_sensor_claim(ExperimentResult& result, const TmazeSettings& s, const std::vector<Condition>& cond) {
  const std::size_t m3 = model_index(s, 3), m7 = model_index(s, 7);
  if (m3 >= s.sensors.size() || m7 >= s.sensors.size()) return;
  bool pass = true;
  std::string ev;
  for (std::size_t v = 0; v < s.test_noise.size(); ++v)
    for (std::size_t m = 0; m < s.worlds.size(); ++m) {
      const double a = cell_success(s, cond, v, m, m3), b = cell_success(s, cond, v, m, m7);
      pass = pass && b > a;
      ev += fmt::format("{}maze {} {:g} %: 7 sensors {:.0f} % vs 3 sensors {:.0f} %", ev.empty() ? "" : "; ", s.labels[m],
                        100.0 * s.test_noise[v], b, a);
    }
  result.claims.push_back({"7 sensors beat 3 in the T-maze", pass, ev});
}

// Cell by cell (model x noise), maze B against maze A.
void add_maze_claim(ExperimentResult& result, const TmazeSettings& s, const std::vector<Condition>& cond) {
  if (s.worlds.size() < 2) return;
  bool pass = true;
  std::string ev;
  for (std::size_t v = 0; v < s.test_noise.size(); ++v)
    for (std::size_t k = 0; k < s.sensors.size(); ++k) {
      const double a = cell_success(s, cond, v, 0, k), b = cell_success(s, cond, v, 1, k);
      pass = pass && b < a;
      ev += fmt::format("{}{} sensors {:g} %: maze {} {:.0f} % vs maze {} {:.0f} %", ev.empty() ? "" : "; ", s.sensors[k],
                        100.0 * s.test_noise[v], s.labels[1], b, s.labels[0], a);
    }
  result.claims.push_back({"the longer T-maze is harder", pass, ev});
}

// "the network holds the sign across the cue-to-turn gap" (Figs 3.12, 3.13): per maze, the
// successful 7-sensor runs at the first noise level bridge on average at least the thesis's gap.
void add_gap_claim(ExperimentResult& result, const Config& c, const TmazeSettings& s, const std::vector<Condition>& cond) {
  const std::size_t m7 = model_index(s, 7);
  if (m7 >= s.sensors.size() || !c.has("thesis.cue_turn_gap")) return;
  const std::vector<double> thesis = c.numbers("thesis.cue_turn_gap");
  bool pass = true;
  std::string ev;
  for (std::size_t m = 0; m < s.worlds.size() && m < thesis.size(); ++m) {
    const auto g = make_statistic(pooled_gaps(cond[m * s.sensors.size() + m7], 0));
    pass = pass && g.n > 0 && g.mean >= thesis[m];
    ev += fmt::format("{}maze {}: mean {:.1f} steps over {} successful runs (thesis example: {:g})", ev.empty() ? "" : "; ",
                      s.labels[m], g.mean, g.n, thesis[m]);
  }
  result.claims.push_back({"successful runs carry the sign across the thesis's cue-to-turn gap (7 sensors)", pass,
                           ev + fmt::format("; gap = steps from the last step a colour sensor sees the red sign to the "
                                            "first turn command of {:g} deg or more toward the goal, {:g} % noise (pass: "
                                            "mean gap >= the thesis's in every maze)",
                                            turn_start_deg(), 100.0 * s.test_noise[0])});
}

// "more noise hurts maze B with 7 sensors most" (Sec. 3.3.3), over every maze x model cell.
void add_noise_claim(ExperimentResult& result, const TmazeSettings& s, const std::vector<Condition>& cond) {
  const std::size_t m7 = model_index(s, 7);
  if (s.test_noise.size() < 2 || s.worlds.size() < 2 || m7 >= s.sensors.size()) return;
  std::vector<NoiseCell> cells;
  std::size_t target = 0;
  for (std::size_t m = 0; m < s.worlds.size(); ++m)
    for (std::size_t k = 0; k < s.sensors.size(); ++k) {
      if (m == 1 && k == m7) target = cells.size();
      cells.push_back({fmt::format("{}-{}", s.labels[m], s.sensors[k]), cell_success(s, cond, 0, m, k),
                       cell_success(s, cond, s.test_noise.size() - 1, m, k)});
    }
  result.claims.push_back(
      noise_hurts_most_claim(cells, target, 100.0 * s.test_noise.front(), 100.0 * s.test_noise.back()));
}

// End positions (Figs 3.14, 3.15) and an example run (Fig. 3.12(a)), per maze.
void write_tmaze_figures(ExperimentResult& result, const TmazeSettings& s, const Mazes& mz,
                         const std::vector<Condition>& cond, const std::filesystem::path& out_dir) {
  const std::size_t m7 = model_index(s, 7);
  const std::size_t model = m7 < s.sensors.size() ? m7 : s.sensors.size() - 1;
  for (std::size_t m = 0; m < s.worlds.size(); ++m) {
    const auto& q = cond[m * s.sensors.size() + model];
    Series left{"left sign", {}, {}, "#000", true}, right{"right sign", {}, {}, "#c33", true};
    for (const auto& per_res : q.ends)
      for (const auto& e : per_res[0]) (e[2] < 0.5 ? left : right).x.push_back(e[0]), (e[2] < 0.5 ? left : right).y.push_back(e[1]);
    const std::string fig = m == 0 ? "Fig. 3.14" : (m == 1 ? "Fig. 3.15" : "Fig.");
    const std::string name = fmt::format("fig3_{}_endpoints_{}.svg", m == 0 ? 14 : 15 + static_cast<int>(m) - 1, s.labels[m]);
    SvgPlot p(fmt::format("{}: end positions in maze {} ({} sensors, {:g} % noise, {} runs)", fig, s.labels[m],
                          s.sensors[model], 100.0 * s.test_noise[0], s.reservoirs * s.runs),
              "x (d.u.)", "y (d.u.)");
    p.equal_aspect().add_segments(world_segments(mz.maps[m])).add(std::move(left)).add(std::move(right));
    p.save((out_dir / name).string(), 680, 420);
    result.figures.push_back({name, fmt::format("{}: final robot positions in maze {}, by sign side", fig, s.labels[m])});

    const std::string tname = fmt::format("fig3_12_trajectory_{}.svg", s.labels[m]);
    SvgPlot t(fmt::format("Fig. 3.12(a): maze {}, left sign: network run (solid) and a training example", s.labels[m]),
              "x (d.u.)", "y (d.u.)");
    t.equal_aspect().add_segments(world_segments(mz.maps[m]));
    t.add(path_series(q.example_test, 0, q.example_test.size(), 1, "network", "#000"));
    const auto& ex = q.examples.front();
    auto ser = path_series(ex, 0, ex.size(), 1, "training example", "#888");
    ser.points = true;
    t.add(std::move(ser));
    t.save((out_dir / tname).string(), 680, 420);
    result.figures.push_back({tname, fmt::format("Fig. 3.12(a): a test trajectory in maze {} beside a training run", s.labels[m])});
  }
}

nlohmann::json conditions_json(const TmazeSettings& s, const std::vector<Condition>& cond) {
  auto jc = nlohmann::json::array();
  for (const auto& q : cond) {
    nlohmann::json j = {{"maze", s.labels[q.maze]}, {"sensors", s.sensors[q.model]}, {"driver_steps", q.driver_steps}};
    auto jr = nlohmann::json::array();
    for (const auto& w : q.wins) {
      auto jn = nlohmann::json::array();
      for (std::size_t v = 0; v < s.test_noise.size(); ++v)
        jn.push_back({{"noise", s.test_noise[v]}, {"left_wins", w[v][0]}, {"right_wins", w[v][1]}});
      jr.push_back(jn);
    }
    j["reservoirs"] = jr;
    jc.push_back(j);
  }
  return jc;
}

}  // namespace

ExperimentResult TmazeExperiment::run(const RunContext& context) const {
  const Config& c = context.config;
  const TmazeSettings s = TmazeSettings::from(c, context.reservoirs);
  const Mazes mz = load_mazes(s);
  const std::vector<Condition> cond = run_conditions(s, mz, context);

  ExperimentResult result;
  add_success_rows(result, c, s, cond);
  add_driver_rows(result, c, s, cond);
  add_gap_rows(result, c, s, cond);
  add_sensor_claim(result, s, cond);
  add_maze_claim(result, s, cond);
  add_gap_claim(result, c, s, cond);
  add_noise_claim(result, s, cond);
  if (!context.out_dir.empty()) write_tmaze_figures(result, s, mz, cond, context.out_dir);
  result.details()["conditions"] = conditions_json(s, cond);
  result.details()["runs_per_side"] = s.runs / 2;
  return result;
}

std::shared_ptr<const Experiment> make_tmaze() { return std::make_shared<TmazeExperiment>(); }

}  // namespace rcnav::experiments::ch3
