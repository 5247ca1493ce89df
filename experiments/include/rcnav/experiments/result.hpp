#pragma once
// What an experiment returns: one row per thesis number, pass/fail lines for the thesis's
// qualitative claims, figures, and free-form details (kept in results.json).
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace rcnav::experiments {

// One reproduced number beside the thesis's. Percentages are percent values (89.2, not 0.892).
struct ResultRow {
  std::string experiment;            // e.g. "ch4.loc.S6"
  std::string metric;                // e.g. "test CR (leak 0.6)"
  std::string unit;                  // e.g. "%", "NMSE", "steps", "d.u."
  std::optional<double> thesis;      // the thesis's value (from the config), if it gives one
  std::optional<double> thesis_std;  // the thesis's spread, if it gives one
  double rcnav_mean = NAN;
  double rcnav_std = NAN;            // NaN when n == 1
  int n = 0;                         // random reservoirs or runs behind the mean
  std::string note;                  // e.g. why it differs

  std::optional<double> diff() const;  // rcnav_mean - thesis
  // True when |diff| exceeds both the thesis's spread (2 of its std; 5 units of a percentage
  // where it gives none; 10 % of the value where neither is known) and twice the standard
  // error of rcnav's mean (2 rcnav_std / sqrt(n)). False when there is no thesis value.
  bool differs_notably() const;
};

// A qualitative claim of the thesis, checked by the run.
struct Claim {
  std::string text;      // e.g. "more reservoir units give fewer collisions"
  bool passed = false;
  std::string evidence;  // the numbers behind the verdict
};

struct Figure {
  std::string file;      // relative to the experiment's output folder (e.g. "fig3_5.svg")
  std::string caption;   // e.g. "Fig. 3.5: trajectories in S1"
};

struct ExperimentResult {
  std::vector<ResultRow> rows;
  std::vector<Claim> claims;
  std::vector<Figure> figures;
  nlohmann::json details = nlohmann::json::object();
};

nlohmann::json to_json(const ResultRow& row);
ResultRow row_from_json(const nlohmann::json& j);
nlohmann::json to_json(const ExperimentResult& result);
ExperimentResult result_from_json(const nlohmann::json& j);

// CSV with the header experiment,metric,unit,thesis,rcnav_mean,rcnav_std,n,diff
std::string csv_header();
std::string to_csv_line(const ResultRow& row);
// Markdown table of rows (thesis vs rcnav with the difference, flagged when notable).
std::string to_markdown_table(const std::vector<ResultRow>& rows);

}  // namespace rcnav::experiments
