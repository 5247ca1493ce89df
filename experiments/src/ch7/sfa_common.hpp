#pragma once
// What the chapter 7 experiments share beyond the pipeline (rc_sfa.hpp): the settings from a
// config, and the place-field, heading and trajectory figures.
#include <string>
#include <utility>
#include <vector>

#include "ch7/rc_sfa.hpp"
#include "common/protocol.hpp"
#include "rcnav/experiments/config.hpp"
#include "rcnav/experiments/result.hpp"
#include "rcnav/sims/map.hpp"

namespace rcnav::experiments::ch7 {

// [reservoir], [sfa], [ica], [decoder] and protocol.train_fraction; the decoder grid spans the
// map (0..width, 0..height). Bad values -> InvalidArgument naming the key.
RcSfaSettings settings_from_config(const Config& cfg, const sims::MapSpec& map);

// A unit's mean activation on a grid of nx x ny cells (NaN where the robot never was).
std::vector<double> field_map(const MatrixXd& activations, Index unit, const MatrixXd& positions,
                              const engine::PlaceGridOptions& g, Index nx, Index ny);

// The field map of one unit as a heat map over the map's walls.
void field_figure(const std::string& title, const MatrixXd& activations, Index unit, const MatrixXd& positions,
                  const engine::PlaceGridOptions& g, Index nx, Index ny, const sims::MapSpec& map,
                  const std::string& path);

// The statistic of f(outcome) over the reservoirs' outcomes.
template <class F>
Statistic stat_over(const std::vector<RcSfaOutcome>& o, F f) {
  std::vector<double> v;
  for (const auto& x : o) v.push_back(f(x));
  return make_statistic(v);
}

// The rows both SFA-layer experiments report (S6 and E3): the decoding error of the SFA units
// (in `unit`), and the median place selectivity of the ICA and of the SFA units, whose
// statistics it returns (ICA, SFA) for the claims.
inline std::pair<Statistic, Statistic> add_sfa_and_selectivity_rows(ExperimentResult& res, const std::string& id,
                                         const std::vector<RcSfaOutcome>& o, const Config& cfg,
                                         const std::string& unit) {
  res.rows.push_back(make_row(id, "test position error (SFA units, Bayesian decoding)", unit,
                              stat_over(o, [](const auto& x) { return x.sfa_error; }), cfg, ""));
  const Statistic ica = stat_over(o, [](const auto& x) { return x.ica_selectivity; });
  const Statistic sfa = stat_over(o, [](const auto& x) { return x.sfa_selectivity; });
  res.rows.push_back(make_row(id, "median place selectivity of ICA units (fraction of visited cells above half range)",
                              "fraction", ica, cfg, ""));
  res.rows.push_back(make_row(id, "median place selectivity of SFA units", "fraction", sfa, cfg, ""));
  return {ica, sfa};
}

// Place-field figures of some units of one layer (units the layer lacks are skipped): files
// "<stem><k>_position.svg" in out_dir for unit index k - 1, titled "<figure>: <layer> unit <k>
// against position (test data<title_note>)" and captioned "<figure>: <layer> unit <k>
// <caption_tail>"; each is appended to `figures`.
struct UnitFieldFigures {
  std::string figure;        // "Fig. 7.4(b)"
  std::string layer;         // "SFA", "ICA"
  std::string stem;          // "fig7_4b_sfa"
  std::string title_note;    // "" or "; kurtosis order"
  std::string caption_tail;  // "against position", "(place field)"
};
void unit_field_figures(const UnitFieldFigures& what, const std::vector<Index>& units, const MatrixXd& activations,
                        const MatrixXd& positions, const engine::PlaceGridOptions& g, Index nx, Index ny,
                        const sims::MapSpec& map, const std::string& out_dir, std::vector<Figure>& figures);

// Fig. 7.7 / 7.8 / 7.11: true and decoded trajectories (map_path; none when empty), and x(t),
// y(t) with the Euclidean error (time_path). `unit` names the axis ("d.u.", "cm").
void trajectory_figures(const std::string& fig, const MatrixXd& decoded, const MatrixXd& truth, Index first_step,
                        const sims::MapSpec& map, const std::string& map_path, const std::string& time_path,
                        const std::string& unit = "d.u.");

}  // namespace rcnav::experiments::ch7
