// ch7.sfa.S6 and ch7.sfa.S6dyn: unsupervised localisation by RC-SFA-ICA in the SINAR maze S6
// (Sec. 7.4.1-7.4.2, Table 7.2 SINAR column, Table 7.3, Figs. 7.4-7.8). One recorded controller
// run per experiment (the thesis keeps the dataset and draws new random reservoirs); per
// reservoir the pipeline of rc_sfa.hpp; the position error of the Bayesian decoder on the last
// sixth of the data. ch7.sfa.S6dyn (S6 with 11 moving obstacles) also runs the static S6 with
// the same reservoirs and data length, to check the thesis's "the dynamic S6 is harder".
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/protocol.hpp"
#include "common/figures.hpp"
#include "common/sinar_recording.hpp"
#include "rcnav/experiments/registry.hpp"
#include "ch7/rc_sfa.hpp"
#include "ch7/sfa_claims.hpp"
#include "ch7/sfa_common.hpp"
#include "rcnav/experiments/configs.hpp"
#include "rcnav/experiments/svg_plot.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"

namespace rcnav::experiments::ch7 {
namespace {

struct Data {
  sims::Recording rec;
  MatrixXd inputs, positions;
};

Data record(const Config& cfg, const std::shared_ptr<const sims::WorldGeometry>& geometry, std::uint64_t seed,
            std::int64_t steps) {
  Data d{record_run(cfg, geometry, seed, steps), {}, {}};
  // Distance sensors only (Sec. 7.3.1: no actuators, no odometry).
  d.inputs = sensor_inputs(d.rec, false, robot_from_config(cfg).max_turn_deg);
  d.positions.resize(static_cast<Index>(d.rec.size()), 2);
  for (std::size_t t = 0; t < d.rec.size(); ++t) {
    const auto p = d.rec.pose_at(t);
    d.positions(static_cast<Index>(t), 0) = p.x;
    d.positions(static_cast<Index>(t), 1) = p.y;
  }
  return d;
}

std::vector<RcSfaOutcome> run_reservoirs(const RcSfaSettings& s, const Data& d, const RunContext& c, int n,
                                         std::uint64_t purpose) {
  std::vector<RcSfaOutcome> out(static_cast<std::size_t>(n));
  for_each_reservoir(n, c.progress, [&](int r) {
    out[static_cast<std::size_t>(r)] = run_rc_sfa(s, d.inputs, d.positions, reservoir_seed(c.seed, r, purpose));
  });
  return out;
}

// The held-out block is one sixth of one recording, and which part of the maze it covers moves
// the error more than the reservoirs do (docs/ch7.md: 29-62 d.u. over recording seeds in S6).
// The first `cv_n` reservoirs are therefore also scored with every other block as the test set;
// the last block is the held-out run already in `held`.
struct CrossValidated {
  std::vector<double> pooled;        // per reservoir: mean ICA error over the test rows of all blocks
  std::vector<double> block_errors;  // per block: mean ICA error over the cv_n reservoirs
  std::vector<double> block_unvisited;  // per block: share of its test rows in cells unvisited in training
};

CrossValidated cross_validated_errors(const RcSfaSettings& s, const Data& d, const RunContext& c, int cv_n, int folds,
                                      const std::vector<RcSfaOutcome>& held) {
  const auto at = [folds](int r, int k) { return static_cast<std::size_t>(r * folds + k); };
  std::vector<double> err(static_cast<std::size_t>(cv_n * folds)), rows(err.size());
  CrossValidated cv;
  cv.block_unvisited.resize(static_cast<std::size_t>(folds));  // positions only: the same for every reservoir
  cv.block_unvisited.back() = held.front().test_unvisited;
  for (int r = 0; r < cv_n; ++r) {
    err[at(r, folds - 1)] = held[static_cast<std::size_t>(r)].ica_error;
    rows[at(r, folds - 1)] = static_cast<double>(held[static_cast<std::size_t>(r)].decoded.rows());
  }
  const int per = folds - 1;
  for_each_reservoir(cv_n * per, c.progress, [&](int task) {
    const int r = task / per, k = task % per;
    const auto o = run_rc_sfa(s, d.inputs, d.positions, reservoir_seed(c.seed, r, 0), TestFold{k, folds});
    err[at(r, k)] = o.ica_error;
    rows[at(r, k)] = static_cast<double>(o.decoded.rows());
    if (r == 0) cv.block_unvisited[static_cast<std::size_t>(k)] = o.test_unvisited;
  });
  for (int r = 0; r < cv_n; ++r) {
    double e = 0.0, n = 0.0;
    for (int k = 0; k < folds; ++k) e += err[at(r, k)] * rows[at(r, k)], n += rows[at(r, k)];
    cv.pooled.push_back(e / n);
  }
  for (int k = 0; k < folds; ++k) {
    double e = 0.0;
    for (int r = 0; r < cv_n; ++r) e += err[at(r, k)];
    cv.block_errors.push_back(e / cv_n);
  }
  return cv;
}

// --- figures (reservoir 0) ---

// Fig. 7.4(a): three SFA units over the test steps.
void sfa_time_figure(const RcSfaOutcome& o, Index first_step, const std::string& path) {
  SvgPlot plot("Fig. 7.4(a): SFA units 1, 12 and 24 on the test data", "time step", "output");
  const Index stride = std::max<Index>(1, o.sfa_test.rows() / 2000);
  for (Index unit : {Index{0}, Index{11}, Index{23}}) {
    if (unit >= o.sfa_test.cols()) continue;
    Series s{fmt::format("SFA {}", unit + 1), {}, {}, "", false};
    for (Index t = 0; t < o.sfa_test.rows(); t += stride)
      s.x.push_back(static_cast<double>(first_step + t)), s.y.push_back(o.sfa_test(t, unit));
    plot.add(std::move(s));
  }
  plot.save(path, 900, 420);
}

// Fig. 7.5(b): the ICA units ordered by the location label nearest to their place-field peak;
// per test step the most active unit's rank, beside the true location's rank in that order.
void ordered_map_figure(const RcSfaOutcome& o, const sims::MapSpec& map, const std::vector<int>& true_locations,
                        Index first_step, const engine::PlaceGridOptions& g, const std::string& path) {
  if (map.locations.empty()) return;
  const double dx = (g.x_max - g.x_min) / static_cast<double>(o.grid_x);
  const double dy = (g.y_max - g.y_min) / static_cast<double>(o.grid_y);
  std::vector<int> sorted_labels;
  for (const auto& l : map.locations) sorted_labels.push_back(l.label);
  std::sort(sorted_labels.begin(), sorted_labels.end());
  auto rank_of = [&](int label) {
    return static_cast<double>(std::lower_bound(sorted_labels.begin(), sorted_labels.end(), label) - sorted_labels.begin());
  };
  std::vector<double> unit_rank(static_cast<std::size_t>(o.ica_fields.cols()));
  for (Index k = 0; k < o.ica_fields.cols(); ++k) {
    Index peak = 0;
    o.ica_fields.col(k).maxCoeff(&peak);
    const double px = g.x_min + (static_cast<double>(peak % o.grid_x) + 0.5) * dx;
    const double py = g.y_min + (static_cast<double>(peak / o.grid_x) + 0.5) * dy;
    int best = map.locations.front().label;
    double best_d = 1e300;
    for (const auto& l : map.locations) {
      const double d = std::hypot(l.at.x - px, l.at.y - py);
      if (d < best_d) best_d = d, best = l.label;
    }
    unit_rank[static_cast<std::size_t>(k)] = rank_of(best);
  }
  Series truth{"true location (rank)", {}, {}, "#999999", false};
  Series active{"location of the most active ICA unit's peak", {}, {}, "#000000", true};
  const Index stride = std::max<Index>(1, o.ica_test.rows() / 1500);
  for (Index t = 0; t < o.ica_test.rows(); t += stride) {
    const auto step = static_cast<std::size_t>(first_step + t);
    if (step < true_locations.size() && true_locations[step] != 0) {
      truth.x.push_back(static_cast<double>(step));
      truth.y.push_back(rank_of(true_locations[step]));
    }
    Index k = 0;
    o.ica_test.row(t).maxCoeff(&k);
    active.x.push_back(static_cast<double>(step));
    active.y.push_back(unit_rank[static_cast<std::size_t>(k)]);
  }
  SvgPlot plot("Fig. 7.5(b): spatially ordered ICA activation vs the true location", "time step",
               "location (rank of the label)");
  plot.add(std::move(truth)).add(std::move(active));
  plot.save(path, 900, 420);
}

// Fig. 7.6: mean activation of the first ICA units against the robot's heading (12 bins).
void direction_figure(const RcSfaOutcome& o, const sims::Recording& rec, Index first_step, const std::string& path) {
  constexpr int bins = 12;
  SvgPlot plot("Fig. 7.6: ICA units' mean activation vs heading (test data)", "heading (deg)", "mean activation");
  for (Index unit = 0; unit < std::min<Index>(4, o.ica_test.cols()); ++unit) {
    std::vector<double> sum(bins, 0.0), count(bins, 0.0);
    for (Index t = 0; t < o.ica_test.rows(); ++t) {
      double h = rec.pose_at(static_cast<std::size_t>(first_step + t)).heading;
      h = std::fmod(std::fmod(h, 2 * std::numbers::pi) + 2 * std::numbers::pi, 2 * std::numbers::pi);
      const int b = std::min(bins - 1, static_cast<int>(h / (2 * std::numbers::pi) * bins));
      sum[static_cast<std::size_t>(b)] += o.ica_test(t, unit), count[static_cast<std::size_t>(b)] += 1;
    }
    Series s{fmt::format("ICA {}", unit + 1), {}, {}, "", false};
    for (int b = 0; b < bins; ++b)
      if (count[static_cast<std::size_t>(b)] > 0)
        s.x.push_back((b + 0.5) * 360.0 / bins), s.y.push_back(sum[static_cast<std::size_t>(b)] / count[static_cast<std::size_t>(b)]);
    plot.add(std::move(s));
  }
  plot.save(path);
}

class RcSfaExperiment final : public CatalogueExperiment {
 public:
  RcSfaExperiment(std::string id, std::string env, std::string fig)
      : CatalogueExperiment(std::move(id)), env_(std::move(env)), fig_(std::move(fig)) {}

  ExperimentResult run(const RunContext& c) const override {
    const Config& cfg = c.config;
    const auto geometry = load_geometry(cfg);
    const auto& map = geometry->spec();
    const RcSfaSettings s = settings_from_config(cfg, map);
    const int n = reservoir_count(c);
    const auto steps = cfg.integer_in("data.steps", 1, 100'000'000);
    const Data d = record(cfg, geometry, data_seed(c, {kRecording}), steps);
    const auto o = run_reservoirs(s, d, c, n, 0);

    ExperimentResult res;
    const std::string why = "rcnav's S6 map, locations and data controller (" + controller_kind(cfg) +
                            ") are re-creations of figures and a controller the thesis does not publish; the " +
                            "decoder's grid and activation-to-probability rule are rcnav's";
    auto row = make_row(id(), "test position error (ICA units, Bayesian decoding)", "d.u.",
                             stat_over(o, [](const auto& x) { return x.ica_error; }), cfg, "thesis.test_error");
    note_if_notable(row, why);
    res.rows.push_back(row);
    CrossValidated cv;
    if (const int cv_n = static_cast<int>(std::min<std::int64_t>(cfg.integer_in("protocol.cv_reservoirs", 0, 1000), n));
        cv_n > 0) {
      const int folds = static_cast<int>(cfg.integer_in("protocol.cv_folds", 2, 100));
      cv = cross_validated_errors(s, d, c, cv_n, folds, o);
      auto cv_row = make_row(id(),
                                  fmt::format("test position error over all {} blocks (cross-validated, ICA units, {})",
                                              folds, cv_n == 1 ? std::string("reservoir 1")
                                                               : fmt::format("first {} reservoirs", cv_n)),
                                  "d.u.", make_statistic(cv.pooled), cfg, "thesis.test_error");
      note_if_notable(cv_row, why);
      res.rows.push_back(cv_row);
    }
    add_sfa_and_selectivity_rows(res, id(), o, cfg, "d.u.");
    const Statistic ica_sparse = stat_over(o, [](const auto& x) { return x.ica_sparsity; });
    const Statistic sfa_sparse = stat_over(o, [](const auto& x) { return x.sfa_sparsity; });
    res.rows.push_back(make_row(id(), "median spatial sparsity of ICA units (rectified, peak-normalised fields)",
                                "fraction", ica_sparse, cfg, ""));
    res.rows.push_back(make_row(id(), "median spatial sparsity of SFA units (rectified, peak-normalised fields)",
                                "fraction", sfa_sparse, cfg, ""));
    std::vector<double> ica_sparsity, sfa_sparsity;
    for (const auto& x : o) ica_sparsity.push_back(x.ica_sparsity), sfa_sparsity.push_back(x.sfa_sparsity);
    res.claims.push_back(selectivity_claim(env_, ica_sparsity, sfa_sparsity));
    const Statistic ica_err = stat_over(o, [](const auto& x) { return x.ica_error; });
    const Statistic prior_err = stat_over(o, [](const auto& x) { return x.prior_only_error; });
    const Statistic shuffled_err = stat_over(o, [](const auto& x) { return x.shuffled_error; });
    res.rows.push_back(make_row(id(), "chance baseline: test position error with no activity (prior only)", "d.u.",
                                prior_err, cfg, ""));
    res.rows.push_back(make_row(id(), "chance baseline: test position error on time-shuffled ICA activity", "d.u.",
                                shuffled_err, cfg, ""));
    const Statistic mean_pos_err = stat_over(o, [](const auto& x) { return x.mean_position_error; });
    res.rows.push_back(make_row(id(), "chance baseline: test position error of a constant guess at the mean training position",
                                "d.u.", mean_pos_err, cfg, ""));
    res.claims.push_back(localisation_claim(env_, ica_err.mean, {prior_err.mean, shuffled_err.mean, mean_pos_err.mean}));

    if (cfg.has("compare.map")) {
      Config static_cfg = cfg;
      static_cfg.set("world.map", cfg.string("compare.map"));
      const auto g2 = load_geometry(static_cfg);
      const Data d2 = record(static_cfg, g2, data_seed(c, {kSecondRecording}), steps);
      const auto o2 = run_reservoirs(settings_from_config(static_cfg, g2->spec()), d2, c, n, 0);
      const Statistic e2 = stat_over(o2, [](const auto& x) { return x.ica_error; });
      auto static_row = make_row(id(), "test position error in the static " + cfg.string("compare.map") +
                                               " (same reservoirs and length)", "d.u.", e2, cfg, "thesis.static_error");
      note_if_notable(static_row, why);
      res.rows.push_back(static_row);
      res.claims.push_back({"the dynamic S6 is harder than the static S6", ica_err.mean > e2.mean,
                            fmt::format("mean test error {:.1f} d.u. with moving obstacles vs {:.1f} d.u. without",
                                        ica_err.mean, e2.mean)});
    }

    // Figures of reservoir 0 on the test data.
    const auto& o0 = o.front();
    const Index first = o0.test_first_row;
    const MatrixXd truth = d.positions.middleRows(first, o0.decoded.rows());
    auto fig = [&](const std::string& file, const std::string& caption) { res.figures.push_back({file, caption}); };
    sfa_time_figure(o0, first, (c.out_dir / "fig7_4a_sfa_time.svg").string());
    fig("fig7_4a_sfa_time.svg", "Fig. 7.4(a): SFA units 1, 12, 24 over the test steps");
    unit_field_figures({"Fig. 7.4(b)", "SFA", "fig7_4b_sfa", "", "against position"}, {0, 11, 23}, o0.sfa_test, truth,
                       s.grid, o0.grid_x, o0.grid_y, map, c.out_dir.string(), res.figures);
    unit_field_figures({"Fig. 7.5(a)", "ICA", "fig7_5a_ica", "; kurtosis order", "(place field)"}, {0, 1, 2, 3},
                       o0.ica_test, truth, s.grid, o0.grid_x, o0.grid_y, map, c.out_dir.string(), res.figures);
    ordered_map_figure(o0, map, d.rec.location(), first, s.grid, (c.out_dir / "fig7_5b_ordered_ica.svg").string());
    fig("fig7_5b_ordered_ica.svg", "Fig. 7.5(b): spatially ordered ICA activation vs the true location");
    direction_figure(o0, d.rec, first, (c.out_dir / "fig7_6_direction.svg").string());
    fig("fig7_6_direction.svg", "Fig. 7.6: directional tuning of ICA units");
    const std::string tag = fig_ == "Fig. 7.8" ? "fig7_8" : "fig7_7";
    trajectory_figures(fig_, o0.decoded, truth, first, map, (c.out_dir / (tag + "a_trajectory.svg")).string(),
                       (c.out_dir / (tag + "b_coordinates.svg")).string());
    fig(tag + "a_trajectory.svg", fig_ + "(a): true and decoded trajectories");
    fig(tag + "b_coordinates.svg", fig_ + "(b): x(t), y(t) and the error");

    std::vector<double> iters;
    int converged = 0;
    Index dropped = 0;
    for (const auto& x : o) iters.push_back(x.ica_iterations), converged += x.ica_converged ? 1 : 0, dropped = std::max(dropped, x.sfa_dropped);
    res.details() = {{"steps", steps},
                   {"samples_after_downsampling", (steps + s.reservoir.downsample - 1) / s.reservoir.downsample},
                   {"decoder_cells", o0.grid_x * o0.grid_y},
                   {"decoder_train_rows", o0.train_rows},
                   {"test_rows", o0.decoded.rows()},
                   {"ica_iterations", iters},
                   {"ica_converged_runs", converged},
                   {"sfa_dropped_dimensions_max", dropped},
                   {"collisions", d.rec.collisions()}};
    res.details()["test_rows_in_unvisited_cells"] = o0.test_unvisited;
    if (!cv.block_errors.empty()) {  // first block first
      res.details()["cv_block_errors"] = cv.block_errors;
      res.details()["cv_block_unvisited"] = cv.block_unvisited;
    }
    return res;
  }

 private:
  std::string env_, fig_;
};

}  // namespace

std::shared_ptr<const Experiment> make_sfa_s6() {
  return std::make_shared<RcSfaExperiment>("ch7.sfa.S6", "S6", "Fig. 7.7");
}
std::shared_ptr<const Experiment> make_sfa_s6dyn() {
  return std::make_shared<RcSfaExperiment>("ch7.sfa.S6dyn", "S6mov", "Fig. 7.8");
}

}  // namespace rcnav::experiments::ch7
