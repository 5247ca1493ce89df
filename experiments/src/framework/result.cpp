#include "rcnav/experiments/result.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "rcnav/kernels/error.hpp"

namespace rcnav::experiments {

ExperimentResult::ExperimentResult() : details_(std::make_unique<nlohmann::json>(nlohmann::json::object())) {}
ExperimentResult::~ExperimentResult() = default;
ExperimentResult::ExperimentResult(const ExperimentResult& other)
    : rows(other.rows), claims(other.claims), figures(other.figures),
      details_(std::make_unique<nlohmann::json>(*other.details_)) {}
ExperimentResult& ExperimentResult::operator=(const ExperimentResult& other) {
  if (this != &other) *this = ExperimentResult(other);
  return *this;
}
// A moved-from result keeps an empty details object, so details() stays valid.
ExperimentResult::ExperimentResult(ExperimentResult&& other) noexcept
    : rows(std::move(other.rows)), claims(std::move(other.claims)), figures(std::move(other.figures)),
      details_(std::exchange(other.details_, std::make_unique<nlohmann::json>(nlohmann::json::object()))) {}
ExperimentResult& ExperimentResult::operator=(ExperimentResult&& other) noexcept {
  rows = std::move(other.rows);
  claims = std::move(other.claims);
  figures = std::move(other.figures);
  details_.swap(other.details_);
  return *this;
}
nlohmann::json& ExperimentResult::details() { return *details_; }
const nlohmann::json& ExperimentResult::details() const { return *details_; }

std::optional<double> ResultRow::diff() const {
  if (!thesis || !std::isfinite(rcnav_mean)) return std::nullopt;
  return rcnav_mean - *thesis;
}

std::optional<double> ResultRow::tolerance() const {
  if (!thesis) return std::nullopt;
  if (thesis_std) return 2.0 * *thesis_std;
  if (unit == "%") return 5.0;
  return 0.2 * std::abs(*thesis);
}

bool ResultRow::differs_notably() const {
  const auto d = diff();
  const auto tol = tolerance();
  return d && tol && std::abs(*d) > *tol;
}

double student_t_975(int dof) {
  if (dof < 1) throw InvalidArgument(fmt::format("student_t_975: {} degrees of freedom (needs >= 1)", dof));
  // t_{0.975, dof} for dof = 1..30 (standard tables).
  static constexpr double kTable[30] = {12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646, 2.3060,
                                        2.2622,  2.2281, 2.2010, 2.1788, 2.1604, 2.1448, 2.1314, 2.1199,
                                        2.1098,  2.1009, 2.0930, 2.0860, 2.0796, 2.0739, 2.0687, 2.0639,
                                        2.0595,  2.0555, 2.0518, 2.0484, 2.0452, 2.0423};
  if (dof <= 30) return kTable[dof - 1];
  // Cornish-Fisher expansion of t's quantile around the normal's z = 1.959964.
  const double z = 1.959963984540054, v = dof;
  const double z3 = z * z * z, z5 = z3 * z * z, z7 = z5 * z * z;
  return z + (z3 + z) / (4 * v) + (5 * z5 + 16 * z3 + 3 * z) / (96 * v * v) +
         (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * v * v * v);
}

std::optional<std::pair<double, double>> ResultRow::confidence_interval() const {
  if (n < 2 || !std::isfinite(rcnav_std) || !std::isfinite(rcnav_mean)) return std::nullopt;
  const double half = student_t_975(n - 1) * rcnav_std / std::sqrt(static_cast<double>(n));
  return std::pair{rcnav_mean - half, rcnav_mean + half};
}

namespace {
nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }
nlohmann::json optional_number(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); }
std::optional<double> read_optional(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || j.at(key).is_null()) return std::nullopt;
  return j.at(key).get<double>();
}
double read_number(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || j.at(key).is_null()) return NAN;
  return j.at(key).get<double>();
}
}  // namespace

nlohmann::json to_json(const ResultRow& r) {
  const auto ci = r.confidence_interval();
  return {{"experiment", r.experiment}, {"metric", r.metric}, {"unit", r.unit},
          {"thesis", optional_number(r.thesis)}, {"thesis_std", optional_number(r.thesis_std)},
          {"rcnav_mean", number_or_null(r.rcnav_mean)}, {"rcnav_std", number_or_null(r.rcnav_std)},
          {"n", r.n}, {"diff", optional_number(r.diff())}, {"tolerance", optional_number(r.tolerance())},
          {"ci95", ci ? nlohmann::json::array({ci->first, ci->second}) : nlohmann::json()},
          {"notable", r.differs_notably()},
          {"note", r.note}};
}

ResultRow row_from_json(const nlohmann::json& j) {
  ResultRow r;
  r.experiment = j.value("experiment", "");
  r.metric = j.value("metric", "");
  r.unit = j.value("unit", "");
  r.thesis = read_optional(j, "thesis");
  r.thesis_std = read_optional(j, "thesis_std");
  r.rcnav_mean = read_number(j, "rcnav_mean");
  r.rcnav_std = read_number(j, "rcnav_std");
  r.n = j.value("n", 0);
  r.note = j.value("note", "");
  return r;
}

nlohmann::json to_json(const ExperimentResult& result) {
  nlohmann::json rows = nlohmann::json::array(), claims = nlohmann::json::array(),
                 figures = nlohmann::json::array();
  for (const auto& r : result.rows) rows.push_back(to_json(r));
  for (const auto& c : result.claims)
    claims.push_back({{"claim", c.text}, {"passed", c.passed}, {"evidence", c.evidence}});
  for (const auto& f : result.figures) figures.push_back({{"file", f.file}, {"caption", f.caption}});
  return {{"rows", rows}, {"claims", claims}, {"figures", figures}, {"details", result.details()}};
}

ExperimentResult result_from_json(const nlohmann::json& j) {
  ExperimentResult r;
  for (const auto& row : j.value("rows", nlohmann::json::array())) r.rows.push_back(row_from_json(row));
  for (const auto& c : j.value("claims", nlohmann::json::array()))
    r.claims.push_back({c.value("claim", ""), c.value("passed", false), c.value("evidence", "")});
  for (const auto& f : j.value("figures", nlohmann::json::array()))
    r.figures.push_back({f.value("file", ""), f.value("caption", "")});
  r.details() = j.value("details", nlohmann::json::object());
  return r;
}

std::string csv_header() {
  return "experiment,metric,unit,thesis,rcnav_mean,rcnav_std,n,diff,ci95_low,ci95_high,tolerance,differs";
}

namespace {
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}
std::string plain(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : ""; }
std::string plain(const std::optional<double>& v) { return v ? plain(*v) : ""; }
}  // namespace

std::string to_csv_line(const ResultRow& r) {
  const auto ci = r.confidence_interval();
  return fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}", csv_field(r.experiment), csv_field(r.metric),
                     csv_field(r.unit), plain(r.thesis), plain(r.rcnav_mean), plain(r.rcnav_std),
                     r.n, plain(r.diff()), ci ? plain(ci->first) : "", ci ? plain(ci->second) : "",
                     plain(r.tolerance()), r.thesis ? (r.differs_notably() ? "yes" : "no") : "");
}

std::string calibration_note(const std::string& calibration) {
  if (calibration.empty()) return "";
  return "*Calibrated on this experiment's own data:* " + calibration + "\n\n";
}

std::string to_markdown_table(const std::vector<ResultRow>& rows) {
  std::string out =
      "| metric | unit | thesis | rcnav (mean ± std) | rcnav 95 % CI | n | diff | tolerance | |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    std::string thesis = r.thesis ? plain(*r.thesis) : "–";
    if (r.thesis_std) thesis += " ± " + plain(*r.thesis_std);
    std::string ours = plain(r.rcnav_mean);
    if (std::isfinite(r.rcnav_std)) ours += " ± " + plain(r.rcnav_std);
    const auto d = r.diff();
    const auto ci = r.confidence_interval();
    const std::string interval = ci ? fmt::format("[{}, {}]", plain(ci->first), plain(ci->second)) : "–";
    const auto tol = r.tolerance();
    // A reason is shown where the row differs (on an agreeing row it would mislead); a row
    // without a thesis value keeps its note, which says what the row is.
    std::string flag = r.differs_notably() ? "**differs**" : "";
    if ((r.differs_notably() || !r.thesis) && !r.note.empty()) flag += (flag.empty() ? "" : ": ") + r.note;
    out += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", r.metric, r.unit, thesis, ours,
                       interval, r.n, d ? fmt::format("{:+.4g}", *d) : "–", tol ? "± " + plain(*tol) : "–", flag);
  }
  return out;
}

}  // namespace rcnav::experiments
