#pragma once
// What an experiment returns: one row per thesis number, pass/fail lines for the thesis's
// qualitative claims, figures, and free-form details (kept in results.json).
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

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
  // The thesis's tolerance: 2 of its std where it gives one; otherwise 5 points for a
  // percentage and 20 % of its value for everything else (errors, NMSE, counts, steps).
  // nullopt when there is no thesis value.
  std::optional<double> tolerance() const;
  // True when |diff| exceeds the thesis's tolerance. rcnav's own spread plays no part: a noisy
  // result is no excuse for a mean far from the thesis's, and its interval is shown beside it.
  bool differs_notably() const;
  // rcnav's 95 % confidence interval for its mean (Student's t with n - 1 degrees of freedom);
  // nullopt for n < 2 or without a finite std.
  std::optional<std::pair<double, double>> confidence_interval() const;
};

// The 0.975 quantile of Student's t with `dof` >= 1 degrees of freedom (tabulated to 30, an
// expansion in 1/dof beyond, accurate to 1e-4 there).
double student_t_975(int dof);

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

  // Free-form details of the run (results.json "details"), a JSON object. Only declared here,
  // so that this header does not pull in nlohmann/json.hpp; sources that fill or read the
  // details include it.
  nlohmann::json& details();
  const nlohmann::json& details() const;

  ExperimentResult();
  ~ExperimentResult();
  ExperimentResult(const ExperimentResult& other);
  ExperimentResult& operator=(const ExperimentResult& other);
  ExperimentResult(ExperimentResult&& other) noexcept;
  ExperimentResult& operator=(ExperimentResult&& other) noexcept;

 private:
  std::unique_ptr<nlohmann::json> details_;
};

nlohmann::json to_json(const ResultRow& row);
ResultRow row_from_json(const nlohmann::json& j);
nlohmann::json to_json(const ExperimentResult& result);
ExperimentResult result_from_json(const nlohmann::json& j);

// CSV with the header experiment,metric,unit,thesis,rcnav_mean,rcnav_std,n,diff,ci95_low,
// ci95_high,tolerance,differs
std::string csv_header();
std::string to_csv_line(const ResultRow& row);
// The REPORT's line above an experiment's table saying what was revised on its own data
// ("" when `calibration` is empty).
std::string calibration_note(const std::string& calibration);
// Markdown table of rows (thesis vs rcnav with the difference, flagged when notable).
std::string to_markdown_table(const std::vector<ResultRow>& rows);

}  // namespace rcnav::experiments
