#include "rcnav/sims/map.hpp"

#include <fmt/format.h>

#include <set>

#include "rcnav/kernels/error.hpp"

namespace rcnav::sims {

std::string_view unit_name(LengthUnit u) noexcept {
  switch (u) {
    case LengthUnit::DistanceUnit: return "du";
    case LengthUnit::Centimetre: return "cm";
    case LengthUnit::Metre: return "m";
  }
  return "du";
}

std::string_view policy_name(TargetPolicy p) noexcept {
  switch (p) {
    case TargetPolicy::RestoreOthers: return "restore_others";
    case TargetPolicy::OneRandom: return "one_random";
    case TargetPolicy::StayCaptured: return "stay_captured";
  }
  return "restore_others";
}

std::vector<Segment> Shape::segments() const {
  std::vector<Segment> out;
  const std::size_t n = points.size();
  if (n < 2) return out;
  for (std::size_t i = 0; i + 1 < n; ++i) out.push_back({points[i], points[i + 1]});
  if (closed && n > 2) out.push_back({points[n - 1], points[0]});
  return out;
}

Box Shape::bounds() const {
  Box b;
  for (Vec2 p : points) b.expand(p);
  return b;
}

bool Shape::contains(Vec2 p) const noexcept {
  return closed && points.size() >= 3 && point_in_polygon(p, points.data(), static_cast<int>(points.size()));
}

const RegionSpec* MapSpec::find_region(std::string_view region_name) const noexcept {
  for (const auto& r : regions)
    if (r.name == region_name) return &r;
  return nullptr;
}

void MapSpec::validate() const {
  const auto fail = [&](int line, const std::string& what) {
    throw InvalidArgument(fmt::format("{}:{}: {}", source.empty() ? name : source, line, what));
  };
  if (name.empty()) fail(0, "map has no name");
  if (!(width > 0 && height > 0)) fail(0, fmt::format("map '{}': size must be positive, got [{}, {}]", name, width, height));
  if (grid_cell < 0) fail(0, fmt::format("map '{}': grid_cell must be >= 0, got {}", name, grid_cell));
  if (walls.empty() && objects.empty() && targets.empty() && blinkers.empty() && movers.empty())
    fail(0, fmt::format("map '{}' is an empty world: it has no walls, targets or obstacles", name));
  const auto check_shape = [&](const Shape& s, int line, std::string_view what, bool closed) {
    const std::size_t need = closed || s.closed ? 3 : 2;
    if (closed && !s.closed) fail(line, fmt::format("{} must be a closed shape", what));
    if (s.points.size() < need) fail(line, fmt::format("{} needs at least {} points, got {}", what, need, s.points.size()));
  };
  for (const auto& w : walls) check_shape(w.shape, w.line, "[[wall]]", false);
  std::set<std::string> object_names;
  for (const auto& o : objects) {
    check_shape(o.shape, o.line, "[[object]]", false);
    if (!object_names.insert(o.name).second) fail(o.line, fmt::format("[[object]] name '{}' is used twice", o.name));
  }
  for (const auto& t : targets) check_shape(t.shape, t.line, "[[target]]", true);
  for (const auto& b : blinkers) {
    check_shape(b.shape, b.line, "[[blinker]]", true);
    if (!(b.on_min >= 1 && b.on_max >= b.on_min && b.off_min >= 1 && b.off_max >= b.off_min))
      fail(b.line, fmt::format("[[blinker]] '{}': on_steps/off_steps must satisfy 1 <= lo <= hi", b.name));
  }
  for (const auto& v : movers) {
    if (!(v.radius > 0 && v.speed >= 0 && v.turn_std_deg >= 0 && v.sides >= 3))
      fail(v.line, "[[mover]]: radius must be > 0, speed and turn_std_deg >= 0, sides >= 3");
  }
  const auto unique_label = [&](std::set<int>& seen, int label, int line, std::string_view what) {
    if (label < 1) fail(line, fmt::format("{} label must be >= 1, got {}", what, label));
    if (!seen.insert(label).second) fail(line, fmt::format("{} label {} is used twice", what, label));
  };
  std::set<int> seen;
  for (const auto& l : locations) {
    unique_label(seen, l.label, l.line, "[[location]]");
    if (l.at.x < 0 || l.at.x > width || l.at.y < 0 || l.at.y > height)
      fail(l.line, fmt::format("[[location]] {} at [{}, {}] lies outside the map [0, {}] x [0, {}]", l.label, l.at.x, l.at.y, width, height));
  }
  seen.clear();
  for (const auto& r : rooms) {
    unique_label(seen, r.label, r.line, "[[room]]");
    check_shape(r.shape, r.line, "[[room]]", true);
  }
  seen.clear();
  for (const auto& e : events) {
    unique_label(seen, e.label, e.line, "[[event]]");
    check_shape(e.shape, e.line, "[[event]]", true);
    if (e.duration < 1) fail(e.line, fmt::format("[[event]] {}: duration must be >= 1, got {}", e.label, e.duration));
  }
  std::set<std::string> names;
  for (const auto& g : regions) {
    check_shape(g.shape, g.line, "[[region]]", true);
    if (!names.insert(g.name).second) fail(g.line, fmt::format("[[region]] name '{}' is used twice", g.name));
  }
}

}  // namespace rcnav::sims
