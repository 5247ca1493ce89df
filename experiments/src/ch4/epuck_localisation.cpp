// ch4.loc.E2, ch4.room.E2, ch4.loc.E3, ch4.room.E3: location (E2: the 30 labelled points; E3:
// 34 locations) and room (4 rooms; E3: 3 rooms + the corridor) detection with the simulated
// e-puck 2 in E2 and rcnav's real e-puck stand-in in E3 (thesis Sec. 4.4.3, 4.4.5; Tables 4.5
// and 4.6; Tables 4.7 and 4.8; Figs. 4.13-4.16). One recorded run of the data controller
// (epuck_data.hpp: the waypoint follower in E2, the wall follower in E3); per random
// reservoir, the same random weights are run once without leak (alpha = 1, "no") and once
// with the three neural pools of the config ("yes(3)").
// Split (unspecified in the thesis except E3 rooms, 7/8 train): contiguous blocks, the last one
// held out for testing; the first protocol.cv_reservoirs pooled reservoirs are also scored on
// every block.
#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/protocol.hpp"
#include "common/classification_task.hpp"
#include "common/epuck_recording.hpp"
#include "rcnav/experiments/registry.hpp"
#include "common/figures.hpp"
#include "common/sinar_recording.hpp"
#include "rcnav/experiments/configs.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"

namespace rcnav::experiments::ch4 {
namespace {

enum class Target { Locations, Rooms };

// The thesis's single-run figures: one for the reservoir without leak (empty: none) and one
// for the pooled reservoir, e.g. "Fig. 4.13(a)", "Fig. 4.13(b)".
struct Figures {
  std::string plain, leak;
};

// "Fig. 4.13(b)" -> "fig4_13b"
std::string figure_file_stem(const std::string& figure) {
  std::string out = "fig";
  for (char ch : figure.substr(figure.find(' ') + 1))
    if (ch == '.') out += '_';
    else if (ch != '(' && ch != ')') out += ch;
  return out;
}

std::string pools_text(const engine::ReservoirSpec& spec) {
  std::string rates;
  for (const auto& p : spec.pools) rates += (rates.empty() ? "" : "/") + fmt::format("{}", p.rate);
  return spec.pools.empty() ? fmt::format("leak {}", spec.leak) : fmt::format("{} pools, leak {}", spec.pools.size(), rates);
}

class EpuckLocalisation final : public CatalogueExperiment {
 public:
  EpuckLocalisation(std::string id, Target target, Figures figures, std::string why)
      : CatalogueExperiment(std::move(id)), target_(target), figures_(std::move(figures)), why_(std::move(why)) {}

  ExperimentResult run(const RunContext& c) const override {
    const Config& cfg = c.config;
    const auto leak_spec = reservoir_from_config(cfg);
    const int n = reservoir_count(c);
    const auto blocks = block_protocol(cfg, n);
    const int folds = blocks.folds, cv_n = blocks.cv_reservoirs;
    const auto steps = cfg.integer_in("data.steps", 1, 100'000'000);
    const auto run = record_epuck_run(cfg, data_seed(c, {kRecording}), steps);
    const auto& rec = run.recording;
    const bool rooms = target_ == Target::Rooms;
    const auto labels = rooms ? room_labels(run.world.map()) : location_labels(run.world.map());
    if (labels.empty())
      throw InvalidArgument("world.map: '" + cfg.string("world.map") + "' defines no " +
                            (rooms ? "[[room]]" : "[[location]]"));
    const auto& per_step = rooms ? rec.room() : rec.location();
    const ClassData data =
        make_class_data(run.inputs, class_indices(per_step, labels), labels, parse_relabel(cfg.string("targets.relabel")));
    const auto runs = compare_leak(leak_spec, data, blocks, n, c.seed, c.progress);

    ExperimentResult res;
    const std::string env = cfg.string("world.map");
    const std::string pooled = pools_text(leak_spec);
    const Statistic no = add_cr_rows(res, id(), runs.plain, "leak no", cfg, rooms ? "" : "noleak", why_);
    const std::string yes_tag = fmt::format("leak yes({}), {}", std::max<std::size_t>(leak_spec.pools.size(), 1), pooled);
    const Statistic yes = add_cr_rows(res, id(), runs.leak, yes_tag, cfg, "leak", why_);
    if (cv_n > 0) {
      auto row = make_row(id(), fmt::format("test CR over all {} blocks (cross-validated, {}, first {} reservoirs)", folds,
                                           pooled, cv_n),
                          "%", make_statistic(runs.cv), cfg, "thesis.test_cr_leak", "thesis.test_std_leak");
      note_if_notable(row, why_);
      res.rows.push_back(row);
    }
    if (rooms) add_room_rows(res, runs, labels, cfg);
    for (const bool leaky : {false, true}) {
      const std::string& figure = leaky ? figures_.leak : figures_.plain;
      if (figure.empty()) continue;
      const auto& o = (leaky ? runs.leak : runs.plain)[0];
      auto row = make_row(id(), fmt::format("single-run test CR ({}, {})", figure, leaky ? pooled : "leak no"), "%",
                          {o.test_cr, NAN, 1}, cfg, leaky ? "thesis.single_run_cr_leak" : "thesis.single_run_cr_noleak");
      note_if_notable(row, why_);
      res.rows.push_back(row);
      const auto& f = o.folds.back();
      const auto truth = true_labels(data.eval, labels, f.test.begin, f.test.end);
      const auto pred = predicted_labels(o.last_outputs, labels);
      const std::string what = rooms ? "room" : "location";
      const std::string file = figure_file_stem(figure) + "_" + what + "s_" + env + ".svg";
      label_time_plot(fmt::format("{}: {} detection in {} (test, reservoir 0, {}: {:.1f} %)", figure, what, env,
                                  leaky ? pooled : "no leak", o.test_cr),
                      what, truth, pred, leak_spec.downsample, f.test.begin)
          .save((c.out_dir / file).string());
      res.figures.push_back({file, figure + ": actual (grey) vs predicted " + what + " (black; red = wrong), " +
                                       (leaky ? pooled : "no leak")});
      if (rooms && leaky) add_transition_claim(res, per_step, truth, pred, f.test.begin, cfg);
    }
    if (!rooms)
      res.claims.push_back({"leak pools help location detection (" + env + ")", yes.mean > no.mean,
                            fmt::format("test CR {:.1f} % with {} vs {:.1f} % without leak ({} reservoir{})", yes.mean,
                                        pooled, no.mean, yes.n, yes.n == 1 ? "" : "s")});

    std::vector<double> per_reservoir;
    for (const auto& o : runs.leak) per_reservoir.push_back(o.test_cr);
    res.details() = {{"steps", steps},
                   {"inputs", data.inputs.cols()},
                   {rooms ? "room_steps" : "location_steps", steps_per_class(data)},
                   {"run", run.stats},
                   {"test_cr_per_reservoir", per_reservoir}};
    return res;
  }

 private:
  // Table 4.8: the per-room true-positive rates (2.27) of the pooled reservoirs on the held-out
  // block (a room the block does not visit gives no rate: n = 0) and, where cross-validated,
  // over all blocks.
  void add_room_rows(ExperimentResult& res, const LeakComparison& runs, const std::vector<int>& labels,
                     const Config& cfg) const {
    const auto thesis_tp = cfg.has("thesis.room_tp") ? cfg.numbers("thesis.room_tp") : std::vector<double>{};
    std::vector<VectorXd> held_out;
    for (const auto& o : runs.leak) held_out.push_back(o.test_tp);
    add_tp_rows(res, id(), held_out, labels, "test TP room ", "", thesis_tp, cfg, why_);
    if (!runs.cv_tp.empty())
      add_tp_rows(res, id(), runs.cv_tp, labels, "test TP room ", " (all blocks, cross-validated)", thesis_tp, cfg, why_);
  }

  // The thesis: "most of [the mispredictions] are at the transitions between rooms". Passes
  // when more than half of the wrong test steps lie within scoring.transition_window steps of
  // a true room change and the errors gather there: a larger share of the wrong steps than of
  // all test steps lies in those windows.
  void add_transition_claim(ExperimentResult& res, const std::vector<int>& rooms, const std::vector<int>& truth,
                            const std::vector<int>& pred, Index begin, const Config& cfg) const {
    const long window = static_cast<long>(cfg.integer_in("scoring.transition_window", 1, 1'000'000));
    const auto near = steps_to_label_change(rooms);
    std::size_t wrong = 0, wrong_near = 0, all_near = 0;
    for (std::size_t t = 0; t < truth.size(); ++t) {
      const bool is_near = near[static_cast<std::size_t>(begin) + t] <= window;
      all_near += is_near;
      if (pred[t] != truth[t]) ++wrong, wrong_near += is_near;
    }
    const double share = wrong > 0 ? 100.0 * static_cast<double>(wrong_near) / static_cast<double>(wrong) : 0.0;
    const double base = truth.empty() ? 0.0 : 100.0 * static_cast<double>(all_near) / static_cast<double>(truth.size());
    res.claims.push_back({"most room errors fall at room transitions (" + cfg.string("world.map") + ")", wrong == 0 || (2 * wrong_near > wrong && share > base),
                          wrong == 0 ? std::string("no wrong test step (reservoir 0)") : fmt::format("{:.1f} % of the {} wrong test steps lie within {} steps of a room change, "
                                      "where {:.1f} % of all test steps lie (reservoir 0)",
                                      share, wrong, window, base)});
  }

  Target target_;
  Figures figures_;
  std::string why_;
};

}  // namespace

constexpr const char* kWhyE2 =
    "our E2 map (rooms, doors, the 30 points and their paths) and the waypoint speeds are re-creations of a "
    "figure the thesis does not publish";
constexpr const char* kWhyE3 =
    "our E3 map (rooms, corridor, the 34 location centres) and wall follower re-create a figure and a controller "
    "the thesis does not publish, and rcnav's real e-puck is a simulated stand-in for the robot";

std::shared_ptr<const Experiment> make_location_e2() {
  return std::make_shared<EpuckLocalisation>("ch4.loc.E2", Target::Locations, Figures{"Fig. 4.13(a)", "Fig. 4.13(b)"},
                                             kWhyE2);
}
std::shared_ptr<const Experiment> make_location_e3() {
  return std::make_shared<EpuckLocalisation>("ch4.loc.E3", Target::Locations, Figures{"", "Fig. 4.14"}, kWhyE3);
}
std::shared_ptr<const Experiment> make_room_e2() {
  return std::make_shared<EpuckLocalisation>("ch4.room.E2", Target::Rooms, Figures{"", "Fig. 4.15"}, kWhyE2);
}
std::shared_ptr<const Experiment> make_room_e3() {
  return std::make_shared<EpuckLocalisation>("ch4.room.E3", Target::Rooms, Figures{"", "Fig. 4.16"}, kWhyE3);
}

}  // namespace rcnav::experiments::ch4
