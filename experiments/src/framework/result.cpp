#include "rcnav/experiments/result.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace rcnav::experiments {

std::optional<double> ResultRow::diff() const {
  if (!thesis || !std::isfinite(rcnav_mean)) return std::nullopt;
  return rcnav_mean - *thesis;
}

bool ResultRow::differs_notably() const {
  const auto d = diff();
  if (!d) return false;
  // The thesis's spread, or what chance alone could move rcnav's mean by (2 standard errors
  // of it), whichever is larger. Not 2 std of rcnav's runs: a wildly varying result (e.g.
  // free-run pose NMSE 4.4 +- 6.4 over 30 reservoirs) would otherwise hide any difference.
  const double thesis_spread = thesis_std ? 2.0 * *thesis_std : unit == "%" ? 5.0 : 0.1 * std::abs(*thesis);
  const double chance = std::isfinite(rcnav_std) && n > 1 ? 2.0 * rcnav_std / std::sqrt(static_cast<double>(n)) : 0.0;
  return std::abs(*d) > std::max(thesis_spread, chance);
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
  return {{"experiment", r.experiment}, {"metric", r.metric}, {"unit", r.unit},
          {"thesis", optional_number(r.thesis)}, {"thesis_std", optional_number(r.thesis_std)},
          {"rcnav_mean", number_or_null(r.rcnav_mean)}, {"rcnav_std", number_or_null(r.rcnav_std)},
          {"n", r.n}, {"diff", optional_number(r.diff())}, {"notable", r.differs_notably()},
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
  return {{"rows", rows}, {"claims", claims}, {"figures", figures}, {"details", result.details}};
}

ExperimentResult result_from_json(const nlohmann::json& j) {
  ExperimentResult r;
  for (const auto& row : j.value("rows", nlohmann::json::array())) r.rows.push_back(row_from_json(row));
  for (const auto& c : j.value("claims", nlohmann::json::array()))
    r.claims.push_back({c.value("claim", ""), c.value("passed", false), c.value("evidence", "")});
  for (const auto& f : j.value("figures", nlohmann::json::array()))
    r.figures.push_back({f.value("file", ""), f.value("caption", "")});
  r.details = j.value("details", nlohmann::json::object());
  return r;
}

std::string csv_header() { return "experiment,metric,unit,thesis,rcnav_mean,rcnav_std,n,diff"; }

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
  return fmt::format("{},{},{},{},{},{},{},{}", csv_field(r.experiment), csv_field(r.metric),
                     csv_field(r.unit), plain(r.thesis), plain(r.rcnav_mean), plain(r.rcnav_std),
                     r.n, plain(r.diff()));
}

std::string to_markdown_table(const std::vector<ResultRow>& rows) {
  std::string out = "| metric | unit | thesis | rcnav (mean ± std) | n | diff | |\n|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    std::string thesis = r.thesis ? plain(*r.thesis) : "–";
    if (r.thesis_std) thesis += " ± " + plain(*r.thesis_std);
    std::string ours = plain(r.rcnav_mean);
    if (std::isfinite(r.rcnav_std)) ours += " ± " + plain(r.rcnav_std);
    const auto d = r.diff();
    std::string flag = r.differs_notably() ? "**differs**" : "";
    if (!r.note.empty()) flag += (flag.empty() ? "" : ": ") + r.note;
    out += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", r.metric, r.unit, thesis, ours, r.n,
                       d ? fmt::format("{:+.4g}", *d) : "–", flag);
  }
  return out;
}

}  // namespace rcnav::experiments
