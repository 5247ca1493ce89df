// ch6.faulttol.S5: fault-tolerant pose estimation (thesis 6.5, Fig. 6.11). The plain RC pose
// estimator of ch4.pose.S5 (Table 4.4, S5 column) against a GRC made of the same reservoir
// whose 17 sensor inputs became self-predicting generative nodes (engine::inputs_as_nodes).
// After training, k random sensors break: the RC reads 0 on them, the GRC feeds back its own
// predictions of them; the healthy ones stay forced. Test NMSE (2.25), mean of x, y, heading.
#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/protocol.hpp"
#include "common/sinar_recording.hpp"
#include "ch6/ch6_common.hpp"
#include "ch6/faulttol_claim.hpp"
#include "rcnav/experiments/registry.hpp"
#include "rcnav/engine/esn.hpp"
#include "rcnav/engine/grc.hpp"
#include "rcnav/engine/metrics.hpp"
#include "rcnav/experiments/configs.hpp"
#include "rcnav/experiments/svg_plot.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/resample.hpp"

namespace rcnav::experiments::ch6 {
namespace {

// k distinct sensors out of n, uniformly (partial Fisher-Yates).
std::vector<int> choose(int n, int k, Rng& rng) {
  std::vector<int> all(static_cast<std::size_t>(n));
  std::iota(all.begin(), all.end(), 0);
  for (int i = 0; i < k; ++i) {
    const auto j = i + static_cast<int>(rng.below(static_cast<std::uint64_t>(n - i)));
    std::swap(all[static_cast<std::size_t>(i)], all[static_cast<std::size_t>(j)]);
  }
  all.resize(static_cast<std::size_t>(k));
  return all;
}

class FaultTolerance final : public CatalogueExperiment {
 public:
  FaultTolerance() : CatalogueExperiment("ch6.faulttol.S5") {}

  ExperimentResult run(const RunContext& c) const override {
    const Config& cfg = c.config;
    auto spec0 = reservoir_from_config(cfg);
    if (!spec0.feedback) throw InvalidArgument("reservoir.feedback: pose estimation needs output feedback (true)");
    const Split split = read_split(cfg, spec0.warmup);
    const int runs = static_cast<int>(cfg.integer_in("faults.runs", 1, 100000));
    const bool readout_nodes = cfg.boolean("grc.readout_nodes");
    FaultToleranceRule rule;
    rule.max_ratio = cfg.number_in("claims.max_ratio", 0.0, 1.0);
    rule.from_k = cfg.integer_in("claims.from_k", 0, 1000);
    rule.working_nmse = cfg.number_in("claims.working_nmse", 0.0, 10.0);
    const int n_res = reservoir_count(c);
    const int dt = spec0.downsample;
    const auto geometry = load_geometry(cfg);
    const auto& map = geometry->spec();
    const int n_s = robot_from_config(cfg).sensors;
    std::vector<int> ks;
    for (auto k : cfg.integers("faults.broken_counts")) {
      if (k < 0 || k > n_s) throw InvalidArgument(fmt::format("faults.broken_counts: {} is outside [0, {}]", k, n_s));
      ks.push_back(static_cast<int>(k));
    }
    if (ks.empty()) throw InvalidArgument("faults.broken_counts: empty list");

    // Data as ch4.pose.S5: sensors resampled (Matlab resample), pose decimated.
    const Index total = split.total();
    const auto rec = record_run(cfg, geometry, data_seed(c, {kRecording}), total * dt);
    const MatrixXd u = engine::downsample(spec0, sensor_inputs(rec, false, 1.0)).topRows(total);
    const MatrixXd y = kernels::decimate(pose_targets(rec, map.width, map.height,
                                                           cfg.number("targets.heading_cut_deg")), dt)
                           .topRows(total);
    // GRC teacher: sensor node i after step t carries u row t+1 (so u_t enters at step t, as
    // the RC's input does); the pose nodes carry y row t.
    MatrixXd G(total - 1, n_s + 3);
    G.leftCols(n_s) = u.bottomRows(total - 1);
    G.rightCols(3) = y.topRows(total - 1);
    // Test times n_train .. total-2 (the last row has no next sensor row for the GRC teacher).
    const Index t0 = split.train, m = total - 1 - split.train;
    if (m < 2) throw InvalidArgument("protocol.test_samples: must be >= 3");
    const MatrixXd y_test = y.middleRows(t0, m);

    // err[r][k][j]
    std::vector<std::vector<std::vector<double>>> e_rc(static_cast<std::size_t>(n_res)), e_grc(e_rc.size());
    std::vector<double> e_rc_clean(static_cast<std::size_t>(n_res)), e_grc_clean(e_rc_clean.size());
    MatrixXd example_rc, example_grc;  // reservoir 0, largest k, run 0
    for_each_reservoir(n_res, c.progress, [&](int r) {
      auto spec = spec0;
      spec.downsample = 1;  // every sequence below is already at the reservoir rate
      spec.seed = reservoir_seed(c.seed, r);
      engine::Esn rc = engine::make_generative(spec, n_s, 3);
      engine::train_generative(rc, u.topRows(t0), y.topRows(t0));
      auto gspec = spec;
      gspec.readout_input = false;
      gspec.readout_output = readout_nodes;
      engine::Esn grc = engine::inputs_as_nodes(rc, gspec);
      engine::train_generative(grc, MatrixXd(), MatrixXd(G.topRows(t0)));

      // Situated starts at the end of training (noise-free drives).
      const auto rc_start = engine::drive(rc, u.topRows(t0), y.topRows(t0));
      const auto grc_start = engine::drive(grc, MatrixXd(), MatrixXd(G.topRows(t0 - 1)));
      const MatrixXd G_test = G.middleRows(t0 - 1, m + 1);  // step t0-1 re-runs the last training step

      auto& er = e_rc[static_cast<std::size_t>(r)];
      auto& eg = e_grc[static_cast<std::size_t>(r)];
      er.resize(ks.size());
      eg.resize(ks.size());
      for (std::size_t ki = 0; ki < ks.size(); ++ki) {
        const int k = ks[ki];
        std::vector<MatrixXd> u_broken(static_cast<std::size_t>(runs), u.middleRows(t0, m));
        std::vector<MatrixXd> g_forced(static_cast<std::size_t>(runs), G_test);
        engine::NodeMask mask = engine::NodeMask::Constant(n_s + 3, runs, true);
        mask.bottomRows(3).setConstant(false);  // the pose is always estimated
        for (int j = 0; j < runs; ++j) {
          Rng rng(data_seed(c, {kFaultDraws, static_cast<std::uint64_t>(r),
                                       static_cast<std::uint64_t>(k), static_cast<std::uint64_t>(j)}));
          for (int i : choose(n_s, k, rng)) {
            u_broken[static_cast<std::size_t>(j)].col(i).setZero();
            mask(i, j) = false;
          }
        }
        engine::GenerateOptions ro;
        ro.start_state = rc_start.x.replicate(1, runs);
        ro.start_feedback = rc_start.feedback.replicate(1, runs);
        const auto out_rc = engine::generate(rc, u_broken, {}, engine::ForcingSchedule::all_free(), ro);
        engine::GenerateOptions go;
        go.start_state = grc_start.x.replicate(1, runs);
        go.start_feedback = grc_start.feedback.replicate(1, runs);
        const auto out_grc = engine::generate(grc, {}, g_forced, engine::ForcingSchedule::per_run(mask), go);
        for (int j = 0; j < runs; ++j) {
          const auto s = static_cast<std::size_t>(j);
          er[ki].push_back(engine::nmse(out_rc.outputs[s], y_test).mean());
          eg[ki].push_back(engine::nmse(out_grc.outputs[s].bottomRows(m).rightCols(3), y_test).mean());
        }
        if (r == 0 && ki + 1 == ks.size()) {
          example_rc = out_rc.outputs[0];
          example_grc = out_grc.outputs[0].bottomRows(m).rightCols(3);
        }
      }
    });

    ExperimentResult res;
    std::vector<double> mean_rc, mean_grc, kx;
    for (std::size_t ki = 0; ki < ks.size(); ++ki) {
      std::vector<double> a, b;
      for (int r = 0; r < n_res; ++r) {
        const auto& ra = e_rc[static_cast<std::size_t>(r)][ki];
        const auto& rb = e_grc[static_cast<std::size_t>(r)][ki];
        a.insert(a.end(), ra.begin(), ra.end());
        b.insert(b.end(), rb.begin(), rb.end());
      }
      const Statistic sa = make_statistic(a), sb = make_statistic(b);
      mean_rc.push_back(sa.mean);
      mean_grc.push_back(sb.mean);
      kx.push_back(ks[ki]);
      res.rows.push_back(make_row(id(), fmt::format("plain RC test NMSE, {} broken", ks[ki]), "NMSE", sa, cfg, ""));
      res.rows.push_back(make_row(id(), fmt::format("GRC test NMSE, {} broken", ks[ki]), "NMSE", sb, cfg, ""));
    }
    res.claims.push_back(fault_tolerance_claim(ks, mean_rc, mean_grc, rule));

    SvgPlot plot("Fig. 6.11: pose NMSE vs broken sensors in S5", "broken sensors k", "test NMSE (log)");
    plot.log_y();
    plot.add({"plain RC (broken = 0)", kx, mean_rc, "#636363", false});
    plot.add({"GRC (broken = own prediction)", kx, mean_grc, "#08519c", false});
    plot.save((c.out_dir / "fig6_11_faulttol_S5.svg").string());
    res.figures.push_back({"fig6_11_faulttol_S5.svg", "Fig. 6.11: mean test NMSE against the number of broken sensors"});

    SvgPlot ex(fmt::format("pose with {} broken sensors (reservoir 0, run 0)", ks.back()), "test sample",
               "normalised pose");
    const char* names[3] = {"x", "y", "heading"};
    for (int q = 0; q < 3; ++q) {
      Series want{std::string("desired ") + names[q], {}, {}, "#bdbdbd", false};
      Series a{std::string("RC ") + names[q], {}, {}, "#e6550d", false};
      Series b{std::string("GRC ") + names[q], {}, {}, "#08519c", false};
      for (Index t = 0; t < m; ++t) {
        const double tt = static_cast<double>(t);
        want.x.push_back(tt), want.y.push_back(y_test(t, q));
        a.x.push_back(tt), a.y.push_back(example_rc(t, q));
        b.x.push_back(tt), b.y.push_back(example_grc(t, q));
      }
      ex.add(std::move(want)).add(std::move(a)).add(std::move(b));
    }
    ex.save((c.out_dir / "faulttol_example_S5.svg").string());
    res.figures.push_back({"faulttol_example_S5.svg", "desired vs RC vs GRC pose with the most broken sensors"});
    res.details() = {{"broken_counts", ks}, {"rc_mean_nmse", mean_rc}, {"grc_mean_nmse", mean_grc},
                   {"runs_per_k", runs},  {"reservoirs", n_res},     {"test_samples", m}};
    return res;
  }
};

}  // namespace

std::shared_ptr<const Experiment> make_faulttol_s5() { return std::make_shared<FaultTolerance>(); }

}  // namespace rcnav::experiments::ch6
