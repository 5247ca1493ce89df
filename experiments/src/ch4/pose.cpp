// ch4.pose.S4 and ch4.pose.S5: pose (x, y, heading) regression with output feedback
// (Fig. 4.6(a), Table 4.4). Training: teacher forcing and state noise (variance 0.001, 2.20)
// plus ridge; test: the reservoir continues from the last training state and feeds back its
// own predictions (free run). NMSE (2.25) of the test set at the reservoir rate, averaged over
// the 3 outputs, per random reservoir.
//
// rcnav's extension (training.closed_loop_passes = P > 0), reported in rows of its own beside
// the thesis protocol: the same network after P passes of engine::train_closed_loop.
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/protocol.hpp"
#include "rcnav/experiments/registry.hpp"
#include "common/sinar_recording.hpp"
#include "rcnav/engine/closed_loop_training.hpp"
#include "rcnav/engine/esn.hpp"
#include "rcnav/engine/metrics.hpp"
#include "rcnav/experiments/configs.hpp"
#include "rcnav/experiments/svg_plot.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/resample.hpp"

namespace rcnav::experiments::ch4 {
namespace {

struct FreeRun {
  VectorXd nmse;        // per output
  double mean_nmse = NAN;
  MatrixXd prediction;  // test rows x 3 (reservoir rate)
};

struct PoseRun {
  FreeRun thesis;            // readout trained by teacher forcing only (the thesis's protocol)
  FreeRun refined;           // after closed-loop passes (rcnav's extension; empty without)
  double forced_nmse = NAN;  // teacher-forced (one-step) test NMSE, a diagnostic
};

// The test free run: the reservoir continues from the last teacher-forced training state
// (feedback = the last training target) and feeds back its own predictions.
FreeRun free_run(const engine::Esn& esn, const Eigen::Ref<const VectorXd>& x0, const Eigen::Ref<const VectorXd>& y0,
                 const MatrixXd& u_test, const MatrixXd& y_test) {
  engine::EsnRunner runner(esn, 1);
  runner.set_state(x0, y0);
  FreeRun out;
  out.prediction.resize(u_test.rows(), y_test.cols());
  for (Index t = 0; t < u_test.rows(); ++t)
    out.prediction.row(t) = runner.step(u_test.row(t).transpose()).col(0).transpose();
  out.nmse = engine::nmse(out.prediction, y_test);
  out.mean_nmse = out.nmse.mean();
  return out;
}

void add_nmse_rows(ExperimentResult& res, const std::string& id, const std::string& what, const std::vector<FreeRun>& runs,
                   const Config& cfg, const std::string& note) {
  std::vector<double> mean, px, py, ph;
  for (const auto& p : runs) {
    mean.push_back(p.mean_nmse);
    px.push_back(p.nmse(0));
    py.push_back(p.nmse(1));
    ph.push_back(p.nmse(2));
  }
  auto row = make_row(id, "test NMSE (mean of x, y, heading)" + what, "NMSE", make_statistic(mean), cfg, "thesis.test_nmse",
                      "thesis.test_nmse_std");
  note_if_notable(row, note);
  res.rows.push_back(row);
  res.rows.push_back(make_row(id, "test NMSE x" + what, "NMSE", make_statistic(px), cfg, ""));
  res.rows.push_back(make_row(id, "test NMSE y" + what, "NMSE", make_statistic(py), cfg, ""));
  res.rows.push_back(make_row(id, "test NMSE heading" + what, "NMSE", make_statistic(ph), cfg, ""));
}

class PoseExperiment final : public CatalogueExperiment {
 public:
  PoseExperiment(std::string id, std::string env) : CatalogueExperiment(std::move(id)), env_(std::move(env)) {}

  ExperimentResult run(const RunContext& c) const override {
    const Config& cfg = c.config;
    const auto spec0 = reservoir_from_config(cfg);
    if (!spec0.feedback) throw InvalidArgument("reservoir.feedback: pose estimation needs output feedback (true)");
    if (!spec0.readout_state) throw InvalidArgument("reservoir.readout_state: must be true");
    const Index n_train = cfg.integer_in("protocol.train_samples", 1, 100'000'000);
    const Index n_test = cfg.integer_in("protocol.test_samples", 1, 100'000'000);
    if (n_train <= spec0.warmup)
      throw InvalidArgument(fmt::format("protocol.train_samples: {} must exceed reservoir.warmup ({})", n_train,
                                        spec0.warmup));
    const int n = reservoir_count(c);
    const int passes = static_cast<int>(cfg.integer_in("training.closed_loop_passes", 0, 1000));
    const int dt = spec0.downsample;
    const auto geometry = load_geometry(cfg);
    const std::int64_t steps = (n_train + n_test) * dt;
    const auto rec = record_run(cfg, geometry, data_seed(c, {kRecording}), steps);
    const auto& map = geometry->spec();

    // Inputs resampled like Matlab's resample; pose targets decimated (a filtered heading
    // would smear its wrap-around jump), or resampled when targets.downsample = "resample".
    const MatrixXd u = engine::downsample(spec0, sensor_inputs(rec, false, 1.0)).topRows(n_train + n_test);
    const MatrixXd pose = pose_targets(rec, map.width, map.height, cfg.number("targets.heading_cut_deg"));
    const std::string mode = cfg.string("targets.downsample");
    if (mode != "decimate" && mode != "resample")
      throw InvalidArgument("targets.downsample: '" + mode + "' is not decimate or resample");
    const MatrixXd y =
        (mode == "decimate" ? kernels::decimate(pose, dt) : engine::downsample(spec0, pose)).topRows(n_train + n_test);
    const MatrixXd y_train = y.topRows(n_train);
    const MatrixXd u_test = u.bottomRows(n_test), y_test = y.bottomRows(n_test);

    std::vector<PoseRun> runs(static_cast<std::size_t>(n));
    for_each_reservoir(n, c.progress, [&](int r) {
      auto spec = spec0;
      spec.seed = reservoir_seed(c.seed, r);
      auto esn = engine::Esn::generate(spec, u.cols(), 3);
      engine::HarvestOptions ho;
      ho.extended = true;
      ho.training = true;
      ho.inputs_downsampled = true;
      // Teacher-forced over the whole series: rows < n_train train the readout; the test rows
      // give the one-step (teacher-forced) diagnostic beside the free run.
      const MatrixXd z = engine::harvest(esn, u, y, ho);
      const auto z_fit = z.middleRows(spec.warmup, n_train - spec.warmup);
      const auto y_fit = y_train.middleRows(spec.warmup, n_train - spec.warmup);
      engine::TrainingSums sums{kernels::GramAccumulator(z.cols(), 3), y_fit.colwise().sum().transpose()};
      sums.gram.add(z_fit, y_fit);
      esn.set_readout(engine::solve_readout(esn, sums));
      PoseRun out;
      out.forced_nmse = engine::nmse(esn.readout().predict_rows(z.bottomRows(n_test)), y_test).mean();
      const VectorXd x0 = z.row(n_train - 1).head(esn.size()).transpose();
      const VectorXd y0 = y_train.row(n_train - 1).transpose();
      out.thesis = free_run(esn, x0, y0, u_test, y_test);
      if (passes > 0) {
        engine::ClosedLoopOptions clo;
        clo.passes = passes;
        engine::train_closed_loop(esn, sums, u.topRows(n_train), y_train, clo);
        out.refined = free_run(esn, x0, y0, u_test, y_test);
      }
      runs[static_cast<std::size_t>(r)] = std::move(out);
    });

    ExperimentResult res;
    std::vector<FreeRun> thesis_runs, refined_runs;
    std::vector<double> forced;
    for (const auto& p : runs) {
      thesis_runs.push_back(p.thesis);
      if (passes > 0) refined_runs.push_back(p.refined);
      forced.push_back(p.forced_nmse);
    }
    std::string why = "our " + env_ + " map and explorer are re-creations; the thesis's pose normalisation and "
                      "heading wrap-around are unspecified";
    if (passes > 0)
      why += "; trained by teacher forcing, the closed loop drifts (rows below: the same network with rcnav's "
             "closed-loop training passes)";
    add_nmse_rows(res, id(), "", thesis_runs, cfg, why);
    res.rows.push_back(make_row(id(), "teacher-forced test NMSE (diagnostic, not in the thesis)", "NMSE",
                                make_statistic(forced), cfg, ""));
    if (passes > 0)
      add_nmse_rows(res, id(), fmt::format(", closed-loop trained ({} passes, rcnav)", passes), refined_runs, cfg,
                    "rcnav's extension of the thesis's training (pose.cpp); the remaining gap is mostly heading");

    // Fig. 4.11: desired (light) vs predicted (dark) pose on the test set, reservoir 0; a second
    // figure for the closed-loop trained readout.
    auto figure = [&](const MatrixXd& prediction, const std::string& title, const std::string& file) {
      SvgPlot plot(title, "test sample", "normalised pose");
      const char* names[3] = {"x", "y", "heading"};
      const char* light[3] = {"#9ecae1", "#a1d99b", "#fdae6b"};
      const char* dark[3] = {"#08519c", "#006d2c", "#a63603"};
      for (int k = 0; k < 3; ++k) {
        Series want{std::string("desired ") + names[k], {}, {}, light[k], false};
        Series got{std::string("RC ") + names[k], {}, {}, dark[k], false};
        for (Index t = 0; t < n_test; ++t) {
          want.x.push_back(static_cast<double>(t));
          want.y.push_back(y_test(t, k));
          got.x.push_back(static_cast<double>(t));
          got.y.push_back(prediction(t, k));
        }
        plot.add(std::move(want)).add(std::move(got));
      }
      plot.save((c.out_dir / file).string());
      res.figures.push_back({file, title});
    };
    figure(runs[0].thesis.prediction, fmt::format("Fig. 4.11: pose estimation in {} (test, reservoir 0)", env_),
           "fig4_11_pose_" + env_ + ".svg");
    if (passes > 0)
      figure(runs[0].refined.prediction,
             fmt::format("Fig. 4.11 (rcnav): {} with closed-loop training, {} passes (test, reservoir 0)", env_, passes),
             "fig4_11_pose_" + env_ + "_closed_loop.svg");
    std::vector<double> mean;
    for (const auto& p : thesis_runs) mean.push_back(p.mean_nmse);
    res.details() = {{"steps", steps},
                   {"train_samples", n_train},
                   {"test_samples", n_test},
                   {"captures", rec.captures()},
                   {"collisions", rec.collisions()},
                   {"closed_loop_passes", passes},
                   {"test_nmse_per_reservoir", mean}};
    return res;
  }

 private:
  std::string env_;
};

}  // namespace

std::shared_ptr<const Experiment> make_pose_s4() { return std::make_shared<PoseExperiment>("ch4.pose.S4", "S4"); }
std::shared_ptr<const Experiment> make_pose_s5() { return std::make_shared<PoseExperiment>("ch4.pose.S5", "S5"); }

}  // namespace rcnav::experiments::ch4
