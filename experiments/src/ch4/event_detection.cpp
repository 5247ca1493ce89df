// ch4.event.sinar and ch4.event.epuck: event detection (Tables 4.2, 4.3; Fig. 4.4). One
// recorded run (SINAR explorer in S3, 126,000 steps; e-puck waypoint follower in E1, 120,000
// steps; event_data.hpp), 4 events, thresholded WTA (2.22) on Fisher-relabelled (2.24)
// targets, k-fold cross-validation over contiguous blocks, one statistic per random reservoir.
#include <chrono>
#include <cmath>

#include <nlohmann/json.hpp>
#include "common/claim_checks.hpp"
#include "common/protocol.hpp"
#include "common/classification_task.hpp"
#include "ch4/event_data.hpp"
#include "rcnav/experiments/registry.hpp"
#include "common/figures.hpp"
#include "rcnav/experiments/configs.hpp"
#include "rcnav/kernels/random.hpp"

namespace rcnav::experiments::ch4 {
namespace {

// Reservoir-rate samples either side of an event's start or end that count as its boundary
// (the labels are per original step): 2 samples = 40 steps at d_t = 20, a fifth of a 200-step
// SINAR event.
constexpr long kBoundarySamples = 2;

class EventDetection final : public CatalogueExperiment {
 public:
  EventDetection(std::string id, std::string env, std::string figure)
      : CatalogueExperiment(std::move(id)), env_(std::move(env)), figure_(std::move(figure)) {}

  ExperimentResult run(const RunContext& c) const override {
    const Config& cfg = c.config;
    const auto spec0 = reservoir_from_config(cfg);
    const int folds = static_cast<int>(cfg.integer_in("protocol.folds", 2, 1000));
    const int n = reservoir_count(c);
    const EventData ed = record_event_data(cfg, data_seed(c, {kRecording}));
    const auto& labels = ed.labels;
    const ClassData& data = ed.data;
    std::vector<ClassificationOutcome> outcome(static_cast<std::size_t>(n));
    for_each_reservoir(n, c.progress, [&](int r) {
      auto spec = spec0;
      spec.seed = reservoir_seed(c.seed, r);
      outcome[static_cast<std::size_t>(r)] = run_classification(spec, data, folds, 0);
    });

    ExperimentResult res;
    std::vector<double> train, test;
    std::vector<VectorXd> tp;
    for (const auto& o : outcome) {
      train.push_back(o.train_cr);
      test.push_back(o.test_cr);
      tp.push_back(o.test_tp);
    }
    const std::string why = "our " + env_ + " map, events and controller are re-creations of figures the thesis does not publish";
    auto row = make_row(id(), "train CR", "%", make_statistic(train), cfg, "thesis.train_cr");
    note_if_notable(row, why);
    res.rows.push_back(row);
    row = make_row(id(), "test CR", "%", make_statistic(test), cfg, "thesis.test_cr");
    note_if_notable(row, why);
    res.rows.push_back(row);
    add_tp_rows(res, id(), tp, labels, "test TP event ", "", cfg.numbers("thesis.event_tp"), cfg, why);
    // Fig. 4.4: the last fold of reservoir 0 (the thesis's single-run test plot).
    const auto& o0 = outcome[0];
    const auto& f = o0.folds.back();
    row = make_row(id(), "single-run test CR (Fig. 4.4)", "%", {o0.folds.back().test_cr, NAN, 1}, cfg,
                   "thesis.single_run_cr");
    note_if_notable(row, why);
    res.rows.push_back(row);
    const auto truth = true_labels(data.eval, labels, f.test.begin, f.test.end);
    const auto pred = predicted_labels(o0.last_outputs, labels);
    const std::string file = "fig4_4" + figure_ + "_events_" + env_ + ".svg";
    label_time_plot("Fig. 4.4(" + figure_ + "): event detection in " + env_ + " (test data, reservoir 0)",
                    "event (0 = none)", truth, pred, spec0.downsample, f.test.begin)
        .save((c.out_dir / file).string());
    res.figures.push_back({file, "Fig. 4.4(" + figure_ + "): actual (grey) vs predicted events (black, red = wrong)"});
    // The thesis: "most errors fall at the temporal boundaries (start and end) of events".
    res.claims.push_back(errors_gather_claim(
        "most event errors fall at the start and end of events (" + env_ + ", reservoir 0, last fold)",
        errors_near_changes(truth, pred, kBoundarySamples * spec0.downsample), "true event start or end", "steps"));

    res.details() = {{"steps", ed.steps},
                   {"event_steps", steps_per_class(data)},
                   {"run", ed.stats},
                   {"simulation_seconds", ed.simulation_seconds},
                   {"test_cr_per_reservoir", test}};
    return res;
  }

 private:
  std::string env_, figure_;
};

}  // namespace

std::shared_ptr<const Experiment> make_event_sinar() {
  return std::make_shared<EventDetection>("ch4.event.sinar", "S3", "a");
}
std::shared_ptr<const Experiment> make_event_epuck() {
  return std::make_shared<EventDetection>("ch4.event.epuck", "E1", "b");
}

}  // namespace rcnav::experiments::ch4
