// ch4.loc.noact: the location detector of ch4.loc.S6 (Table 4.5 SINAR column, leak alpha_1)
// with and without its actuator input (the applied direction adjustment), the ablation of
// Sec. 4.4.5.2: "experiments only considering distance sensors as input, by removing actuator
// feedback, result in similar performance". One recording (ch4.loc.S6's config, its own seed:
// the held-out test CR of a recording varies far more than the pair compared here); per seed, one
// network on the 17 distance sensors + the turn (n_i = 18) and one on the sensors alone
// (n_i = 17). "Similar" is rcnav's reading: test CRs within 5 points (the report's tolerance
// where the thesis gives no spread). Other worlds: --set world.map=S7 (with its ridge).
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/protocol.hpp"
#include "common/classification_task.hpp"
#include "rcnav/experiments/registry.hpp"
#include "common/sinar_recording.hpp"
#include "rcnav/experiments/configs.hpp"
#include "rcnav/kernels/random.hpp"

namespace rcnav::experiments::ch4 {
namespace {

constexpr double kSimilarPoints = 5.0;

class NoActuatorAblation final : public CatalogueExperiment {
 public:
  NoActuatorAblation() : CatalogueExperiment("ch4.loc.noact") {}

  ExperimentResult run(const RunContext& c) const override {
    const Config& cfg = c.config;
    const auto spec0 = reservoir_from_config(cfg);
    const int folds = static_cast<int>(cfg.integer_in("protocol.folds", 2, 1000));
    const int first_fold = cfg.boolean("protocol.cross_validate") ? 0 : folds - 1;
    const int n = reservoir_count(c);
    const auto geometry = load_geometry(cfg);
    const auto steps = cfg.integer_in("data.steps", 1, 100'000'000);
    const auto rec = record_run(cfg, geometry, data_seed(c, {kRecording}), steps);
    const auto labels = location_labels(geometry->spec());
    const auto classes = class_indices(rec.location(), labels);
    const Relabel relabel = parse_relabel(cfg.string("targets.relabel"));
    MatrixXd with_turn = sensor_inputs(rec, true, robot_from_config(cfg).max_turn_deg);
    MatrixXd sensors_only = with_turn.leftCols(with_turn.cols() - 1);
    const ClassData with = make_class_data(std::move(with_turn), classes, labels, relabel);
    const ClassData without = make_class_data(std::move(sensors_only), classes, labels, relabel);

    std::vector<ClassificationOutcome> a(static_cast<std::size_t>(n)), b(static_cast<std::size_t>(n));
    for_each_reservoir(2 * n, c.progress, [&](int task) {
      const int r = task / 2;
      auto spec = spec0;
      spec.seed = reservoir_seed(c.seed, r);
      auto& slot = task % 2 == 0 ? a : b;
      slot[static_cast<std::size_t>(r)] = run_classification(spec, task % 2 == 0 ? with : without, folds, first_fold);
    });

    ExperimentResult res;
    const std::string why = "our map and data controller are re-creations of figures and a controller the thesis "
                            "does not publish";
    const Statistic yes = add_cr_rows(res, id(), a, fmt::format("sensors + actuator, n_i = {}, alpha = {}", with.inputs.cols(), spec0.leak),
                                 cfg, "leak", why);
    const Statistic no = add_cr_rows(res, id(), b, fmt::format("sensors only, n_i = {}, alpha = {}", without.inputs.cols(), spec0.leak),
                                cfg, "", why);
    res.claims.push_back({fmt::format("removing the actuator input gives similar performance (test CR within {:g} points)",
                                      kSimilarPoints),
                          std::fabs(yes.mean - no.mean) <= kSimilarPoints,
                          fmt::format("test CR {:.1f} % with the actuator input vs {:.1f} % without ({} reservoirs, {})",
                                      yes.mean, no.mean, yes.n, geometry->spec().name)});
    res.details() = {{"steps", steps}, {"locations", labels.size()}, {"world", geometry->spec().name}};
    return res;
  }
};

}  // namespace

std::shared_ptr<const Experiment> make_location_noact() { return std::make_shared<NoActuatorAblation>(); }

}  // namespace rcnav::experiments::ch4
