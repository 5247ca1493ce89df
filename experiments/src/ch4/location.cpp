// ch4.loc.S6, ch4.loc.S6mov, ch4.loc.S7: location detection (Fig. 4.6(b), Table 4.5 SINAR
// column), the SINAR rows of Table 4.7 with and without the leak rate, and the occupancy grids
// of Fig. 4.12. One recorded run per experiment; per random reservoir, the same random weights
// are run once with leak alpha = 1 ("no": resampling only) and once with the configured leak.
// Split (unspecified in the thesis): contiguous k blocks, the last one held out for testing
// (protocol.cross_validate = true scores every block instead).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "ch4/location_claims.hpp"
#include "common/protocol.hpp"
#include "common/classification_task.hpp"
#include "rcnav/experiments/registry.hpp"
#include "common/figures.hpp"
#include "common/sinar_recording.hpp"
#include "rcnav/experiments/configs.hpp"
#include "rcnav/kernels/random.hpp"

namespace rcnav::experiments::ch4 {
namespace {

class LocationExperiment final : public CatalogueExperiment {
 public:
  LocationExperiment(std::string id, std::string env) : CatalogueExperiment(std::move(id)), env_(std::move(env)) {}

  ExperimentResult run(const RunContext& c) const override {
    const Config& cfg = c.config;
    const auto leak_spec = reservoir_from_config(cfg);
    const int n = reservoir_count(c);
    const auto blocks = block_protocol(cfg, n);
    const int folds = blocks.folds, cv_n = blocks.cv_reservoirs;
    const auto geometry = load_geometry(cfg);
    const auto steps = cfg.integer_in("data.steps", 1, 100'000'000);
    const auto rec = record_run(cfg, geometry, data_seed(c, {kRecording}), steps);
    const auto labels = location_labels(geometry->spec());
    const ClassData data =
        make_class_data(sensor_inputs(rec, cfg.boolean("data.turn_input"), robot_from_config(cfg).max_turn_deg),
                        class_indices(rec.location(), labels), labels, parse_relabel(cfg.string("targets.relabel")));

    // The held-out block is one stretch of one recording, and which part of the maze it covers
    // moves the test CR far more than the reservoirs do (docs/ch4.md: 61-90 % over recording
    // seeds in S6). The leak runs of the first protocol.cv_reservoirs reservoirs are therefore
    // scored on every block, their held-out result taken from the last one.
    const auto runs = compare_leak(leak_spec, data, blocks, n, c.seed, c.progress);
    const auto& leak = runs.leak;
    const auto& plain = runs.plain;
    const auto& cv = runs.cv;

    ExperimentResult res;
    const std::string why = "our " + env_ + " map (layout, location centres) and its data controller (rcnav's " +
                            controller_kind(cfg) + ") are re-creations of figures and a controller the thesis " +
                            "does not publish";
    const Statistic no = add_cr_rows(res, id(), plain, "leak no", cfg, "noleak", why);
    const Statistic yes = add_cr_rows(res, id(), leak, fmt::format("leak yes(1), alpha = {}", leak_spec.leak), cfg, "leak", why);
    if (cv_n > 0) {
      auto row = make_row(id(),
                          fmt::format("test CR over all {} blocks (cross-validated, leak {}, first {} reservoirs)", folds,
                                      leak_spec.leak, cv_n),
                          "%", make_statistic(cv), cfg, "thesis.test_cr_leak", "thesis.test_std_leak");
      note_if_notable(row, why);
      res.rows.push_back(row);
    }
    auto single = make_row(id(), fmt::format("single-run test CR (Fig. 4.12, leak {})", leak_spec.leak), "%",
                           {leak[0].test_cr, NAN, 1}, cfg, "thesis.single_run_cr");
    note_if_notable(single, why);
    res.rows.push_back(single);
    res.claims.push_back({"leak rates help location detection (" + env_ + ")", yes.mean > no.mean,
                          fmt::format("test CR {:.1f} % with alpha = {} vs {:.1f} % with alpha = 1 ({} reservoirs)",
                                      yes.mean, leak_spec.leak, no.mean, yes.n)});
    if (cfg.has("compare.map")) add_static_comparison(res, c, yes, make_statistic(cv), steps, blocks, n, why);

    // Fig. 4.12: occupancy grid on the test rows of the last fold, reservoir 0 with leak.
    const auto& f = leak[0].folds.back();
    const auto truth = true_labels(data.eval, labels, 0, data.eval.rows());
    std::vector<int> pred(truth.size(), 0);
    const auto tp = predicted_labels(leak[0].last_outputs, labels);
    for (std::size_t t = 0; t < tp.size(); ++t) pred[static_cast<std::size_t>(f.test.begin) + t] = tp[t];
    const std::string file = "fig4_12_occupancy_" + env_ + ".svg";
    occupancy_plot(fmt::format("Fig. 4.12: location detection in {} (test, {:.1f} %)", env_, leak[0].test_cr),
                   geometry->spec(), rec, truth, pred, static_cast<std::size_t>(f.test.begin),
                   static_cast<std::size_t>(f.test.end), leak_spec.downsample / 2 > 0 ? leak_spec.downsample / 2 : 1)
        .save((c.out_dir / file).string());
    res.figures.push_back({file, "Fig. 4.12: true path (grey), predicted location centres (black; red = wrong)"});

    std::vector<int> visited;
    std::vector<bool> seen(labels.size(), false);
    for (int l : rec.location()) {
      const auto idx = class_indices({l}, labels)[0];
      if (idx >= 0 && !seen[static_cast<std::size_t>(idx)]) seen[static_cast<std::size_t>(idx)] = true, visited.push_back(l);
    }
    res.details() = {{"steps", steps},
                   {"locations", labels.size()},
                   {"locations_visited", visited.size()},
                   {"collisions", rec.collisions()},
                   {"captures", rec.captures()}};
    return res;
  }

 private:
  // The static world ([compare] map) recorded like this one (same seed and length) and scored
  // with the same reservoirs and protocol: its leak test CRs as rows, and the "moving obstacles
  // make it harder" claim against it. Which stretch of a recording is held out moves the CR far
  // more than the world does (docs/ch4.md), so the claim compares the CRs over all blocks where
  // the protocol cross-validates (protocol.cv_reservoirs > 0), else the held-out ones.
  void add_static_comparison(ExperimentResult& res, const RunContext& c, const Statistic& moving,
                             const Statistic& moving_cv, std::int64_t steps, const BlockProtocol& blocks, int n,
                             const std::string& why) const {
    Config still_cfg = c.config;
    const std::string still = c.config.string("compare.map");
    still_cfg.set("world.map", still);
    const auto geometry = load_geometry(still_cfg);
    const auto rec = record_run(still_cfg, geometry, data_seed(c, {kRecording}), steps);
    const auto labels = location_labels(geometry->spec());
    const ClassData data = make_class_data(
        sensor_inputs(rec, still_cfg.boolean("data.turn_input"), robot_from_config(still_cfg).max_turn_deg),
        class_indices(rec.location(), labels), labels, parse_relabel(still_cfg.string("targets.relabel")));
    const auto leak_spec = reservoir_from_config(still_cfg);
    const auto runs = compare_leak(leak_spec, data, blocks, n, c.seed, c.progress);
    std::vector<double> cr;
    for (const auto& r : runs.leak) cr.push_back(r.test_cr);
    const Statistic held = make_statistic(cr), all_blocks = make_statistic(runs.cv);
    auto row = make_row(id(), fmt::format("test CR in the static {} (leak {}, same length and reservoirs)", still,
                                          leak_spec.leak),
                        "%", held, c.config, "");
    note_if_notable(row, why);
    res.rows.push_back(row);
    if (all_blocks.n > 0) {
      res.rows.push_back(make_row(id(), fmt::format("test CR in the static {} over all {} blocks (cross-validated, "
                                                    "leak {}, first {} reservoirs)",
                                                    still, blocks.folds, leak_spec.leak, all_blocks.n),
                                  "%", all_blocks, c.config, ""));
      res.claims.push_back(moving_obstacles_claim(
          env_, moving_cv.mean, still, all_blocks.mean,
          fmt::format("cross-validated over all {} blocks, first {} reservoirs", blocks.folds, all_blocks.n)));
    } else {
      res.claims.push_back(moving_obstacles_claim(env_, moving.mean, still, held.mean,
                                                  fmt::format("held-out block, {} reservoirs", moving.n)));
    }
  }

  std::string env_;
};

}  // namespace

std::shared_ptr<const Experiment> make_location_s6() {
  return std::make_shared<LocationExperiment>("ch4.loc.S6", "S6");
}
std::shared_ptr<const Experiment> make_location_s6mov() {
  return std::make_shared<LocationExperiment>("ch4.loc.S6mov", "S6mov");
}
std::shared_ptr<const Experiment> make_location_s7() {
  return std::make_shared<LocationExperiment>("ch4.loc.S7", "S7");
}

}  // namespace rcnav::experiments::ch4
