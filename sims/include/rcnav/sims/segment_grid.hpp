#pragma once
// Uniform-grid index over static wall segments, so that a ray or a moving circle tests only
// the segments in the cells it crosses instead of every segment of the world.
//
// Rays walk the grid cell by cell (Amanatides-Woo) and stop as soon as the nearest hit found
// lies before the exit of the current cell, so a ray's cost grows with the free space it
// crosses, not with the size of the map. Results are exact: the same as testing every segment.
#include <cstdint>
#include <limits>
#include <vector>

#include "rcnav/sims/geometry.hpp"

namespace rcnav::sims {

class SegmentGrid {
 public:
  SegmentGrid() = default;
  // `cell` <= 0 picks a cell size of about area / total wall length, so that a cell holds
  // about one segment (the grid is extended to cover every segment).
  SegmentGrid(std::vector<Segment> segments, Box bounds, double cell);

  static constexpr double kMiss = std::numeric_limits<double>::infinity();

  // Distance t in [0, max_t] along origin + t*dir (dir a unit vector) to the first segment
  // hit, or kMiss; *index receives the segment's index (-1 on a miss).
  double cast(Vec2 origin, Vec2 dir, double max_t, int* index) const noexcept;
  // Whether any segment comes closer than `radius` to the segment [a, b]: the circle swept
  // from a to b touches a wall (a == b tests a circle at rest).
  bool capsule_hits(Vec2 a, Vec2 b, double radius) const noexcept;

  const std::vector<Segment>& segments() const noexcept { return segments_; }
  double cell_size() const noexcept { return cell_; }
  int columns() const noexcept { return nx_; }
  int rows() const noexcept { return ny_; }

 private:
  struct Seg {
    double ax, ay, ex, ey;  // start point and direction b - a
    Box box;
  };
  std::vector<Segment> segments_;
  std::vector<Seg> data_;
  std::vector<std::uint32_t> cell_start_;  // CSR: segments of cell c are items_[cell_start_[c] .. cell_start_[c+1])
  std::vector<std::uint32_t> items_;
  Vec2 lo_;
  double cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
};

}  // namespace rcnav::sims
