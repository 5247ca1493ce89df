#include "common/figures.hpp"

#include <algorithm>
#include <map>

namespace rcnav::experiments {

std::vector<Segment> wall_segments(const sims::MapSpec& spec) {
  std::vector<Segment> out;
  auto add = [&](const sims::Shape& shape) {
    for (const auto& s : shape.segments()) out.push_back({s.a.x, s.a.y, s.b.x, s.b.y, "#335", 1.5});
  };
  for (const auto& w : spec.walls) add(w.shape);
  for (const auto& o : spec.objects) add(o.shape);
  for (const auto& b : spec.blinkers) add(b.shape);
  return out;
}

SvgPlot label_time_plot(const std::string& title, const std::string& y_label, const std::vector<int>& truth,
                        const std::vector<int>& predicted, int stride, long first_step) {
  Series actual{"actual", {}, {}, "#999999", false};
  Series right{"predicted", {}, {}, "#000000", true};
  Series wrong{"mispredicted", {}, {}, "#d62728", true};
  const std::size_t n = std::min(truth.size(), predicted.size());
  for (std::size_t t = 0; t < n; t += static_cast<std::size_t>(std::max(1, stride))) {
    const double x = static_cast<double>(first_step) + static_cast<double>(t);
    actual.x.push_back(x);
    actual.y.push_back(truth[t]);
    auto& s = predicted[t] == truth[t] ? right : wrong;
    s.x.push_back(x);
    s.y.push_back(predicted[t]);
  }
  SvgPlot plot(title, "time step", y_label);
  plot.add(std::move(actual)).add(std::move(right));
  if (!wrong.x.empty()) plot.add(std::move(wrong));
  return plot;
}

SvgPlot occupancy_plot(const std::string& title, const sims::MapSpec& spec, const sims::Recording& rec,
                       const std::vector<int>& truth, const std::vector<int>& predicted, std::size_t begin,
                       std::size_t end, int stride) {
  std::map<int, sims::Vec2> centre;
  for (const auto& l : spec.locations) centre[l.label] = l.at;
  Series path{"true path", {}, {}, "#aaaaaa", false};
  Series right{"predicted (correct)", {}, {}, "#000000", true};
  Series wrong{"predicted (wrong)", {}, {}, "#d62728", true};
  end = std::min({end, rec.size(), truth.size(), predicted.size()});
  for (std::size_t t = begin; t < end; t += static_cast<std::size_t>(std::max(1, stride))) {
    const auto p = rec.pose_at(t);
    path.x.push_back(p.x);
    path.y.push_back(p.y);
    const auto it = centre.find(predicted[t]);
    if (it == centre.end()) continue;
    auto& s = predicted[t] == truth[t] ? right : wrong;
    s.x.push_back(it->second.x);
    s.y.push_back(it->second.y);
  }
  SvgPlot plot(title, "x", "y");
  plot.add_segments(wall_segments(spec)).equal_aspect();
  plot.add(std::move(path)).add(std::move(right));
  if (!wrong.x.empty()) plot.add(std::move(wrong));
  return plot;
}

}  // namespace rcnav::experiments
