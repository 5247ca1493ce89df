// ch4.kidnap.S6: the S6 location detector (ch4.loc.S6 settings, trained on a run without
// kidnapping) in a new test run where the robot is teleported at given steps to the centre of
// given locations, keeping its heading (Sec. 4.4.5.4, Fig. 4.17). Measured per kidnapping: the
// steps and the locations the robot passes until the prediction is correct again (for
// kidnap.confirm_steps consecutive steps), and the sequence of predicted locations meanwhile.
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/protocol.hpp"
#include "common/classification_task.hpp"
#include "rcnav/experiments/registry.hpp"
#include "common/figures.hpp"
#include "common/sinar_recording.hpp"
#include "ch4/kidnap_recovery.hpp"
#include "rcnav/engine/classification.hpp"
#include "rcnav/engine/esn.hpp"
#include "rcnav/experiments/configs.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"

namespace rcnav::experiments::ch4 {
namespace {

class KidnapS6 final : public CatalogueExperiment {
 public:
  KidnapS6() : CatalogueExperiment("ch4.kidnap.S6") {}

  ExperimentResult run(const RunContext& c) const override {
    const Config& cfg = c.config;
    const auto spec0 = reservoir_from_config(cfg);
    const int n = reservoir_count(c);
    const auto at = cfg.integers("kidnap.at");
    const auto to = cfg.integers("kidnap.to");
    const auto thesis_passed = cfg.numbers("thesis.locations_passed");
    const long confirm = static_cast<long>(cfg.integer_in("kidnap.confirm_steps", 1, 1'000'000));
    const auto test_steps = cfg.integer_in("kidnap.test_steps", 1, 100'000'000);
    if (at.size() != to.size() || at.empty())
      throw InvalidArgument("kidnap.at and kidnap.to must be non-empty lists of equal length");
    for (std::size_t i = 0; i < at.size(); ++i) {
      if (at[i] < 1 || at[i] >= test_steps || (i > 0 && at[i] <= at[i - 1]))
        throw InvalidArgument(fmt::format("kidnap.at: {} must increase within [1, kidnap.test_steps = {})", at[i],
                                          test_steps));
    }
    const auto geometry = load_geometry(cfg);
    const auto& map = geometry->spec();
    for (auto label : to)
      if (geometry->location_index(static_cast<int>(label)) < 0)
        throw InvalidArgument(fmt::format("kidnap.to: location {} is not in map {}", label, map.name));

    // Training data: a run without kidnapping; test data: another run with the teleports.
    const bool turn = cfg.boolean("data.turn_input");
    const double max_turn = robot_from_config(cfg).max_turn_deg;
    const auto labels = location_labels(map);
    const auto train_rec = record_run(cfg, geometry, data_seed(c, {kRecording}),
                                      cfg.integer_in("data.steps", 1, 100'000'000));
    const ClassData train = make_class_data(sensor_inputs(train_rec, turn, max_turn),
                                            class_indices(train_rec.location(), labels), labels,
                                            parse_relabel(cfg.string("targets.relabel")));
    std::vector<int> from(at.size(), 0);
    const auto test_rec = record_run(cfg, geometry, data_seed(c, {kSecondRecording}), test_steps,
                                     [&](std::int64_t t, sims::RobotSim& robot) {
                                       for (std::size_t i = 0; i < at.size(); ++i) {
                                         if (t != at[i]) continue;
                                         from[i] = geometry->location_at(robot.pose().position());
                                         const auto& loc = map.locations[static_cast<std::size_t>(
                                             geometry->location_index(static_cast<int>(to[i])))];
                                         robot.teleport({loc.at.x, loc.at.y, robot.pose().heading});
                                       }
                                     });
    const MatrixXd test_inputs = sensor_inputs(test_rec, turn, max_turn);
    const std::vector<int>& truth = test_rec.location();

    std::vector<std::vector<Recovery>> rec(static_cast<std::size_t>(n));
    std::vector<std::vector<int>> pred0;
    std::vector<double> test_cr(static_cast<std::size_t>(n), NAN);
    for_each_reservoir(n, c.progress, [&](int r) {
      auto spec = spec0;
      spec.seed = reservoir_seed(c.seed, r);
      const auto esn = engine::Esn::generate(spec, train.inputs.cols(), train.eval.cols());
      const engine::HarvestedSeries s = engine::harvest_series(esn, train.inputs);
      const MatrixXd y_rr = engine::downsample(spec, train.train);
      const Index warm = std::min<Index>(spec.warmup, s.z.rows() - 1);
      kernels::GramAccumulator gram(s.z.cols(), y_rr.cols());
      gram.add(s.z.bottomRows(s.z.rows() - warm), y_rr.bottomRows(s.z.rows() - warm));
      const auto readout = engine::solve_readout(esn, gram);
      const engine::HarvestedSeries test = engine::harvest_series(esn, test_inputs);
      const auto pred = predicted_labels(engine::upsample(spec, readout.predict_rows(test.z), test.length), labels);
      long correct = 0;
      for (std::size_t t = 0; t < pred.size(); ++t) correct += pred[t] == truth[t];
      test_cr[static_cast<std::size_t>(r)] = 100.0 * static_cast<double>(correct) / static_cast<double>(pred.size());
      auto& out = rec[static_cast<std::size_t>(r)];
      for (std::size_t i = 0; i < at.size(); ++i) {
        const long until = i + 1 < at.size() ? at[i + 1] : static_cast<long>(test_steps);
        out.push_back(recovery(truth, pred, at[i], until, confirm));
      }
      if (r == 0) pred0 = {pred};
    });

    ExperimentResult res;
    res.rows.push_back(make_row(id(), "test CR of the kidnapping run", "%", make_statistic(test_cr), cfg, ""));
    nlohmann::json kidnaps = nlohmann::json::array();
    for (std::size_t i = 0; i < at.size(); ++i) {
      std::vector<double> steps, passed, recovered;
      for (const auto& r : rec) {
        recovered.push_back(r[i].steps >= 0 ? 100.0 : 0.0);
        if (r[i].steps >= 0) steps.push_back(static_cast<double>(r[i].steps));
        if (r[i].steps >= 0) passed.push_back(static_cast<double>(locations_passed(r[i])));
      }
      const std::string tag = fmt::format("kidnap {} ({} -> {} at step {})", i + 1, from[i], to[i], at[i]);
      res.rows.push_back(make_row(id(), tag + ": runs recovered", "%", make_statistic(recovered), cfg, ""));
      res.rows.push_back(make_row(id(), tag + ": steps until correct", "steps", make_statistic(steps), cfg, ""));
      auto row = make_row(id(), tag + ": locations passed before correct", "locations", make_statistic(passed), cfg, "");
      if (i < thesis_passed.size()) row.thesis = thesis_passed[i];
      res.rows.push_back(row);
      const auto& r0 = rec[0][i];
      kidnaps.push_back({{"step", at[i]},
                         {"from", from[i]},
                         {"to", to[i]},
                         {"steps_until_correct", r0.steps},
                         {"true_locations", r0.passed},
                         {"predicted_locations", r0.predicted}});
      // Fig. 4.17: the path after the kidnap, until some steps after the recovery.
      const long end = std::min<long>(r0.end + cfg.integer_in("kidnap.plot_after", 0, 1'000'000),
                                      i + 1 < at.size() ? at[i + 1] : static_cast<long>(test_steps));
      const std::string file = fmt::format("fig4_17_kidnap_{}.svg", i + 1);
      occupancy_plot(fmt::format("Fig. 4.17({}): kidnapped {} -> {} at step {}", static_cast<char>('a' + i), from[i],
                                 to[i], at[i]),
                     map, test_rec, truth, pred0[0], static_cast<std::size_t>(at[i]), static_cast<std::size_t>(end),
                     std::max(1, spec0.downsample / 5))
          .save((c.out_dir / file).string());
      res.figures.push_back({file, fmt::format("Fig. 4.17({}): occupancy grid after kidnap {}", static_cast<char>('a' + i), i + 1)});
    }
    // Reservoir 0's kidnap episodes end at their recovery; its other error runs are the yardstick.
    std::vector<long> kidnap_at(at.begin(), at.end()), episode_ends, kidnap_steps;
    for (const auto& r : rec[0]) episode_ends.push_back(r.end), kidnap_steps.push_back(r.steps);
    const auto ordinary = ordinary_recovery_steps(truth, pred0[0], kidnap_at, episode_ends, confirm);
    res.claims.push_back(kidnap_recovery_claim(kidnap_steps, ordinary, confirm));
    res.details() = {{"kidnaps_reservoir0", kidnaps}, {"test_steps", test_steps}};
    return res;
  }
};

}  // namespace

std::shared_ptr<const Experiment> make_kidnap_s6() { return std::make_shared<KidnapS6>(); }

}  // namespace rcnav::experiments::ch4
