#pragma once
// Plane geometry for the 2D worlds: points, segments, poses and the exact primitive tests
// the simulators are built on (ray against segment, distances between segments and points).
//
// Frame: x to the right, y up, headings in radians counter-clockwise from +x. Lengths are in
// the map's unit (SINAR: distance units, d.u.; e-puck maps: centimetres).
#include <cmath>
#include <numbers>

namespace rcnav::sims {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

constexpr Vec2 operator+(Vec2 a, Vec2 b) noexcept { return {a.x + b.x, a.y + b.y}; }
constexpr Vec2 operator-(Vec2 a, Vec2 b) noexcept { return {a.x - b.x, a.y - b.y}; }
constexpr Vec2 operator*(double s, Vec2 a) noexcept { return {s * a.x, s * a.y}; }
constexpr bool operator==(Vec2 a, Vec2 b) noexcept { return a.x == b.x && a.y == b.y; }
constexpr double dot(Vec2 a, Vec2 b) noexcept { return a.x * b.x + a.y * b.y; }
// z-component of the 3D cross product: > 0 when b is counter-clockwise from a.
constexpr double cross(Vec2 a, Vec2 b) noexcept { return a.x * b.y - a.y * b.x; }
inline double norm(Vec2 a) noexcept { return std::hypot(a.x, a.y); }
constexpr double norm2(Vec2 a) noexcept { return dot(a, a); }
inline Vec2 unit_vector(double angle) noexcept { return {std::cos(angle), std::sin(angle)}; }
// a rotated by the angle whose cosine and sine are c and s.
constexpr Vec2 rotate(Vec2 a, double c, double s) noexcept { return {c * a.x - s * a.y, s * a.x + c * a.y}; }

struct Segment {
  Vec2 a;
  Vec2 b;
};

// Axis-aligned box, used for broad-phase tests.
struct Box {
  Vec2 lo{1e300, 1e300};
  Vec2 hi{-1e300, -1e300};
  void expand(Vec2 p) noexcept;
  bool empty() const noexcept { return lo.x > hi.x; }
  bool overlaps(const Box& o) const noexcept {
    return lo.x <= o.hi.x && o.lo.x <= hi.x && lo.y <= o.hi.y && o.lo.y <= hi.y;
  }
  bool contains(Vec2 p) const noexcept { return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y; }
  Vec2 centre() const noexcept { return {0.5 * (lo.x + hi.x), 0.5 * (lo.y + hi.y)}; }
};

// Position and heading of a body in the world frame.
struct Pose {
  double x = 0.0;
  double y = 0.0;
  double heading = 0.0;  // radians, counter-clockwise from +x
  Vec2 position() const noexcept { return {x, y}; }
};

constexpr double deg2rad(double deg) noexcept { return deg * (std::numbers::pi / 180.0); }
constexpr double rad2deg(double rad) noexcept { return rad * (180.0 / std::numbers::pi); }
// Angle wrapped into (-pi, pi].
double wrap_angle(double a) noexcept;

// Distance t >= 0 along the ray origin + t*dir (dir need not be unit; t is then in units of
// |dir|) to its first intersection with segment s, or +infinity when it misses. A ray lying
// along the segment (parallel) counts as a miss: the segment's end points belong to the
// neighbouring segments of any closed wall, so no gap appears.
double ray_segment(Vec2 origin, Vec2 dir, const Segment& s) noexcept;

// Shortest distance from point p to segment s.
double point_segment_distance(Vec2 p, const Segment& s) noexcept;

// Shortest distance between two segments (0 when they intersect).
double segment_segment_distance(const Segment& s, const Segment& t) noexcept;

// Whether segments s and t share a point.
bool segments_intersect(const Segment& s, const Segment& t) noexcept;

// Even-odd rule point-in-polygon test over a closed ring of vertices.
bool point_in_polygon(Vec2 p, const Vec2* ring, int n) noexcept;

}  // namespace rcnav::sims
