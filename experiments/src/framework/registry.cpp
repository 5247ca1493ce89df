#include "rcnav/experiments/registry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <mutex>

#include "rcnav/experiments/configs.hpp"
#include "rcnav/kernels/error.hpp"

namespace rcnav::experiments {

const std::vector<CatalogueEntry>& catalogue() {
  // REPRODUCTION.md section 13, in thesis order.
  static const std::vector<CatalogueEntry> entries = {
      {"ch3.recna", 3, "RECNA: EE/TS behaviours from one reservoir; NMSE, captures, collisions vs n_r (Table 3.3)"},
      {"ch3.recna.S2gen", 3, "generalisation of the EE/TS behaviours to world S2"},
      {"ch3.recna.mlp", 3, "memoryless baseline (readout on raw inputs) failing in S1"},
      {"ch3.tmaze", 3, "T-maze A/B, 3/7 sensors, 1/5 % noise: % correct arm (Tables 3.5, 3.6)"},
      {"ch4.event.sinar", 4, "event detection in S3: CR and per-event TP (Table 4.3)"},
      {"ch4.event.epuck", 4, "event detection in E1 with the e-puck (Table 4.3)"},
      {"ch4.event.epuck.dtsweep", 4, "test CR vs downsampling d_t and n_r (Fig. 4.5)"},
      {"ch4.resample-vs-size", 4, "d_t vs reservoir size grid on the SINAR event task (Fig. 4.5 on S3)"},
      {"ch4.pose.S4", 4, "pose (x, y, heading) regression with output feedback in S4 (NMSE)"},
      {"ch4.pose.S5", 4, "pose regression in S5 (NMSE)"},
      {"ch4.loc.S6", 4, "location detection, 64 locations in S6, with/without leak (Table 4.7)"},
      {"ch4.loc.S6mov", 4, "location detection in S6 with 11 moving obstacles (Table 4.7)"},
      {"ch4.loc.S7", 4, "location detection, 29 locations in the symmetric S7 (Table 4.7)"},
      {"ch4.loc.E2", 4, "location detection, 30 locations in E2 with 3 leak pools (Table 4.7)"},
      {"ch4.loc.E3", 4, "location detection, 34 locations in E3 (real e-puck stand-in)"},
      {"ch4.loc.noact", 4, "location detection without actuator inputs"},
      {"ch4.room.E2", 4, "room detection in E2: CR and per-room TP (Table 4.8)"},
      {"ch4.room.E3", 4, "room detection in E3 (real e-puck stand-in, Table 4.8)"},
      {"ch4.kidnap.S6", 4, "recovery of the location prediction after kidnapping in S6 (Fig. 4.17)"},
      {"ch5.hrc.E4", 5, "hierarchical RC: localisation and navigation in E4"},
      {"ch5.hrc.E5", 5, "hierarchical RC: localisation and navigation in E5"},
      {"ch5.hrc.noprev", 5, "HRC without the previous-room input"},
      {"ch6.map.S4", 6, "generated map from pose in S4 (inverse model)"},
      {"ch6.map.S5", 6, "generated map from pose in S5"},
      {"ch6.map.S5loc", 6, "generated map from the location vector in S5"},
      {"ch6.map.S4color", 6, "map with and without self-predicted colour sensors in S4"},
      {"ch6.path.S4", 6, "full free-run prediction of pose and sensors in S4 (Table 6.2)"},
      {"ch6.faulttol.S5", 6, "pose error vs number of broken sensors, RC vs GRC"},
      {"ch7.sfa.S6", 7, "RC-SFA place cells in S6: Bayesian reconstruction error"},
      {"ch7.sfa.S6dyn", 7, "RC-SFA in S6 with moving obstacles"},
      {"ch7.sfa.E3", 7, "RC-SFA place cells in E3"},
      {"ch7.sfa-baseline.E3", 7, "SFA without a reservoir (time window + quadratic expansion) in E3"},
      {"ch7.noise.E3", 7, "reconstruction error vs test sensor noise in E3"},
      {"ch7.grid-scaling-sr.E3", 7, "error vs input scaling x spectral radius in E3"},
      {"ch7.leak.E3", 7, "error vs leak rate in E3"},
      {"ch7.tau.E3", 7, "effect of the wall-switching probability tau in E3"},
      {"appA.rl", 0, "RL with a reservoir: goals per 2,000 steps, left vs right"},
      {"appA.rl.nomem", 0, "RL without reservoir memory (Wrr = 0)"},
      {"appA.rl.braitenberg", 0, "Braitenberg vehicles as motor primitives"},
  };
  return entries;
}

namespace {
std::mutex g_mutex;
std::map<std::string, std::shared_ptr<const Experiment>>& registry() {
  static std::map<std::string, std::shared_ptr<const Experiment>> r;
  return r;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}
}  // namespace

CatalogueExperiment::CatalogueExperiment(std::string id) {
  const auto& all = catalogue();
  const auto it = std::find_if(all.begin(), all.end(), [&](const CatalogueEntry& e) { return e.id == id; });
  if (it == all.end()) throw InvalidArgument(fmt::format("experiment '{}' is not in the catalogue", id));
  entry_ = *it;
  (void)embedded_config(entry_.id);  // throws when the config is missing
}

std::string CatalogueExperiment::default_config() const { return std::string(embedded_config(entry_.id)); }

void register_experiment(std::shared_ptr<const Experiment> experiment) {
  std::lock_guard lock(g_mutex);
  registry()[experiment->id()] = std::move(experiment);
}

std::shared_ptr<const Experiment> find_experiment(const std::string& id) {
  std::lock_guard lock(g_mutex);
  auto it = registry().find(id);
  return it == registry().end() ? nullptr : it->second;
}

std::vector<std::shared_ptr<const Experiment>> registered_experiments() {
  std::vector<std::shared_ptr<const Experiment>> out;
  for (const auto& e : catalogue())
    if (auto x = find_experiment(e.id)) out.push_back(x);
  // Registered experiments outside the catalogue (tests, extensions) come last.
  std::lock_guard lock(g_mutex);
  for (const auto& [id, x] : registry())
    if (std::none_of(catalogue().begin(), catalogue().end(), [&](const auto& e) { return e.id == id; }))
      out.push_back(x);
  return out;
}

std::shared_ptr<const Experiment> require_experiment(const std::string& id) {
  if (auto x = find_experiment(id)) return x;
  for (const auto& e : catalogue())
    if (e.id == id) throw InvalidArgument(fmt::format("experiment '{}' is not implemented yet (see `rcnav list`)", id));
  std::string best;
  std::size_t best_d = 4;
  for (const auto& e : catalogue()) {
    const auto d = edit_distance(id, e.id);
    if (d < best_d) best_d = d, best = e.id;
  }
  throw InvalidArgument(best.empty()
                            ? fmt::format("unknown experiment ID '{}' (see `rcnav list`)", id)
                            : fmt::format("unknown experiment ID '{}'; did you mean '{}'?", id, best));
}

}  // namespace rcnav::experiments
