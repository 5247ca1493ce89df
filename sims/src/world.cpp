#include "rcnav/sims/world.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "rcnav/kernels/error.hpp"

namespace rcnav::sims {
namespace {

std::vector<Segment> wall_segments(const MapSpec& spec, std::vector<Colour>& colours) {
  std::vector<Segment> segs;
  for (const auto& w : spec.walls)
    for (const auto& s : w.shape.segments()) {
      segs.push_back(s);
      colours.push_back(w.colour);
    }
  return segs;
}

// Even-odd crossing test over the segments of a closed outline.
bool inside_outline(const std::vector<Segment>& segs, Vec2 p) noexcept {
  bool inside = false;
  for (const auto& s : segs) {
    if ((s.a.y > p.y) != (s.b.y > p.y)) {
      const double x = s.a.x + (p.y - s.a.y) * (s.b.x - s.a.x) / (s.b.y - s.a.y);
      if (p.x < x) inside = !inside;
    }
  }
  return inside;
}

// Entry distance of the ray into box b (slab test), or +inf when it misses within max_t.
double ray_box(Vec2 o, Vec2 d, const Box& b, double max_t) noexcept {
  double t0 = 0.0, t1 = max_t;
  for (int axis = 0; axis < 2; ++axis) {
    const double oo = axis ? o.y : o.x, dd = axis ? d.y : d.x;
    const double lo = axis ? b.lo.y : b.lo.x, hi = axis ? b.hi.y : b.hi.x;
    if (dd == 0.0) {
      if (oo < lo || oo > hi) return SegmentGrid::kMiss;
    } else {
      double ta = (lo - oo) / dd, tb = (hi - oo) / dd;
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      if (t0 > t1) return SegmentGrid::kMiss;
    }
  }
  return t0;
}

}  // namespace

WorldGeometry::WorldGeometry(MapSpec spec) : spec_(std::move(spec)) {
  spec_.validate();
  auto segs = wall_segments(spec_, wall_colour_);
  grid_ = SegmentGrid(std::move(segs), Box{{0, 0}, {spec_.width, spec_.height}}, spec_.grid_cell);
  for (const auto& m : spec_.movers)
    if (grid_.capsule_hits(m.at, m.at, m.radius))
      throw InvalidArgument(fmt::format("{}:{}: [[mover]] at [{}, {}] with radius {} overlaps a wall", spec_.source, m.line,
                                        m.at.x, m.at.y, m.radius));
}

int WorldGeometry::location_at(Vec2 p) const noexcept {
  int best = 0;
  double best_d = SegmentGrid::kMiss;
  for (const auto& l : spec_.locations) {
    const double d = norm2(p - l.at);
    if (d < best_d) {
      best_d = d;
      best = l.label;
    }
  }
  return best;
}

int WorldGeometry::room_at(Vec2 p) const noexcept {
  for (const auto& r : spec_.rooms)
    if (r.shape.contains(p)) return r.label;
  return 0;
}

int WorldGeometry::location_index(int label) const noexcept {
  for (std::size_t i = 0; i < spec_.locations.size(); ++i)
    if (spec_.locations[i].label == label) return static_cast<int>(i);
  return -1;
}

World::World(std::shared_ptr<const WorldGeometry> geometry, std::uint64_t seed) : geo_(std::move(geometry)), rng_(seed) {
  if (!geo_) throw InvalidArgument("World: geometry is null");
  reset(seed);
}

void World::set_shape(Dyn& d, const std::vector<Segment>& segs) {
  d.segs = segs;
  d.box = Box{};
  for (const auto& s : segs) {
    d.box.expand(s.a);
    d.box.expand(s.b);
  }
}

void World::reset(std::uint64_t seed) {
  rng_ = Rng(seed);
  steps_ = 0;
  const MapSpec& m = spec();
  objects_.assign(m.objects.size(), {});
  for (std::size_t i = 0; i < m.objects.size(); ++i) {
    set_shape(objects_[i], m.objects[i].shape.segments());
    objects_[i].colour = m.objects[i].colour;
    objects_[i].visible = m.objects[i].visible;
  }
  targets_.assign(m.targets.size(), {});
  for (std::size_t i = 0; i < m.targets.size(); ++i) {
    set_shape(targets_[i], m.targets[i].shape.segments());
    targets_[i].colour = Colour::Yellow;
    targets_[i].visible = m.target_policy != TargetPolicy::OneRandom;
  }
  if (m.target_policy == TargetPolicy::OneRandom && !targets_.empty())
    targets_[rng_.below(targets_.size())].visible = true;
  blinkers_.assign(m.blinkers.size(), {});
  for (std::size_t i = 0; i < m.blinkers.size(); ++i) {
    const BlinkerSpec& b = m.blinkers[i];
    Dyn& d = blinkers_[i];
    set_shape(d, b.shape.segments());
    d.colour = b.colour;
    d.visible = b.start_on;
    d.countdown = d.visible ? b.on_min + static_cast<int>(rng_.below(b.on_max - b.on_min + 1))
                            : b.off_min + static_cast<int>(rng_.below(b.off_max - b.off_min + 1));
  }
  movers_.assign(m.movers.size(), {});
  for (std::size_t i = 0; i < m.movers.size(); ++i) {
    movers_[i].colour = m.movers[i].colour;
    movers_[i].heading = rng_.uniform(-std::numbers::pi, std::numbers::pi);
    place_mover(i, m.movers[i].at);
  }
}

void World::place_mover(std::size_t i, Vec2 centre) {
  // Regular polygon with a vertex at angle 0; its segments are rewritten in place (no
  // allocation once the mover exists).
  const MoverSpec& s = spec().movers[i];
  Dyn& d = movers_[i];
  const auto n = static_cast<std::size_t>(s.sides);
  if (d.local.size() != n) {
    d.local.resize(n);
    for (std::size_t k = 0; k < n; ++k) d.local[k] = s.radius * unit_vector(2.0 * std::numbers::pi * static_cast<double>(k) / s.sides);
  }
  d.segs.resize(n);
  d.box = Box{};
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 a = centre + d.local[k], b = centre + d.local[(k + 1) % n];
    d.segs[k] = {a, b};
    d.box.expand(a);
  }
  d.centre = centre;
}

bool World::circle_touches(const Dyn& d, Vec2 c, double r) noexcept {
  if (c.x + r < d.box.lo.x || c.x - r > d.box.hi.x || c.y + r < d.box.lo.y || c.y - r > d.box.hi.y) return false;
  for (const auto& s : d.segs)
    if (point_segment_distance(c, s) < r) return true;
  return inside_outline(d.segs, c);
}

void World::cast_into(const std::vector<Dyn>& objs, HitKind kind, Vec2 origin, Vec2 dir, RayHit& best) noexcept {
  for (std::size_t i = 0; i < objs.size(); ++i) {
    const Dyn& d = objs[i];
    if (!d.visible || ray_box(origin, dir, d.box, best.distance) == SegmentGrid::kMiss) continue;
    for (const auto& s : d.segs) {
      const double t = ray_segment(origin, dir, s);
      if (t < best.distance) {
        best.distance = t;
        best.colour = d.colour;
        best.kind = kind;
        best.index = static_cast<int>(i);
      }
    }
  }
}

RayHit World::cast(Vec2 origin, Vec2 dir, double max_t) const noexcept {
  RayHit hit;
  int seg = -1;
  const double t = geo_->walls().cast(origin, dir, max_t, &seg);
  // Dynamic objects must be nearer than the wall and within range.
  hit.distance = seg >= 0 ? t : std::nextafter(max_t, SegmentGrid::kMiss);
  if (seg >= 0) {
    hit.colour = geo_->wall_colour(seg);
    hit.kind = HitKind::Wall;
    hit.index = seg;
  }
  cast_into(objects_, HitKind::Object, origin, dir, hit);
  cast_into(targets_, HitKind::Target, origin, dir, hit);
  cast_into(blinkers_, HitKind::Blinker, origin, dir, hit);
  cast_into(movers_, HitKind::Mover, origin, dir, hit);
  if (hit.kind == HitKind::Nothing || hit.distance > max_t) return RayHit{};
  return hit;
}

bool World::blocked(Vec2 a, Vec2 b, double radius) const noexcept {
  if (geo_->walls().capsule_hits(a, b, radius)) return true;
  Box q;
  q.expand(a);
  q.expand(b);
  q.lo = q.lo - Vec2{radius, radius};
  q.hi = q.hi + Vec2{radius, radius};
  const Segment path{a, b};
  for (const auto* list : {&objects_, &blinkers_, &movers_})
    for (const Dyn& d : *list) {
      if (!d.visible || !d.box.overlaps(q)) continue;
      for (const auto& s : d.segs)
        if (segment_segment_distance(path, s) < radius) return true;
      if (inside_outline(d.segs, b)) return true;
    }
  return false;
}

int World::visible_targets() const noexcept {
  int n = 0;
  for (const auto& t : targets_) n += t.visible;
  return n;
}

void World::show_target(int i, Vec2 robot, double robot_radius) {
  Dyn& t = targets_[static_cast<std::size_t>(i)];
  // A target never reappears under the robot: it waits until the robot has moved away.
  if (circle_touches(t, robot, robot_radius)) {
    t.pending = true;
  } else {
    t.visible = true;
    t.pending = false;
  }
}

int World::capture(Vec2 centre, double radius) {
  for (std::size_t i = 0; i < targets_.size(); ++i) {
    Dyn& t = targets_[i];
    if (!t.visible || !circle_touches(t, centre, radius)) continue;
    t.visible = false;
    const int n = static_cast<int>(targets_.size());
    switch (spec().target_policy) {
      case TargetPolicy::RestoreOthers:
        for (int j = 0; j < n; ++j)
          if (j != static_cast<int>(i) && !targets_[j].visible) show_target(j, centre, radius);
        break;
      case TargetPolicy::OneRandom: {
        int j = static_cast<int>(i);
        if (n > 1) {
          j = static_cast<int>(rng_.below(static_cast<std::uint64_t>(n - 1)));
          if (j >= static_cast<int>(i)) ++j;
        }
        show_target(j, centre, radius);
        break;
      }
      case TargetPolicy::StayCaptured: break;
    }
    return static_cast<int>(i);
  }
  return -1;
}

bool World::mover_free(std::size_t self, Vec2 c, Vec2 robot, double robot_radius) const noexcept {
  const MoverSpec& s = spec().movers[self];
  const double r = s.radius;
  if (c.x < r || c.y < r || c.x > spec().width - r || c.y > spec().height - r) return false;
  if (norm(c - robot) < r + robot_radius) return false;
  if (geo_->walls().capsule_hits(movers_[self].centre, c, r)) return false;
  for (std::size_t j = 0; j < movers_.size(); ++j)
    if (j != self && norm(c - movers_[j].centre) < r + spec().movers[j].radius) return false;
  for (const auto* list : {&objects_, &blinkers_})
    for (const Dyn& d : *list)
      if (d.visible && circle_touches(d, c, r)) return false;
  return true;
}

void World::advance(Vec2 robot, double robot_radius) {
  ++steps_;
  const MapSpec& m = spec();
  for (std::size_t i = 0; i < blinkers_.size(); ++i) {
    Dyn& d = blinkers_[i];
    const BlinkerSpec& b = m.blinkers[i];
    if (--d.countdown > 0) continue;
    if (d.visible) {
      d.visible = false;
      d.countdown = b.off_min + static_cast<int>(rng_.below(b.off_max - b.off_min + 1));
    } else {
      bool clear = !circle_touches(d, robot, robot_radius);
      for (std::size_t j = 0; clear && j < movers_.size(); ++j)
        clear = !circle_touches(d, movers_[j].centre, m.movers[j].radius);
      if (clear) {
        d.visible = true;
        d.countdown = b.on_min + static_cast<int>(rng_.below(b.on_max - b.on_min + 1));
      } else {
        d.countdown = 1;  // try again next step
      }
    }
  }
  for (std::size_t i = 0; i < movers_.size(); ++i) {
    const MoverSpec& s = m.movers[i];
    Dyn& d = movers_[i];
    d.heading = wrap_angle(d.heading + deg2rad(s.turn_std_deg) * rng_.normal());
    const Vec2 next = d.centre + s.speed * unit_vector(d.heading);
    if (s.speed > 0.0 && mover_free(i, next, robot, robot_radius)) place_mover(i, next);
    else if (s.speed > 0.0) d.heading = rng_.uniform(-std::numbers::pi, std::numbers::pi);
  }
  for (std::size_t i = 0; i < targets_.size(); ++i)
    if (targets_[i].pending) show_target(static_cast<int>(i), robot, robot_radius);
}

void World::set_object_visible(std::string_view name, bool visible) {
  const MapSpec& m = spec();
  for (std::size_t i = 0; i < m.objects.size(); ++i)
    if (m.objects[i].name == name) {
      objects_[i].visible = visible;
      return;
    }
  throw InvalidArgument(fmt::format("map '{}' has no [[object]] named '{}'", m.name, name));
}

}  // namespace rcnav::sims
