// Ray casting and distance primitives against hand-computed geometry, and the uniform grid
// against testing every segment.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "rcnav/kernels/random.hpp"
#include "rcnav/sims/geometry.hpp"
#include "rcnav/sims/segment_grid.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_sims_geometry {

using namespace rcnav::sims;

TEST_CASE("ray against a wall at a known distance and angle", "[sims][geometry]") {
  // Vertical wall x = 10 from y = -100 to 100; a ray from the origin at angle a hits it at
  // distance 10 / cos(a).
  const Segment wall{{10, -100}, {10, 100}};
  for (double deg : {0.0, 15.0, -30.0, 45.0, 60.0, -80.0}) {
    const double a = deg2rad(deg);
    REQUIRE(ray_segment({0, 0}, unit_vector(a), wall) == Approx(10.0 / std::cos(a)).epsilon(1e-12));
  }
  // Pointing away, or parallel: no hit.
  REQUIRE(std::isinf(ray_segment({0, 0}, unit_vector(std::numbers::pi), wall)));
  REQUIRE(std::isinf(ray_segment({0, 0}, {0, 1}, wall)));
  // Past the end of the segment: a miss (tan(a) * 10 > 100 for a = 85 degrees).
  REQUIRE(std::isinf(ray_segment({0, 0}, unit_vector(deg2rad(85.0)), wall)));
}

TEST_CASE("ray against an oblique wall", "[sims][geometry]") {
  // The line x + y = 10: from the origin along +x the hit is at 10, along the diagonal at
  // 10 / sqrt(2) (the foot of the perpendicular).
  const Segment wall{{0, 10}, {10, 0}};
  REQUIRE(ray_segment({0, 0}, {1, 0}, wall) == Approx(10.0));
  REQUIRE(ray_segment({0, 0}, unit_vector(std::numbers::pi / 4), wall) == Approx(10.0 / std::sqrt(2.0)));
}

TEST_CASE("distances between points and segments", "[sims][geometry]") {
  const Segment s{{0, 0}, {10, 0}};
  REQUIRE(point_segment_distance({5, 3}, s) == Approx(3.0));
  REQUIRE(point_segment_distance({-3, 4}, s) == Approx(5.0));  // nearest is the end point
  REQUIRE(segment_segment_distance(s, {{5, -1}, {5, 1}}) == 0.0);  // crossing
  REQUIRE(segment_segment_distance(s, {{12, 0}, {20, 0}}) == Approx(2.0));  // collinear, apart
  REQUIRE(segment_segment_distance(s, {{3, 2}, {7, 5}}) == Approx(2.0));
}

TEST_CASE("angles wrap into -pi (excluded) to pi", "[sims][geometry]") {
  REQUIRE(wrap_angle(3 * std::numbers::pi) == Approx(std::numbers::pi));
  REQUIRE(wrap_angle(-std::numbers::pi) == Approx(std::numbers::pi));
  REQUIRE(wrap_angle(deg2rad(370)) == Approx(deg2rad(10)));
  REQUIRE(wrap_angle(deg2rad(-190)) == Approx(deg2rad(170)));
}

TEST_CASE("point in polygon", "[sims][geometry]") {
  const Vec2 ring[] = {{0, 0}, {10, 0}, {10, 10}, {5, 3}, {0, 10}};  // a notched square
  REQUIRE(point_in_polygon({2, 2}, ring, 5));
  REQUIRE_FALSE(point_in_polygon({5, 8}, ring, 5));  // in the notch
  REQUIRE_FALSE(point_in_polygon({11, 5}, ring, 5));
}

namespace {

double brute_cast(const std::vector<Segment>& segs, Vec2 o, Vec2 d, double max_t) {
  double best = SegmentGrid::kMiss;
  for (const auto& s : segs) best = std::min(best, ray_segment(o, d, s));
  return best <= max_t ? best : SegmentGrid::kMiss;
}

bool brute_capsule(const std::vector<Segment>& segs, Vec2 a, Vec2 b, double r) {
  for (const auto& s : segs)
    if (segment_segment_distance({a, b}, s) < r) return true;
  return false;
}

}  // namespace

TEST_CASE("the grid finds exactly what testing every segment finds", "[sims][geometry]") {
  rcnav::Rng rng(5);
  std::vector<Segment> segs;
  for (int i = 0; i < 300; ++i) {
    const Vec2 a{rng.uniform(0, 800), rng.uniform(0, 600)};
    const double len = rng.uniform(5, 150), ang = rng.uniform(0, 2 * std::numbers::pi);
    segs.push_back({a, a + len * unit_vector(ang)});
  }
  // Axis-aligned walls too, including ones on cell borders.
  segs.push_back({{0, 0}, {800, 0}});
  segs.push_back({{400, 0}, {400, 600}});
  for (double cell : {0.0, 7.0, 25.0, 200.0}) {
    const SegmentGrid grid(segs, Box{{0, 0}, {800, 600}}, cell);
    for (int k = 0; k < 3000; ++k) {
      const Vec2 o{rng.uniform(-20, 820), rng.uniform(-20, 620)};
      Vec2 d = unit_vector(rng.uniform(0, 2 * std::numbers::pi));
      if (k % 10 == 0) d = {k % 20 == 0 ? 1.0 : 0.0, k % 20 == 0 ? 0.0 : -1.0};  // axis-aligned rays
      const double max_t = rng.uniform(1, 400);
      int idx = -2;
      const double t = grid.cast(o, d, max_t, &idx);
      const double want = brute_cast(segs, o, d, max_t);
      if (std::isinf(want)) {
        REQUIRE(std::isinf(t));
        REQUIRE(idx == -1);
      } else {
        REQUIRE(t == Approx(want).margin(1e-9));
        REQUIRE(ray_segment(o, d, segs[static_cast<std::size_t>(idx)]) == Approx(want).margin(1e-9));
      }
      const Vec2 b = o + rng.uniform(0, 30) * unit_vector(rng.uniform(0, 7));
      const double r = rng.uniform(0.5, 20);
      REQUIRE(grid.capsule_hits(o, b, r) == brute_capsule(segs, o, b, r));
    }
  }
}

}  // namespace rcnav_test_sims_geometry
