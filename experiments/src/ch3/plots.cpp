#include "plots.hpp"

#include <algorithm>

namespace rcnav::experiments::ch3 {

std::vector<Segment> world_segments(const sims::MapSpec& map) {
  std::vector<Segment> out;
  const auto add = [&](const sims::Shape& shape, const char* color, double width) {
    for (const auto& s : shape.segments()) out.push_back({s.a.x, s.a.y, s.b.x, s.b.y, color, width});
  };
  for (const auto& w : map.walls) add(w.shape, "#345", 1.5);
  for (const auto& o : map.objects) add(o.shape, o.colour == sims::Colour::Red ? "#d22" : "#345", 1.5);
  for (const auto& t : map.targets) add(t.shape, "#c90", 1.5);
  return out;
}

std::vector<Segment> vertical_lines(const std::vector<double>& xs, double y0, double y1) {
  std::vector<Segment> out;
  for (double x : xs) out.push_back({x, y0, x, y1, "#999", 1.0});
  return out;
}

Series path_series(const sims::Recording& rec, std::size_t begin, std::size_t end, std::size_t stride,
                   std::string label, std::string color) {
  Series s;
  s.label = std::move(label);
  s.color = std::move(color);
  end = std::min(end, rec.size());
  stride = std::max<std::size_t>(stride, 1);
  for (std::size_t t = begin; t < end; t += stride) {
    s.x.push_back(rec.pose()[3 * t]);
    s.y.push_back(rec.pose()[3 * t + 1]);
  }
  if (end > begin && (end - 1 - begin) % stride != 0) {
    s.x.push_back(rec.pose()[3 * (end - 1)]);
    s.y.push_back(rec.pose()[3 * (end - 1) + 1]);
  }
  return s;
}

std::vector<Series> behaviour_paths(const sims::Recording& rec, std::size_t stride) {
  std::vector<Series> out;
  bool seen[2] = {false, false};
  std::size_t begin = 0;
  for (std::size_t t = 1; t <= rec.size(); ++t) {
    if (t < rec.size() && rec.behaviour()[t] == rec.behaviour()[begin]) continue;
    const int b = rec.behaviour()[begin] > 0.5 ? 1 : 0;
    // Each period starts at the last point of the one before, so the path has no gaps.
    const std::size_t from = begin > 0 ? begin - 1 : 0;
    out.push_back(path_series(rec, from, t, stride, seen[b] ? "" : (b ? "TS" : "EE"), b ? "#aaa" : "#000"));
    seen[b] = true;
    begin = t;
  }
  return out;
}

}  // namespace rcnav::experiments::ch3
