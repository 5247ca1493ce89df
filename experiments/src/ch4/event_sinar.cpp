// ch4.event.sinar: event detection in S3 (Tables 4.2, 4.3; Fig. 4.4). One 126,000-step run
// of the explorer, 4 events, thresholded WTA (2.22) on Fisher-relabelled (2.24) targets,
// k-fold cross-validation over contiguous blocks, one statistic per random reservoir.
#include <chrono>
#include <cmath>

#include "ch4/ch4_common.hpp"
#include "ch4/classification_task.hpp"
#include "ch4/experiments.hpp"
#include "ch4/figures.hpp"
#include "ch4/sinar_data.hpp"
#include "rcnav/experiments/configs.hpp"
#include "rcnav/kernels/random.hpp"

namespace rcnav::experiments::ch4 {
namespace {

class EventSinar final : public Experiment {
 public:
  std::string id() const override { return "ch4.event.sinar"; }
  int chapter() const override { return 4; }
  std::string measures() const override { return "event detection in S3: CR and per-event TP (Table 4.3)"; }
  std::string default_config() const override { return std::string(embedded_config(id())); }

  ExperimentResult run(const RunContext& c) const override {
    const Config& cfg = c.config;
    const auto spec0 = reservoir_from_config(cfg);
    const int folds = static_cast<int>(cfg.integer_in("protocol.folds", 1, 1000));
    const int n = reservoir_count(c);
    const auto geometry = load_geometry(cfg);
    const auto steps = cfg.integer_in("data.steps", 1, 100'000'000);
    const auto t0 = std::chrono::steady_clock::now();
    const auto rec = record_run(cfg, geometry, derive_seed(c.seed, {hash_name(id()), 1}), steps);
    const double sim_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    const auto labels = event_labels(geometry->spec());
    const ClassData data = make_class_data(sensor_inputs(rec, cfg.boolean("data.turn_input"), robot_from_config(cfg).max_turn_deg),
                                           class_indices(rec.event(), labels), labels,
                                           parse_relabel(cfg.string("targets.relabel")));
    std::vector<ClassificationOutcome> outcome(static_cast<std::size_t>(n));
    for_each_reservoir(n, c.progress, [&](int r) {
      auto spec = spec0;
      spec.seed = reservoir_seed(c.seed, r);
      outcome[static_cast<std::size_t>(r)] = run_classification(spec, data, folds, 0);
    });

    ExperimentResult res;
    std::vector<double> train, test;
    std::vector<std::vector<double>> tp(labels.size());
    for (const auto& o : outcome) {
      train.push_back(o.train_cr);
      test.push_back(o.test_cr);
      for (std::size_t e = 0; e < labels.size(); ++e) tp[e].push_back(o.test_tp(static_cast<Index>(e)));
    }
    const std::string why = "our S3 map, events and explorer are re-creations of figures the thesis does not publish";
    auto row = make_row(id(), "train CR", "%", stat_of(train), cfg, "thesis.train_cr");
    note_if_notable(row, why);
    res.rows.push_back(row);
    row = make_row(id(), "test CR", "%", stat_of(test), cfg, "thesis.test_cr");
    note_if_notable(row, why);
    res.rows.push_back(row);
    const auto thesis_tp = cfg.numbers("thesis.event_tp");
    for (std::size_t e = 0; e < labels.size(); ++e) {
      row = make_row(id(), "test TP event " + std::to_string(labels[e]), "%", stat_of(tp[e]), cfg, "");
      if (e < thesis_tp.size()) row.thesis = thesis_tp[e];
      note_if_notable(row, why);
      res.rows.push_back(row);
    }
    // Fig. 4.4: the last fold of reservoir 0 (the thesis's single-run test plot).
    const auto& o0 = outcome[0];
    const auto& f = o0.folds.back();
    row = make_row(id(), "single-run test CR (Fig. 4.4)", "%", {o0.folds.back().test_cr, NAN, 1}, cfg,
                   "thesis.single_run_cr");
    note_if_notable(row, why);
    res.rows.push_back(row);
    const auto truth = true_labels(data.eval, labels, f.test.begin, f.test.end);
    const auto pred = predicted_labels(o0.last_outputs, labels);
    label_time_plot("Fig. 4.4(a): event detection in S3 (test data, reservoir 0)", "event (0 = none)", truth, pred,
                    spec0.downsample, f.test.begin)
        .save((c.out_dir / "fig4_4_events.svg").string());
    res.figures.push_back({"fig4_4_events.svg", "Fig. 4.4(a): actual (grey) vs predicted events (black, red = wrong)"});

    nlohmann::json events = nlohmann::json::object();
    for (std::size_t e = 0; e < labels.size(); ++e)
      events[std::to_string(labels[e])] = (data.eval.col(static_cast<Index>(e)).array() > 0).count();
    res.details = {{"steps", steps},           {"event_steps", events},
                   {"collisions", rec.collisions()}, {"captures", rec.captures()},
                   {"simulation_seconds", sim_s}, {"test_cr_per_reservoir", test}};
    return res;
  }
};

}  // namespace

std::shared_ptr<const Experiment> make_event_sinar() { return std::make_shared<EventSinar>(); }

}  // namespace rcnav::experiments::ch4
