// ch6.map.S4, ch6.map.S5 and ch6.map.S4color: map generation with the inverse model (thesis
// 6.3, Table 6.1, Figs 6.4-6.8). The pose drives the reservoir, the distance sensors (and in
// the colour variant also the colour sensors) run free; the predicted readings, projected from
// the recorded test poses, draw the map. The thesis judges the maps by eye; rcnav adds a
// number: the mean distance of the map's points to the true walls (d.u.), for the generated
// maps and for the real noisy map seen by the robot over the same test poses.
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/protocol.hpp"
#include "common/sinar_recording.hpp"
#include "ch6/ch6_common.hpp"
#include "rcnav/experiments/registry.hpp"
#include "ch6/map_model.hpp"
#include "rcnav/engine/metrics.hpp"
#include "rcnav/experiments/configs.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"

namespace rcnav::experiments::ch6 {
namespace {

struct Variant {
  std::string name;   // "" (plain), "without colour", "with colour"
  bool colour_nodes;  // colour sensors are generative nodes too
};

class MapExperiment final : public CatalogueExperiment {
 public:
  MapExperiment(std::string id, std::string env, std::string fig, bool colour)
      : CatalogueExperiment(std::move(id)), env_(std::move(env)), fig_(std::move(fig)), colour_(colour) {}

  ExperimentResult run(const RunContext& c) const override {
    const Config& cfg = c.config;
    const auto spec0 = reservoir_from_config(cfg);
    if (!spec0.feedback) throw InvalidArgument("reservoir.feedback: the sensor nodes are fed back (true)");
    if (spec0.downsample_mode != engine::DownsampleMode::Decimate)
      throw InvalidArgument("reservoir.downsample_mode: chapter 6 maps use decimation (\"decimate\")");
    const Split split = read_split(cfg, spec0.warmup);
    const double max_reading = cfg.number_in("map.max_reading", 0.0, 1.0);
    const int n = reservoir_count(c);
    const auto geometry = load_geometry(cfg);
    const auto& map = geometry->spec();
    const auto fan = sensor_fan(cfg);
    const MapData d = map_data(cfg, map, data_seed(c, {kRecording}), spec0, split.total(),
                               colour_);
    const MatrixXd test_world = d.world.bottomRows(split.test);
    const MatrixXd test_distance = d.distance.bottomRows(split.test);
    const MapPoints real = project_readings(test_world, test_distance, fan, max_reading);
    const MatrixXd clean = wall_readings(test_world, fan, *geometry);
    const double real_error = mean_wall_distance(real, map);

    std::vector<Variant> variants;
    if (colour_)
      variants = {{"without colour", false}, {"with colour", true}};
    else
      variants = {{"", false}};
    const std::size_t nv = variants.size();
    // [variant][reservoir]
    std::vector<std::vector<double>> err(nv, std::vector<double>(n)), ratio(nv, std::vector<double>(n)),
        sens(nv, std::vector<double>(n)), sens_clean(nv, std::vector<double>(n));
    std::vector<MapPoints> example(nv);
    for_each_reservoir(n, c.progress, [&](int r) {
      auto spec = spec0;
      spec.seed = reservoir_seed(c.seed, r);
      for (std::size_t v = 0; v < nv; ++v) {
        MatrixXd nodes = d.distance;
        if (variants[v].colour_nodes) {
          nodes.resize(d.distance.rows(), d.distance.cols() + d.colour.cols());
          nodes << d.distance, d.colour;
        }
        const MatrixXd gen = generate_inverse(spec, d.pose, nodes, split);
        const MatrixXd gen_distance = gen.leftCols(d.distance.cols());
        const MapPoints pts = project_readings(test_world, gen_distance, fan, max_reading);
        err[v][static_cast<std::size_t>(r)] = mean_wall_distance(pts, map);
        ratio[v][static_cast<std::size_t>(r)] =
            real.size() > 0 ? static_cast<double>(pts.size()) / static_cast<double>(real.size()) : NAN;
        sens[v][static_cast<std::size_t>(r)] = engine::nmse(gen_distance, test_distance).mean();
        sens_clean[v][static_cast<std::size_t>(r)] = engine::nmse(gen_distance, clean).mean();
        if (r == 0) example[v] = pts;
      }
    });

    ExperimentResult res;
    ResultRow real_row = make_row(id(), "real noisy map: mean distance of its points to the true walls", "d.u.",
                                       Statistic{real_error, NAN, 1}, cfg, "");
    std::vector<Statistic> gen_stats;
    for (std::size_t v = 0; v < nv; ++v) {
      const std::string tag = variants[v].name.empty() ? "" : " (" + variants[v].name + ")";
      gen_stats.push_back(make_statistic(err[v]));
      res.rows.push_back(make_row(id(), "generated map" + tag + ": mean distance of its points to the true walls",
                                       "d.u.", gen_stats.back(), cfg, ""));
      res.rows.push_back(make_row(id(), "generated map" + tag + ": points / real map points", "ratio",
                                       make_statistic(ratio[v]), cfg, ""));
      res.rows.push_back(make_row(id(), "generated distance readings" + tag + ": test NMSE vs recorded", "NMSE",
                                       make_statistic(sens[v]), cfg, ""));
      res.rows.push_back(make_row(id(), "generated distance readings" + tag + ": test NMSE vs noise-free wall readings",
                                       "NMSE", make_statistic(sens_clean[v]), cfg, ""));
    }
    res.rows.insert(res.rows.begin(), real_row);
    res.rows.insert(res.rows.begin() + 1,
                    make_row(id(), "real noisy readings: test NMSE vs noise-free wall readings", "NMSE",
                                  Statistic{engine::nmse(test_distance, clean).mean(), NAN, 1}, cfg, ""));

    if (colour_) {
      const double a = gen_stats[0].mean, b = gen_stats[1].mean;
      res.claims.push_back({"predicting colour improves the S4 map (lower wall error with colour nodes)", b < a,
                            fmt::format("wall error {} d.u. without colour, {} d.u. with colour (real noisy map {})",
                                        fixed(a, 2), fixed(b, 2), fixed(real_error, 2))});
    } else {
      const Statistic g = gen_stats[0];
      const Statistic q = make_statistic(ratio[0]);
      res.claims.push_back(
          {"the generated " + env_ + " map is very similar to the real map (wall error at most the real noisy map's, "
                                     "at least half as many points)",
           g.mean <= real_error && q.mean >= 0.5,
           fmt::format("wall error {} d.u. generated vs {} d.u. real; points ratio {}", fixed(g.mean, 2),
                       fixed(real_error, 2), fixed(q.mean, 2))});
    }

    // Figures: the real noisy map and the generated map(s), reservoir 0, same test poses.
    const std::string real_file = fmt::format("fig{}_real_map_{}.svg", fig_, env_);
    map_plot(fmt::format("Fig. {}: real noisy map in {} (test)", fig_, env_), map, test_world, real)
        .save((c.out_dir / real_file).string());
    res.figures.push_back({real_file, fmt::format("Fig. {}: the real noisy map as seen by the robot", fig_)});
    for (std::size_t v = 0; v < nv; ++v) {
      const std::string tag = variants[v].name.empty() ? "" : " " + variants[v].name;
      const std::string file = fmt::format("fig{}_generated_map_{}{}.svg", fig_, env_,
                                           variants[v].name.empty() ? "" : (variants[v].colour_nodes ? "_colour" : "_nocolour"));
      map_plot(fmt::format("Fig. {}: map generated from the pose{} ({}, reservoir 0)", fig_, tag, env_), map,
               test_world, example[v])
          .save((c.out_dir / file).string());
      res.figures.push_back({file, fmt::format("Fig. {}: map generated by the inverse model{}", fig_, tag)});
    }
    res.details() = {{"train_samples", split.train}, {"test_samples", split.test}, {"real_points", real.size()},
                   {"real_map_error", real_error}};
    for (std::size_t v = 0; v < nv; ++v)
      res.details()[variants[v].name.empty() ? "generated_map_error" : "generated_map_error " + variants[v].name] = err[v];
    return res;
  }

 private:
  std::string env_, fig_;
  bool colour_;
};

}  // namespace

std::shared_ptr<const Experiment> make_map_s4() {
  return std::make_shared<MapExperiment>("ch6.map.S4", "S4", "6_4", false);
}
std::shared_ptr<const Experiment> make_map_s5() {
  return std::make_shared<MapExperiment>("ch6.map.S5", "S5", "6_5", false);
}
std::shared_ptr<const Experiment> make_map_s4color() {
  return std::make_shared<MapExperiment>("ch6.map.S4color", "S4div", "6_7", true);
}

}  // namespace rcnav::experiments::ch6
