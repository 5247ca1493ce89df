// ch7.sfa.E3 and ch7.noise.E3: RC-SFA-ICA place cells on rcnav's real e-puck stand-in in E3
// (thesis Sec. 7.4.3-7.4.4, Table 7.2 e-puck column, Table 7.3, Figs. 7.3, 7.9-7.12). The
// recording is chapter 4's (common/epuck_recording.hpp: the wall follower with random side
// switching tau, 200 ms steps, the 8 IR sensors scaled to [0, 1]); per random reservoir the
// pipeline of rc_sfa.hpp, the first 9/10 training SFA, ICA and the decoder and the last 1/10
// the test set. Positions and errors are in cm (E3 is 120 x 90 cm).
//
// ch7.sfa.E3 also scores the first protocol.cv_reservoirs reservoirs with every block of the
// recording as the test set (the states are harvested once per reservoir and reused by every
// block) and repeats that on protocol.recordings recordings (other seeds of the same
// controller), since which stretch of one recording is held out moves the error more than the
// reservoirs do (docs/ch7.md).
//
// ch7.noise.E3 trains with noise.train_std on the sensors and tests one trained model per run
// on noisy copies of the held-out block: Gaussian noise of std level (a fraction of the
// sensors' [0, 1] range) on all 8 sensors, a fresh draw per run and level. Each noisy block is
// run through the reservoir from x = 0 with the reservoir's warm-up rows before it (also noisy)
// left out of the score; all levels of one run are stepped together as one batch.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <fmt/ranges.h>

#include "ch7/rc_sfa.hpp"
#include "ch7/sfa_common.hpp"
#include "common/epuck_recording.hpp"
#include "common/figures.hpp"
#include "common/protocol.hpp"
#include "rcnav/engine/cross_validation.hpp"
#include "rcnav/engine/reservoir_spec.hpp"
#include "rcnav/engine/metrics.hpp"
#include "rcnav/experiments/registry.hpp"
#include "rcnav/experiments/svg_plot.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"

namespace rcnav::experiments::ch7 {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct Data {
  EpuckRun run;
  MatrixXd positions;  // T x 2, cm
  std::vector<double> headings;
};

Data record(const Config& cfg, std::uint64_t seed) {
  const auto steps = cfg.integer_in("data.steps", 1, 100'000'000);
  Data d{record_epuck_run(cfg, seed, steps), {}, {}};
  const auto& rec = d.run.recording;
  d.positions.resize(static_cast<Index>(rec.size()), 2);
  for (std::size_t t = 0; t < rec.size(); ++t) {
    const auto p = rec.pose_at(t);
    d.positions(static_cast<Index>(t), 0) = p.x;
    d.positions(static_cast<Index>(t), 1) = p.y;
    d.headings.push_back(p.heading);
  }
  return d;
}

// Seed of recording k: recording 0 is the experiment's main recording.
std::uint64_t recording_seed(const RunContext& c, int k) {
  return k == 0 ? data_seed(c, {kRecording}) : data_seed(c, {kRecording, static_cast<std::uint64_t>(k)});
}

MatrixXd with_noise(const MatrixXd& u, double std, std::uint64_t seed) {
  MatrixXd out = u;
  if (std <= 0.0) return out;
  Rng rng(seed);
  for (Index j = 0; j < out.cols(); ++j)
    for (Index i = 0; i < out.rows(); ++i) out(i, j) += std * rng.normal();
  return out;
}

// All `folds` blocks of one recording as the test set for one reservoir, the states harvested
// once. Returns the per-block outcomes (block 0 first; the last is the thesis's held-out tenth).
std::vector<RcSfaOutcome> all_blocks(const RcSfaSettings& s, const MatrixXd& inputs, const MatrixXd& positions,
                                     std::uint64_t seed, int folds) {
  const MatrixXd ux = rc_sfa_features(s, inputs, seed);
  std::vector<RcSfaOutcome> out;
  for (int k = 0; k < folds; ++k) {
    auto o = run_rc_sfa_on(s, ux, positions, seed, TestFold{k, folds});
    // Keep only what is scored: the figures use the held-out runs.
    o.sfa_test = o.ica_test = MatrixXd();
    out.push_back(std::move(o));
  }
  return out;
}

// Error pooled over all test rows of the blocks.
double pooled_error(const std::vector<RcSfaOutcome>& blocks) {
  double e = 0.0, n = 0.0;
  for (const auto& b : blocks) e += b.ica_error * static_cast<double>(b.decoded.rows()), n += static_cast<double>(b.decoded.rows());
  return n > 0.0 ? e / n : NAN;
}

// --- figures ---

// Fig. 7.3: E3 and the robot's trajectory (the first `steps` steps).
void trajectory_map_figure(const sims::MapSpec& map, const MatrixXd& positions, Index steps, const std::string& path) {
  SvgPlot plot(fmt::format("Fig. 7.3: E3 and the wall follower's trajectory (first {} steps)", steps), "x (cm)", "y (cm)");
  plot.add_segments(wall_segments(map)).equal_aspect();
  Series s{"trajectory", {}, {}, "#1f77b4", false};
  for (Index t = 0; t < std::min<Index>(steps, positions.rows()); ++t)
    s.x.push_back(positions(t, 0)), s.y.push_back(positions(t, 1));
  plot.add(std::move(s));
  plot.save(path);
}

int heading_bin(double h, int bins) {
  h = std::fmod(std::fmod(h, 2 * std::numbers::pi) + 2 * std::numbers::pi, 2 * std::numbers::pi);
  // Bin 0 is centred on heading 0 (right).
  const double shifted = std::fmod(h + std::numbers::pi / bins, 2 * std::numbers::pi);
  return std::min(bins - 1, static_cast<int>(shifted / (2 * std::numbers::pi) * bins));
}

// Fig. 7.10(a): for one unit and 4 heading bins (right, up, left, down, +-45 deg), the test
// positions occupied in that bin (cyan) and those where the unit exceeds 60 % of its test range
// (maroon).
void direction_map_figure(const MatrixXd& act, Index unit, const MatrixXd& truth, const std::vector<double>& heading,
                          const sims::MapSpec& map, const std::string& path) {
  const double lo = act.col(unit).minCoeff(), hi = act.col(unit).maxCoeff();
  const double thr = lo + 0.6 * (hi - lo);
  SvgPlot plot(fmt::format("Fig. 7.10(a): ICA unit {} by heading (panels shifted by 130 cm: right, up, left, down)", unit + 1),
               "x (cm), panel offset", "y (cm)");
  std::vector<Segment> walls;
  for (int b = 0; b < 4; ++b)
    for (auto w : wall_segments(map)) {
      w.x0 += 130.0 * b, w.x1 += 130.0 * b;
      walls.push_back(w);
    }
  plot.add_segments(walls).equal_aspect();
  Series occ{"occupied", {}, {}, "#17becf", true}, fire{"active", {}, {}, "#800000", true};
  const Index stride = std::max<Index>(1, truth.rows() / 4000);
  for (Index t = 0; t < truth.rows(); t += stride) {
    const int b = heading_bin(heading[static_cast<std::size_t>(t)], 4);
    occ.x.push_back(truth(t, 0) + 130.0 * b), occ.y.push_back(truth(t, 1));
    if (act(t, unit) > thr) fire.x.push_back(truth(t, 0) + 130.0 * b), fire.y.push_back(truth(t, 1));
  }
  plot.add(std::move(occ)).add(std::move(fire));
  plot.save(path, 1200, 320);
}

// Fig. 7.10(b): mean activation (rescaled to [0, 1] per unit) against heading, 16 bins, all units.
void direction_heatmap_figure(const MatrixXd& act, const std::vector<double>& heading, const std::string& path) {
  constexpr int bins = 16;
  const Index K = act.cols();
  std::vector<double> v(static_cast<std::size_t>(K * bins), NAN);
  for (Index k = 0; k < K; ++k) {
    std::vector<double> sum(bins, 0.0), n(bins, 0.0);
    for (Index t = 0; t < act.rows(); ++t) {
      const int b = heading_bin(heading[static_cast<std::size_t>(t)], bins);
      sum[static_cast<std::size_t>(b)] += act(t, k), n[static_cast<std::size_t>(b)] += 1.0;
    }
    double lo = 1e300, hi = -1e300;
    for (int b = 0; b < bins; ++b)
      if (n[static_cast<std::size_t>(b)] > 0) {
        sum[static_cast<std::size_t>(b)] /= n[static_cast<std::size_t>(b)];
        lo = std::min(lo, sum[static_cast<std::size_t>(b)]), hi = std::max(hi, sum[static_cast<std::size_t>(b)]);
      }
    for (int b = 0; b < bins; ++b)
      if (n[static_cast<std::size_t>(b)] > 0)
        v[static_cast<std::size_t>(k * bins + b)] = hi > lo ? (sum[static_cast<std::size_t>(b)] - lo) / (hi - lo) : 0.0;
  }
  SvgPlot plot("Fig. 7.10(b): mean ICA activation against heading (each unit rescaled to [0, 1])", "heading (deg)",
               "ICA unit (kurtosis order)");
  plot.heatmap(std::move(v), bins, static_cast<int>(K), -180.0 / bins, 360.0 - 180.0 / bins, 0.5,
               static_cast<double>(K) + 0.5);
  plot.save(path);
}

// Fig. 7.12 / 7.14 style: mean +- std against a swept value.
void sweep_figure(const std::string& title, const std::string& x_label, const std::vector<double>& x,
                  const std::vector<Statistic>& y, bool log_x, const std::string& path) {
  Series m{"mean", {}, {}, "#000000", false}, up{"mean + std", {}, {}, "#999999", false},
      dn{"mean - std", {}, {}, "#999999", false};
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double xi = log_x ? std::log10(x[i]) : x[i];
    const double sd = std::isfinite(y[i].std) ? y[i].std : 0.0;
    m.x.push_back(xi), m.y.push_back(y[i].mean);
    up.x.push_back(xi), up.y.push_back(y[i].mean + sd);
    dn.x.push_back(xi), dn.y.push_back(y[i].mean - sd);
  }
  SvgPlot plot(title, log_x ? "log10 " + x_label : x_label, "test position error (cm)");
  plot.add(std::move(m)).add(std::move(up)).add(std::move(dn));
  plot.save(path);
}

const std::string kWhy =
    "rcnav's E3 is a re-creation of Fig. 4.10 and its 'real e-puck' a simulated stand-in (docs/epuck.md); the "
    "decoder's grid and activation-to-probability rule are rcnav's";

// ---------------------------------------------------------------------------------------------

class SfaE3 final : public CatalogueExperiment {
 public:
  SfaE3() : CatalogueExperiment("ch7.sfa.E3") {}

  ExperimentResult run(const RunContext& c) const override {
    const Config& cfg = c.config;
    const int n = reservoir_count(c);
    const int recordings = static_cast<int>(cfg.integer_in("protocol.recordings", 1, 100));
    const int cv_n = static_cast<int>(std::min<std::int64_t>(cfg.integer_in("protocol.cv_reservoirs", 0, 1000), n));
    const int folds = static_cast<int>(cfg.integer_in("protocol.cv_folds", 2, 100));
    nlohmann::json timing = nlohmann::json::object();

    auto t0 = Clock::now();
    const Data d = record(cfg, recording_seed(c, 0));
    timing["record_s"] = seconds_since(t0);
    const RcSfaSettings s = settings_from_config(cfg, d.run.world.map());
    const auto& map = d.run.world.map();

    // The thesis's protocol: n reservoirs, the last tenth held out.
    t0 = Clock::now();
    std::vector<RcSfaOutcome> o(static_cast<std::size_t>(n));
    for_each_reservoir(n, c.progress, [&](int r) {
      o[static_cast<std::size_t>(r)] = run_rc_sfa(s, d.run.inputs, d.positions, reservoir_seed(c.seed, r));
    });
    timing["reservoirs_s"] = seconds_since(t0);

    ExperimentResult res;
    const Statistic ica_err = stat_over(o, [](const auto& x) { return x.ica_error; });
    auto row = make_row(id(), "test position error (ICA units, Bayesian decoding, last tenth)", "cm", ica_err, cfg,
                        "thesis.test_error");
    note_if_notable(row, kWhy);
    res.rows.push_back(row);

    // All blocks as the test set, on every recording (cv_n reservoirs each).
    t0 = Clock::now();
    std::vector<double> pooled_per_recording, held_per_recording, unvisited_per_recording;
    nlohmann::json blocks_json = nlohmann::json::array();
    if (cv_n > 0) {
      for (int k = 0; k < recordings; ++k) {
        const Data dk = k == 0 ? Data{} : record(cfg, recording_seed(c, k));
        const Data& dd = k == 0 ? d : dk;
        std::vector<std::vector<RcSfaOutcome>> per(static_cast<std::size_t>(cv_n));
        for_each_reservoir(cv_n, c.progress, [&](int r) {
          per[static_cast<std::size_t>(r)] = all_blocks(s, dd.run.inputs, dd.positions, reservoir_seed(c.seed, r), folds);
        });
        double pooled = 0.0, held = 0.0;
        std::vector<double> block_err(static_cast<std::size_t>(folds), 0.0), block_unv(static_cast<std::size_t>(folds), 0.0);
        for (const auto& blocks : per) {
          pooled += pooled_error(blocks) / cv_n;
          held += blocks.back().ica_error / cv_n;
          for (int b = 0; b < folds; ++b) {
            block_err[static_cast<std::size_t>(b)] += blocks[static_cast<std::size_t>(b)].ica_error / cv_n;
            block_unv[static_cast<std::size_t>(b)] = blocks[static_cast<std::size_t>(b)].test_unvisited;
          }
        }
        double unv = 0.0;
        for (double u : block_unv) unv += u / folds;
        pooled_per_recording.push_back(pooled);
        held_per_recording.push_back(held);
        unvisited_per_recording.push_back(unv);
        blocks_json.push_back({{"recording", k}, {"block_errors", block_err}, {"block_unvisited", block_unv}});
      }
      auto cv_row = make_row(id(),
                             fmt::format("test position error over all {} blocks and {} recordings (cross-validated, "
                                         "ICA units, first {} reservoir(s))",
                                         folds, recordings, cv_n),
                             "cm", make_statistic(pooled_per_recording), cfg, "thesis.test_error");
      note_if_notable(cv_row, kWhy);
      res.rows.push_back(cv_row);
      res.rows.push_back(make_row(id(), fmt::format("held-out last tenth over {} recordings", recordings), "cm",
                                  make_statistic(held_per_recording), cfg, "thesis.test_error"));
      res.rows.push_back(make_row(id(), "share of test rows in cells no training row visited (all blocks, recordings)",
                                  "%", make_statistic([&] {
                                    std::vector<double> v;
                                    for (double u : unvisited_per_recording) v.push_back(100.0 * u);
                                    return v;
                                  }()),
                                  cfg, ""));
    }
    timing["cross_validation_s"] = seconds_since(t0);

    const auto [ica_sel, sfa_sel] = add_sfa_and_selectivity_rows(res, id(), o, cfg, "cm");
    res.rows.push_back(make_row(id(), "test rows in cells no training row visited (held-out tenth)", "%",
                                make_statistic(std::vector<double>{100.0 * o.front().test_unvisited}), cfg, ""));

    res.claims.push_back({"ICA units are more place-selective than SFA units (E3)", ica_sel.mean < sfa_sel.mean,
                          fmt::format("median selectivity ICA {:.3f} vs SFA {:.3f} (smaller = more selective; {} reservoirs)",
                                      ica_sel.mean, sfa_sel.mean, ica_sel.n)});
    const double quarter = 0.25 * std::hypot(map.width, map.height);
    res.claims.push_back({"the ICA place cells localise the e-puck (E3)", ica_err.mean < quarter,
                          fmt::format("mean test error {:.1f} cm vs {:.1f} cm = a quarter of the arena's diagonal",
                                      ica_err.mean, quarter)});
    // Fig. 7.9(a): the slowest SFA unit is high in room 1 and falls towards room 3.
    const RcSfaOutcome& o0 = o.front();
    const Index first = o0.test_first_row, rows = o0.decoded.rows();
    const MatrixXd truth = d.positions.middleRows(first, rows);
    {
      const auto& room = d.run.recording.room();
      std::vector<double> sum(8, 0.0), cnt(8, 0.0);
      for (Index t = 0; t < rows; ++t) {
        const int r = room[static_cast<std::size_t>(first + t)];
        if (r >= 1 && r <= 3) sum[static_cast<std::size_t>(r)] += o0.sfa_test(t, 0), cnt[static_cast<std::size_t>(r)] += 1;
      }
      if (cnt[1] > 0 && cnt[3] > 0) {
        const double m1 = sum[1] / cnt[1], m3 = sum[3] / cnt[3];
        const double m2 = cnt[2] > 0 ? sum[2] / cnt[2] : NAN;
        // SFA's sign is arbitrary: the claim is that the slowest unit orders the rooms 1, 2, 3.
        const bool monotone = std::isfinite(m2) && ((m1 > m2 && m2 > m3) || (m1 < m2 && m2 < m3));
        res.claims.push_back({"the slowest SFA unit changes monotonically from room 1 to room 3 (Fig. 7.9(a), sign free)",
                              monotone,
                              fmt::format("mean SFA 1 on the test data in rooms 1 / 2 / 3: {:.2f} / {:.2f} / {:.2f} "
                                          "(reservoir 1)",
                                          m1, m2, m3)});
      }
    }

    // Figures (reservoir 0, held-out tenth).
    auto fig = [&](const std::string& file, const std::string& caption) { res.figures.push_back({file, caption}); };
    const std::vector<double> test_heading(d.headings.begin() + first, d.headings.begin() + first + rows);
    trajectory_map_figure(map, d.positions, 20000, (c.out_dir / "fig7_3_e3_trajectory.svg").string());
    fig("fig7_3_e3_trajectory.svg", "Fig. 7.3: E3 and the trajectory of the wall follower");
    unit_field_figures({"Fig. 7.9(a)", "SFA", "fig7_9a_sfa", "", "against position"}, {0, 2, 79, 127}, o0.sfa_test,
                       truth, s.grid, o0.grid_x, o0.grid_y, map, c.out_dir.string(), res.figures);
    unit_field_figures({"Fig. 7.9(b)", "ICA", "fig7_9b_ica", "; kurtosis order", "(place field)"}, {0, 1, 2, 3},
                       o0.ica_test, truth, s.grid, o0.grid_x, o0.grid_y, map, c.out_dir.string(), res.figures);
    const Index unit5 = std::min<Index>(4, o0.ica_test.cols() - 1);
    direction_map_figure(o0.ica_test, unit5, truth, test_heading, map, (c.out_dir / "fig7_10a_direction_map.svg").string());
    fig("fig7_10a_direction_map.svg", fmt::format("Fig. 7.10(a): ICA unit {} by heading", unit5 + 1));
    direction_heatmap_figure(o0.ica_test, test_heading, (c.out_dir / "fig7_10b_direction.svg").string());
    fig("fig7_10b_direction.svg", "Fig. 7.10(b): mean ICA activation against heading, all units");
    const Index shown = std::min<Index>(3000, rows);
    trajectory_figures("Fig. 7.11", o0.decoded.topRows(shown), truth.topRows(shown), first, map, "",
                       (c.out_dir / "fig7_11a_coordinates.svg").string(), "cm");
    fig("fig7_11a_coordinates.svg", "Fig. 7.11(a): x(t), y(t) true and decoded over 3,000 test steps, and the error");

    std::vector<double> iters;
    int converged = 0;
    std::vector<double> per_reservoir;
    double sfa_s = 0.0, ica_s = 0.0, decode_s = 0.0;
    for (const auto& x : o) {
      iters.push_back(x.ica_iterations), converged += x.ica_converged ? 1 : 0, per_reservoir.push_back(x.ica_error);
      sfa_s += x.seconds_sfa, ica_s += x.seconds_ica, decode_s += x.seconds_decode;
    }
    // Summed over the held-out runs (they run 2 at a time on 2 threads); the rest of
    // reservoirs_s is the harvest.
    timing["held_out_sfa_s_sum"] = sfa_s;
    timing["held_out_ica_s_sum"] = ica_s;
    timing["held_out_decode_s_sum"] = decode_s;
    res.details() = {{"steps", d.positions.rows()},
                   {"decoder_cells", o0.grid_x * o0.grid_y},
                   {"decoder_train_rows", o0.train_rows},
                   {"test_rows", rows},
                   {"error_first_3000_test_steps_reservoir1",
                    engine::mean_euclidean_error(o0.decoded.topRows(shown), truth.topRows(shown))},
                   {"ica_iterations", iters},
                   {"ica_converged_runs", converged},
                   {"ica_error_per_reservoir", per_reservoir},
                   {"recording", d.run.stats},
                   {"cv_per_recording_pooled", pooled_per_recording},
                   {"cv_per_recording_held_out", held_per_recording},
                   {"cv_blocks", blocks_json},
                   {"seconds", timing}};
    return res;
  }
};

// ---------------------------------------------------------------------------------------------

class NoiseE3 final : public CatalogueExperiment {
 public:
  NoiseE3() : CatalogueExperiment("ch7.noise.E3") {}

  ExperimentResult run(const RunContext& c) const override {
    const Config& cfg = c.config;
    const int n = reservoir_count(c);
    const double train_std = cfg.number_in("noise.train_std", 0.0, 10.0);
    std::vector<double> levels = cfg.numbers("noise.levels");
    if (levels.size() < 2) throw InvalidArgument("noise.levels: needs at least 2 levels");
    for (double l : levels)
      if (!(l > 0.0 && l <= 10.0)) throw InvalidArgument(fmt::format("noise.levels: {} is not in (0, 10]", l));
    if (!std::is_sorted(levels.begin(), levels.end()))
      throw InvalidArgument("noise.levels: the levels must be ascending");
    const double low_up_to = cfg.number_in("claims.low_up_to", 0.0, 10.0);
    const double low_share = cfg.number_in("claims.low_share", 0.0, 1.0);
    const double rise_from = cfg.number_in("claims.rise_from", 0.0, 10.0);
    const double rise_ratio = cfg.number_in("claims.rise_ratio", 0.0, 1e6);
    nlohmann::json timing = nlohmann::json::object();

    auto t0 = Clock::now();
    const Data d = record(cfg, recording_seed(c, 0));
    timing["record_s"] = seconds_since(t0);
    const RcSfaSettings s = settings_from_config(cfg, d.run.world.map());
    if (s.reservoir.downsample != 1)
      throw InvalidArgument(fmt::format("reservoir.downsample: {} (ch7.noise.E3 scores the noisy test block at d_t = 1)",
                                        s.reservoir.downsample));
    const Index warm = s.reservoir.warmup;
    const MatrixXd train_inputs = with_noise(d.run.inputs, train_std, data_seed(c, {kSensorNoise}));

    t0 = Clock::now();
    const std::size_t L = levels.size();
    std::vector<double> clean(static_cast<std::size_t>(n));
    std::vector<std::vector<double>> err(L, std::vector<double>(static_cast<std::size_t>(n)));
    for_each_reservoir(n, c.progress, [&](int r) {
      const auto seed = reservoir_seed(c.seed, r);
      std::optional<RcSfaModels> models;
      const RcSfaOutcome o = run_rc_sfa_on(s, rc_sfa_features(s, train_inputs, seed), d.positions, seed, {}, &models);
      clean[static_cast<std::size_t>(r)] = o.ica_error;
      // The test block with warm-up rows before it, a noisy copy per level, stepped as one batch.
      const Index begin = std::max<Index>(0, o.test_first_row - warm), T = d.positions.rows();
      const Index skip = o.test_first_row - begin;
      std::vector<MatrixXd> noisy;
      for (std::size_t l = 0; l < L; ++l)
        noisy.push_back(with_noise(d.run.inputs.middleRows(begin, T - begin), levels[l],
                                   data_seed(c, {kSensorNoise, static_cast<std::uint64_t>(r) + 1, l})));
      const auto feats = rc_sfa_features(s, noisy, seed);
      const MatrixXd truth = d.positions.middleRows(o.test_first_row, T - o.test_first_row);
      for (std::size_t l = 0; l < L; ++l) {
        const MatrixXd y = models->ica.transform(models->sfa.transform(feats[l].bottomRows(feats[l].rows() - skip)));
        err[l][static_cast<std::size_t>(r)] = engine::mean_euclidean_error(models->decoder.decode(y), truth);
      }
    });
    timing["runs_s"] = seconds_since(t0);

    ExperimentResult res;
    res.rows.push_back(make_row(id(), fmt::format("test position error, noise-free test (trained with {} % noise)",
                                                  100.0 * train_std),
                                "cm", make_statistic(clean), cfg, ""));
    std::vector<Statistic> stats;
    for (std::size_t l = 0; l < L; ++l) {
      stats.push_back(make_statistic(err[l]));
      res.rows.push_back(make_row(id(), fmt::format("test position error at {:g} % sensor noise", 100.0 * levels[l]), "cm",
                                  stats.back(), cfg, ""));
    }
    // "Stays very low up to about 15 %": every level <= low_up_to stays within low_share of the
    // way from the lowest level's error to the highest level's.
    const double e_first = stats.front().mean, e_last = stats.back().mean;
    double worst_low = e_first, at_low = e_first, at_rise_start = e_first;
    for (std::size_t l = 0; l < L; ++l) {
      if (levels[l] <= low_up_to + 1e-12) worst_low = std::max(worst_low, stats[l].mean), at_low = stats[l].mean;
      if (levels[l] < rise_from - 1e-12) at_rise_start = stats[l].mean;
    }
    const double span = e_last - e_first;
    res.claims.push_back({fmt::format("the error stays low up to {:g} % test noise", 100.0 * low_up_to),
                          span > 0.0 && worst_low - e_first <= low_share * span,
                          fmt::format("worst error up to {:g} %: {:.1f} cm; at {:g} %: {:.1f} cm; at {:g} %: {:.1f} cm "
                                      "(rule: within {:g} of the way from the first to the last level)",
                                      100.0 * low_up_to, worst_low, 100.0 * levels.front(), e_first,
                                      100.0 * levels.back(), e_last, low_share)});
    // "From 20 % on it rises sharply": the rise from the last level below rise_from to the last
    // level is at least rise_ratio times the rise over the low levels.
    const double low_rise = std::max(0.0, at_low - e_first), high_rise = e_last - at_rise_start;
    res.claims.push_back({fmt::format("the error rises sharply from {:g} % test noise", 100.0 * rise_from),
                          high_rise > 0.0 && high_rise >= rise_ratio * low_rise,
                          fmt::format("rise from below {:g} % to {:g} %: {:.1f} cm; rise from {:g} % to {:g} %: {:.1f} cm "
                                      "(rule: at least {:g} x)",
                                      100.0 * rise_from, 100.0 * levels.back(), high_rise, 100.0 * levels.front(),
                                      100.0 * low_up_to, low_rise, rise_ratio)});
    std::vector<double> pct;
    for (double l : levels) pct.push_back(100.0 * l);
    sweep_figure("Fig. 7.12: test position error against test sensor noise", "noise std (% of the sensor range)", pct,
                 stats, false, (c.out_dir / "fig7_12_noise.svg").string());
    res.figures.push_back({"fig7_12_noise.svg", "Fig. 7.12: error (mean and std) against test noise"});
    res.details() = {{"levels", levels}, {"train_std", train_std}, {"error_per_level_and_run", err},
                   {"noise_free_test_error_per_run", clean}, {"seconds", timing}, {"recording", d.run.stats}};
    return res;
  }
};

// ---------------------------------------------------------------------------------------------
// ch7.leak.E3 (one ReservoirSpec field swept) and ch7.grid-scaling-sr.E3 (two fields): every
// cell runs protocol.reservoirs random reservoirs; run r uses the same reservoir seed in every cell, so
// the cells differ only in the swept fields (common random numbers).

struct Axis {
  std::string field;
  std::vector<double> values;
};

Axis axis_from_config(const Config& cfg, const std::string& key) {
  Axis a{cfg.string("sweep." + key), cfg.numbers("sweep." + key + "_values")};
  if (a.values.empty()) throw InvalidArgument("sweep." + key + "_values: needs at least one value");
  engine::ReservoirSpec probe;
  engine::set_field(probe, a.field, fmt::format("{}", a.values.front()));  // names an unknown field
  return a;
}

class SweepE3 final : public CatalogueExperiment {
 public:
  SweepE3(std::string id, bool two_d) : CatalogueExperiment(std::move(id)), two_d_(two_d) {}

  ExperimentResult run(const RunContext& c) const override {
    const Config& cfg = c.config;
    const int runs = reservoir_count(c);  // runs per cell
    const Axis x = axis_from_config(cfg, "x");
    const Axis y = two_d_ ? axis_from_config(cfg, "y") : Axis{"", {0.0}};
    nlohmann::json timing = nlohmann::json::object();
    auto t0 = Clock::now();
    const Data d = record(cfg, recording_seed(c, 0));
    timing["record_s"] = seconds_since(t0);
    const RcSfaSettings base = settings_from_config(cfg, d.run.world.map());
    const std::size_t nx = x.values.size(), ny = y.values.size(), cells = nx * ny;
    std::vector<RcSfaSettings> cell(cells, base);
    for (std::size_t iy = 0; iy < ny; ++iy)
      for (std::size_t ix = 0; ix < nx; ++ix) {
        auto& sp = cell[iy * nx + ix].reservoir;
        engine::set_field(sp, x.field, fmt::format("{}", x.values[ix]));
        if (two_d_) engine::set_field(sp, y.field, fmt::format("{}", y.values[iy]));
        sp.validate();
      }
    t0 = Clock::now();
    std::vector<double> err(cells * static_cast<std::size_t>(runs));
    for_each_reservoir(static_cast<int>(err.size()), c.progress, [&](int task) {
      const auto k = static_cast<std::size_t>(task) / static_cast<std::size_t>(runs);
      const int r = task % runs;
      err[static_cast<std::size_t>(task)] = run_rc_sfa(cell[k], d.run.inputs, d.positions, reservoir_seed(c.seed, r)).ica_error;
    });
    timing["cells_s"] = seconds_since(t0);
    std::vector<Statistic> stats;
    for (std::size_t k = 0; k < cells; ++k)
      stats.push_back(make_statistic(std::vector<double>(err.begin() + static_cast<long>(k) * runs,
                                                         err.begin() + static_cast<long>(k + 1) * runs)));
    std::size_t best = 0;
    for (std::size_t k = 1; k < cells; ++k)
      if (stats[k].mean < stats[best].mean) best = k;

    ExperimentResult res;
    auto label = [&](std::size_t k) {
      return two_d_ ? fmt::format("{} = {:g}, {} = {:g}", x.field, x.values[k % nx], y.field, y.values[k / nx])
                    : fmt::format("{} = {:g}", x.field, x.values[k]);
    };
    for (std::size_t k = 0; k < cells; ++k)
      res.rows.push_back(make_row(id(), "test position error at " + label(k), "cm", stats[k], cfg, ""));
    res.rows.push_back(make_row(id(), "best cell's " + x.field, "", make_statistic(std::vector<double>{x.values[best % nx]}),
                                cfg, "thesis.best_x"));
    if (two_d_)
      res.rows.push_back(make_row(id(), "best cell's " + y.field, "",
                                  make_statistic(std::vector<double>{y.values[best / nx]}), cfg, "thesis.best_y"));
    const double bx = x.values[best % nx];
    const double lo = cfg.number("claims.best_x_min"), hi = cfg.number("claims.best_x_max");
    res.claims.push_back({fmt::format("the best {} lies in [{:g}, {:g}] (thesis optimum {:g})", x.field, lo, hi,
                                      cfg.number("thesis.best_x")),
                          bx >= lo && bx <= hi,
                          fmt::format("best cell {}: {:.1f} cm ({} runs per cell)", label(best), stats[best].mean, runs)});
    if (!two_d_) {
      // "Short-term memory matters": the best leak beats no leak (the largest value, 1) by at
      // least claims.margin of the latter's error.
      const auto& last = stats.back();
      const double margin = cfg.number_in("claims.margin", 0.0, 1.0);
      res.claims.push_back({fmt::format("a leaky reservoir beats {} = {:g} by at least {:g} %", x.field, x.values.back(),
                                        100.0 * margin),
                            best != nx - 1 && stats[best].mean < (1.0 - margin) * last.mean,
                            fmt::format("{:.2f} cm at {} vs {:.2f} cm at {} = {:g}", stats[best].mean, label(best),
                                        last.mean, x.field, x.values.back())});
      std::vector<double> xs = x.values;
      sweep_figure(fmt::format("Fig. 7.14: test position error against {}", x.field), x.field, xs, stats, true,
                   (c.out_dir / "fig7_14_leak.svg").string());
      res.figures.push_back({"fig7_14_leak.svg", "Fig. 7.14: error (mean and std) against the leak rate"});
    } else {
      // rho <= threshold better on average; higher input scaling better.
      const double rho_split = cfg.number("claims.y_split");
      double below = 0, nb = 0, above = 0, na = 0;
      for (std::size_t k = 0; k < cells; ++k)
        (y.values[k / nx] <= rho_split ? (below += stats[k].mean, nb += 1) : (above += stats[k].mean, na += 1));
      const double margin = cfg.number_in("claims.margin", 0.0, 1.0);
      res.claims.push_back({fmt::format("{} <= {:g} is better on average (by at least {:g} %)", y.field, rho_split,
                                        100.0 * margin),
                            nb > 0 && na > 0 && below / nb < (1.0 - margin) * (above / na),
                            fmt::format("mean error {:.1f} cm over the {} cells with {} <= {:g}, {:.1f} cm over the {} above",
                                        nb > 0 ? below / nb : NAN, nb, y.field, rho_split, na > 0 ? above / na : NAN, na)});
      auto column_mean = [&](std::size_t ix) {
        double m = 0;
        for (std::size_t iy = 0; iy < ny; ++iy) m += stats[iy * nx + ix].mean / static_cast<double>(ny);
        return m;
      };
      res.claims.push_back({fmt::format("a higher {} is better", x.field), column_mean(nx - 1) < column_mean(0),
                            fmt::format("mean error over {}: {:.1f} cm at {} = {:g}, {:.1f} cm at {:g}", y.field,
                                        column_mean(0), x.field, x.values.front(), column_mean(nx - 1), x.values.back())});
      const double ylo = cfg.number("claims.best_y_min"), yhi = cfg.number("claims.best_y_max");
      const double by = y.values[best / nx];
      res.claims.push_back({fmt::format("the best {} lies in [{:g}, {:g}] (thesis optimum {:g})", y.field, ylo, yhi,
                                        cfg.number("thesis.best_y")),
                            by >= ylo && by <= yhi, fmt::format("best cell {}: {:.1f} cm", label(best), stats[best].mean)});
      std::vector<double> heat;
      for (const auto& st : stats) heat.push_back(st.mean);
      SvgPlot plot(fmt::format("Fig. 7.13: test position error (cm) over {} x {} (dark = low)", x.field, y.field),
                   x.field + " (cell index)", y.field + " (cell index)");
      plot.heatmap(heat, static_cast<int>(nx), static_cast<int>(ny), -0.5, static_cast<double>(nx) - 0.5, -0.5,
                   static_cast<double>(ny) - 0.5);
      plot.save((c.out_dir / "fig7_13_grid.svg").string());
      res.figures.push_back({"fig7_13_grid.svg", fmt::format("Fig. 7.13: error over the grid; columns {} = {}, rows {} = {}",
                                                             x.field, fmt::join(x.values, ", "), y.field,
                                                             fmt::join(y.values, ", "))});
    }
    res.details() = {{"x", x.field}, {"x_values", x.values}, {"runs_per_cell", runs}, {"errors_cell_major", err},
                   {"seconds", timing}, {"recording", d.run.stats}};
    if (two_d_) res.details()["y"] = y.field, res.details()["y_values"] = y.values;
    return res;
  }

 private:
  bool two_d_;
};

// ---------------------------------------------------------------------------------------------
// ch7.tau.E3: the wall follower's switching probability tau (Sec. 7.4.3: "the more random the
// movement, the more difficult the place cell learning"; the thesis gives no numbers). One
// recording per tau, all from the same recording seed, so they differ only in tau; the same
// reservoir seeds for every tau.

class TauE3 final : public CatalogueExperiment {
 public:
  TauE3() : CatalogueExperiment("ch7.tau.E3") {}

  ExperimentResult run(const RunContext& c) const override {
    const Config& cfg = c.config;
    const int n = reservoir_count(c);
    const std::vector<double> taus = cfg.numbers("sweep.taus");
    if (taus.size() < 2) throw InvalidArgument("sweep.taus: needs at least 2 values");
    for (std::size_t i = 0; i < taus.size(); ++i)
      if (!(taus[i] >= 0.0 && taus[i] <= 1.0) || (i > 0 && !(taus[i] > taus[i - 1])))
        throw InvalidArgument(fmt::format("sweep.taus: {} (ascending values in [0, 1])", taus[i]));
    nlohmann::json timing = nlohmann::json::object(), switches = nlohmann::json::array();
    ExperimentResult res;
    std::vector<Statistic> stats;
    auto t0 = Clock::now();
    for (double tau : taus) {
      Config ct = cfg;
      ct.set("controller.tau", fmt::format("{}", tau));
      const Data d = record(ct, recording_seed(c, 0));
      const RcSfaSettings s = settings_from_config(ct, d.run.world.map());
      std::vector<double> err(static_cast<std::size_t>(n));
      for_each_reservoir(n, c.progress, [&](int r) {
        err[static_cast<std::size_t>(r)] = run_rc_sfa(s, d.run.inputs, d.positions, reservoir_seed(c.seed, r)).ica_error;
      });
      stats.push_back(make_statistic(err));
      res.rows.push_back(make_row(id(), fmt::format("test position error at tau = {:g}", tau), "cm", stats.back(), cfg, ""));
      switches.push_back(d.run.stats);
    }
    timing["total_s"] = seconds_since(t0);
    bool increasing = true;
    std::string evidence;
    for (std::size_t i = 0; i < taus.size(); ++i) {
      if (i > 0 && !(stats[i].mean > stats[i - 1].mean)) increasing = false;
      evidence += fmt::format("{}tau {:g}: {:.1f} cm", i == 0 ? "" : "; ", taus[i], stats[i].mean);
    }
    res.claims.push_back({"the more random the movement (higher tau), the larger the place-cell error", increasing,
                          evidence + fmt::format(" ({} reservoirs each; rule: strictly increasing)", n)});
    res.details() = {{"taus", taus}, {"recordings", switches}, {"seconds", timing}};
    return res;
  }
};

}  // namespace

std::shared_ptr<const Experiment> make_sfa_e3() { return std::make_shared<SfaE3>(); }
std::shared_ptr<const Experiment> make_noise_e3() { return std::make_shared<NoiseE3>(); }
std::shared_ptr<const Experiment> make_grid_scaling_sr_e3() {
  return std::make_shared<SweepE3>("ch7.grid-scaling-sr.E3", true);
}
std::shared_ptr<const Experiment> make_tau_e3() { return std::make_shared<TauE3>(); }
std::shared_ptr<const Experiment> make_leak_e3() { return std::make_shared<SweepE3>("ch7.leak.E3", false); }

}  // namespace rcnav::experiments::ch7
