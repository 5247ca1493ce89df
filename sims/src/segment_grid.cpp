#include "rcnav/sims/segment_grid.hpp"

#include <algorithm>
#include <cmath>

namespace rcnav::sims {
namespace {

// Whether segment [a, b] meets the closed box (Liang-Barsky clipping).
bool segment_meets_box(Vec2 a, Vec2 b, const Box& box) noexcept {
  double t0 = 0.0, t1 = 1.0;
  const Vec2 d = b - a;
  const double p[4] = {-d.x, d.x, -d.y, d.y};
  const double q[4] = {a.x - box.lo.x, box.hi.x - a.x, a.y - box.lo.y, box.hi.y - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
    } else {
      const double r = q[i] / p[i];
      if (p[i] < 0.0) t0 = std::max(t0, r);
      else t1 = std::min(t1, r);
      if (t0 > t1) return false;
    }
  }
  return true;
}

}  // namespace

SegmentGrid::SegmentGrid(std::vector<Segment> segments, Box bounds, double cell) : segments_(std::move(segments)) {
  for (const auto& s : segments_) {
    bounds.expand(s.a);
    bounds.expand(s.b);
  }
  if (bounds.empty()) bounds = Box{{0, 0}, {1, 1}};
  const double w = std::max(bounds.hi.x - bounds.lo.x, 1e-9), h = std::max(bounds.hi.y - bounds.lo.y, 1e-9);
  if (cell <= 0.0) {
    // About one segment crossing a cell on average: the mean free path between walls is
    // about area / total wall length, so cells of that size let a ray stop after a few.
    double length = 0.0;
    for (const auto& sg : segments_) length += norm(sg.b - sg.a);
    cell = length > 0.0 ? w * h / length : std::max(w, h);
    cell = std::clamp(cell, std::max(w, h) / 256.0, std::max(w, h) / 4.0);
  }
  cell_ = cell;
  // A margin of half a cell keeps points on the outer walls strictly inside the grid.
  lo_ = {bounds.lo.x - 0.5 * cell_, bounds.lo.y - 0.5 * cell_};
  nx_ = static_cast<int>(std::ceil((w + cell_) / cell_)) + 1;
  ny_ = static_cast<int>(std::ceil((h + cell_) / cell_)) + 1;

  data_.reserve(segments_.size());
  std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(nx_) * ny_);
  const double eps = 1e-9 * cell_;
  for (std::size_t k = 0; k < segments_.size(); ++k) {
    const Segment& s = segments_[k];
    Seg d{s.a.x, s.a.y, s.b.x - s.a.x, s.b.y - s.a.y, {}};
    d.box.expand(s.a);
    d.box.expand(s.b);
    data_.push_back(d);
    const int x0 = std::clamp(static_cast<int>(std::floor((d.box.lo.x - lo_.x) / cell_)), 0, nx_ - 1);
    const int x1 = std::clamp(static_cast<int>(std::floor((d.box.hi.x - lo_.x) / cell_)), 0, nx_ - 1);
    const int y0 = std::clamp(static_cast<int>(std::floor((d.box.lo.y - lo_.y) / cell_)), 0, ny_ - 1);
    const int y1 = std::clamp(static_cast<int>(std::floor((d.box.hi.y - lo_.y) / cell_)), 0, ny_ - 1);
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix) {
        const Box cb{{lo_.x + ix * cell_ - eps, lo_.y + iy * cell_ - eps},
                     {lo_.x + (ix + 1) * cell_ + eps, lo_.y + (iy + 1) * cell_ + eps}};
        if (segment_meets_box(s.a, s.b, cb)) cells[static_cast<std::size_t>(iy) * nx_ + ix].push_back(static_cast<std::uint32_t>(k));
      }
  }
  cell_start_.assign(cells.size() + 1, 0);
  for (std::size_t c = 0; c < cells.size(); ++c) cell_start_[c + 1] = cell_start_[c] + static_cast<std::uint32_t>(cells[c].size());
  items_.reserve(cell_start_.back());
  for (const auto& c : cells) items_.insert(items_.end(), c.begin(), c.end());
}

double SegmentGrid::cast(Vec2 origin, Vec2 dir, double max_t, int* index) const noexcept {
  *index = -1;
  if (nx_ == 0) return kMiss;
  // Clip the ray to the grid box.
  double t0 = 0.0, t1 = max_t;
  const double hi_x = lo_.x + nx_ * cell_, hi_y = lo_.y + ny_ * cell_;
  for (int axis = 0; axis < 2; ++axis) {
    const double o = axis ? origin.y : origin.x, d = axis ? dir.y : dir.x;
    const double lo = axis ? lo_.y : lo_.x, hi = axis ? hi_y : hi_x;
    if (d == 0.0) {
      if (o < lo || o > hi) return kMiss;
    } else {
      double ta = (lo - o) / d, tb = (hi - o) / d;
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      if (t0 > t1) return kMiss;
    }
  }
  const double px = origin.x + t0 * dir.x, py = origin.y + t0 * dir.y;
  int ix = std::clamp(static_cast<int>((px - lo_.x) / cell_), 0, nx_ - 1);
  int iy = std::clamp(static_cast<int>((py - lo_.y) / cell_), 0, ny_ - 1);
  const int step_x = dir.x > 0 ? 1 : -1, step_y = dir.y > 0 ? 1 : -1;
  const double inf = kMiss;
  double t_max_x = dir.x != 0.0 ? (lo_.x + (ix + (dir.x > 0)) * cell_ - origin.x) / dir.x : inf;
  double t_max_y = dir.y != 0.0 ? (lo_.y + (iy + (dir.y > 0)) * cell_ - origin.y) / dir.y : inf;
  const double dt_x = dir.x != 0.0 ? cell_ / std::abs(dir.x) : inf;
  const double dt_y = dir.y != 0.0 ? cell_ / std::abs(dir.y) : inf;

  double best = inf;
  int best_k = -1;
  for (;;) {
    const std::size_t c = static_cast<std::size_t>(iy) * nx_ + ix;
    for (std::uint32_t i = cell_start_[c], e = cell_start_[c + 1]; i < e; ++i) {
      const std::uint32_t k = items_[i];
      const Seg& s = data_[k];
      const double denom = dir.x * s.ey - dir.y * s.ex;
      if (denom == 0.0) continue;
      const double wx = s.ax - origin.x, wy = s.ay - origin.y;
      const double t = (wx * s.ey - wy * s.ex) / denom;
      const double u = (wx * dir.y - wy * dir.x) / denom;
      if (t >= 0.0 && u >= 0.0 && u <= 1.0 && (t < best || (t == best && static_cast<int>(k) < best_k))) {
        best = t;
        best_k = static_cast<int>(k);
      }
    }
    const double t_exit = std::min(t_max_x, t_max_y);
    if (best <= t_exit || t_exit > t1) break;
    if (t_max_x < t_max_y) {
      ix += step_x;
      if (ix < 0 || ix >= nx_) break;
      t_max_x += dt_x;
    } else {
      iy += step_y;
      if (iy < 0 || iy >= ny_) break;
      t_max_y += dt_y;
    }
  }
  if (best > max_t) return kMiss;
  *index = best_k;
  return best;
}

bool SegmentGrid::capsule_hits(Vec2 a, Vec2 b, double radius) const noexcept {
  if (nx_ == 0) return false;
  Box q;
  q.expand(a);
  q.expand(b);
  q.lo = q.lo - Vec2{radius, radius};
  q.hi = q.hi + Vec2{radius, radius};
  const int x0 = std::clamp(static_cast<int>(std::floor((q.lo.x - lo_.x) / cell_)), 0, nx_ - 1);
  const int x1 = std::clamp(static_cast<int>(std::floor((q.hi.x - lo_.x) / cell_)), 0, nx_ - 1);
  const int y0 = std::clamp(static_cast<int>(std::floor((q.lo.y - lo_.y) / cell_)), 0, ny_ - 1);
  const int y1 = std::clamp(static_cast<int>(std::floor((q.hi.y - lo_.y) / cell_)), 0, ny_ - 1);
  const Segment path{a, b};
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) {
      const std::size_t c = static_cast<std::size_t>(iy) * nx_ + ix;
      for (std::uint32_t i = cell_start_[c], e = cell_start_[c + 1]; i < e; ++i) {
        const std::uint32_t k = items_[i];
        if (!data_[k].box.overlaps(q)) continue;
        if (segment_segment_distance(path, segments_[k]) < radius) return true;
      }
    }
  return false;
}

}  // namespace rcnav::sims
