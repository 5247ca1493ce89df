// ch6.path.S4: path generation, "dreaming" (thesis 6.4, Table 6.2, Figs 6.9, 6.10). One GRC
// with 20 generative nodes (17 distance sensors + normalised x, y, heading) and no inputs is
// trained by teacher forcing with state noise on the first 2,400 decimated steps; from the
// state reached at step 2,400 (a situated start) every node runs free. The thesis's result is
// qualitative (a cyclic path, corridor well rebuilt, corners poor); rcnav reports the path's
// distance to the true path at the same steps, its distance to the nearest place the robot
// really visited, the fraction of dreamed positions inside the maze's bounds, and the wall
// error of the dreamed map.
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/protocol.hpp"
#include "common/figures.hpp"
#include "common/sinar_recording.hpp"
#include "ch6/ch6_common.hpp"
#include "rcnav/experiments/registry.hpp"
#include "ch6/map_model.hpp"
#include "rcnav/engine/grc.hpp"
#include "rcnav/experiments/configs.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"

namespace rcnav::experiments::ch6 {
namespace {

class PathExperiment final : public CatalogueExperiment {
 public:
  PathExperiment() : CatalogueExperiment("ch6.path.S4") {}

  ExperimentResult run(const RunContext& c) const override {
    const Config& cfg = c.config;
    auto spec0 = reservoir_from_config(cfg);
    if (!spec0.feedback) throw InvalidArgument("reservoir.feedback: the generative nodes are fed back (true)");
    const Split split = read_split(cfg, spec0.warmup);
    const double max_reading = cfg.number_in("map.max_reading", 0.0, 1.0);
    const int n = reservoir_count(c);
    const auto geometry = load_geometry(cfg);
    const auto& map = geometry->spec();
    const auto fan = sensor_fan(cfg);
    const double cut = cfg.number("targets.heading_cut_deg");
    const MapData d = map_data(cfg, map, data_seed(c, {kRecording}), spec0, split.total(),
                               false);
    const Index n_s = d.distance.cols();
    MatrixXd S(split.total(), n_s + 3);  // node signals: sensors, then pose
    S << d.distance, d.pose;
    const MatrixXd true_world = d.world.bottomRows(split.test);
    const MatrixXd visited = d.world.topRows(split.train);

    std::vector<double> aligned(n), nearest(n), inside(n), map_err(n), points(n), travel(n);
    // The true path's length over the free-run steps: a dream that stops (a fixed point near a
    // visited place) scores well on the distances above, so its length is reported beside them.
    double true_length = 0.0;
    for (Index t = 1; t < split.test; ++t)
      true_length += std::hypot(true_world(t, 0) - true_world(t - 1, 0), true_world(t, 1) - true_world(t - 1, 1));
    MatrixXd example_world;
    MapPoints example_map;
    for_each_reservoir(n, c.progress, [&](int r) {
      auto spec = spec0;
      spec.downsample = 1;  // decimated already
      spec.seed = reservoir_seed(c.seed, r);
      engine::Esn grc = engine::make_generative(spec, 0, S.cols());
      // Teacher row t = S row t: each node predicts its next value from the values fed back.
      engine::train_generative(grc, MatrixXd(), MatrixXd(S.topRows(split.train)));
      const auto start = engine::drive(grc, MatrixXd(), MatrixXd(S.topRows(split.train)));
      engine::GenerateOptions o;
      o.start_state = start.x;
      o.start_feedback = start.feedback;
      o.steps = split.test;
      const auto dream = engine::generate(grc, MatrixXd(), MatrixXd(), engine::ForcingSchedule::all_free(), o);
      const MatrixXd& out = dream.outputs[0];
      const MatrixXd world = world_poses(MatrixXd(out.rightCols(3)), map.width, map.height, cut);
      double sa = 0.0, sn = 0.0;
      Index in = 0;
      double length = 0.0;
      for (Index t = 0; t < split.test; ++t) {
        if (t > 0) length += std::hypot(world(t, 0) - world(t - 1, 0), world(t, 1) - world(t - 1, 1));
        sa += std::hypot(world(t, 0) - true_world(t, 0), world(t, 1) - true_world(t, 1));
        double best = std::numeric_limits<double>::infinity();
        for (Index v = 0; v < visited.rows(); ++v)
          best = std::min(best, std::hypot(world(t, 0) - visited(v, 0), world(t, 1) - visited(v, 1)));
        sn += best;
        if (world(t, 0) >= 0 && world(t, 0) <= map.width && world(t, 1) >= 0 && world(t, 1) <= map.height) ++in;
      }
      const auto rs = static_cast<std::size_t>(r);
      aligned[rs] = sa / static_cast<double>(split.test);
      nearest[rs] = sn / static_cast<double>(split.test);
      inside[rs] = 100.0 * static_cast<double>(in) / static_cast<double>(split.test);
      travel[rs] = true_length > 0.0 ? length / true_length : 0.0;
      const MapPoints pts = project_readings(world, MatrixXd(out.leftCols(n_s)), fan, max_reading);
      map_err[rs] = mean_wall_distance(pts, map);
      points[rs] = static_cast<double>(pts.size()) / static_cast<double>(split.test);
      if (r == 0) example_world = world, example_map = pts;
    });

    ExperimentResult res;
    res.rows.push_back(make_row(id(), "dreamed path: mean distance to the true path at the same step", "d.u.",
                                     make_statistic(aligned), cfg, ""));
    res.rows.push_back(make_row(id(), "dreamed path: mean distance to the nearest visited training position",
                                     "d.u.", make_statistic(nearest), cfg, ""));
    res.rows.push_back(make_row(id(), "dreamed positions inside the map bounds", "%", make_statistic(inside), cfg, ""));
    res.rows.push_back(make_row(id(), "dreamed path length / the true path's over the same steps", "ratio",
                                     make_statistic(travel), cfg, ""));
    res.rows.push_back(make_row(id(), "dreamed map: mean distance of its points to the true walls", "d.u.",
                                     make_statistic(map_err), cfg, ""));
    res.rows.push_back(make_row(id(), "dreamed map: wall points per step", "points", make_statistic(points), cfg, ""));

    // Fig. 6.10 (a) the dreamed path, (b) the dreamed map with the dreamed path in grey.
    SvgPlot path("Fig. 6.10(a): path predicted in free run (S4, reservoir 0)", "x (d.u.)", "y (d.u.)");
    auto walls = wall_segments(map);
    path.add_segments(walls).equal_aspect();
    Series p{"dreamed path", {}, {}, "#08519c", false};
    for (Index t = 0; t < example_world.rows(); ++t) p.x.push_back(example_world(t, 0)), p.y.push_back(example_world(t, 1));
    path.add(std::move(p));
    path.save((c.out_dir / "fig6_10a_path_S4.svg").string());
    res.figures.push_back({"fig6_10a_path_S4.svg", "Fig. 6.10(a): the robot path predicted in full free run"});
    map_plot("Fig. 6.10(b): map generated in free run (S4, reservoir 0)", map, example_world, example_map)
        .save((c.out_dir / "fig6_10b_map_S4.svg").string());
    res.figures.push_back({"fig6_10b_map_S4.svg", "Fig. 6.10(b): the dreamed map (readings black, path grey)"});
    res.details() = {{"train_samples", split.train}, {"free_run_steps", split.test}, {"nodes", S.cols()}};
    return res;
  }
};

}  // namespace

std::shared_ptr<const Experiment> make_path_s4() { return std::make_shared<PathExperiment>(); }

}  // namespace rcnav::experiments::ch6
