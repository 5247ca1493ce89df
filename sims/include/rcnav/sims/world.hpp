#pragma once
// A world at run time: the static geometry of a map (shared, immutable) plus the state of
// its dynamic objects (targets, switchable objects, blinking and moving obstacles), which
// each copy of the world owns. Robot-independent: a robot is seen as a circle.
//
// Determinism: every random draw of a World (blink periods, obstacle motion, which target
// appears) comes from its own Rng, seeded at construction or reset. Robots' sensor and motor
// noise use other streams, so the same world seed gives the same blink schedule whatever the
// robot does (except where the robot itself blocks an obstacle).
#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "rcnav/kernels/random.hpp"
#include "rcnav/sims/map.hpp"
#include "rcnav/sims/segment_grid.hpp"

namespace rcnav::sims {

// What a ray hit.
enum class HitKind : std::uint8_t { Nothing, Wall, Object, Target, Blinker, Mover };

struct RayHit {
  double distance = SegmentGrid::kMiss;  // along the ray, map units; kMiss when nothing
  Colour colour = Colour::None;
  HitKind kind = HitKind::Nothing;
  int index = -1;  // index of the wall segment / object / target / blinker / mover
};

// The immutable part of a world, built once per map and shared by every copy.
class WorldGeometry {
 public:
  explicit WorldGeometry(MapSpec spec);
  const MapSpec& spec() const noexcept { return spec_; }
  const SegmentGrid& walls() const noexcept { return grid_; }
  Colour wall_colour(int segment) const noexcept { return wall_colour_[segment]; }
  // Label of the nearest [[location]] (0 when the map has none).
  int location_at(Vec2 p) const noexcept;
  // Label of the [[room]] containing p (0 when none does).
  int room_at(Vec2 p) const noexcept;
  // Index of the [[location]] with this label, or -1.
  int location_index(int label) const noexcept;

 private:
  MapSpec spec_;
  SegmentGrid grid_;
  std::vector<Colour> wall_colour_;
};

class World {
 public:
  World(std::shared_ptr<const WorldGeometry> geometry, std::uint64_t seed);
  // Back to the initial state of the map with a new seed (targets, blinkers, movers).
  void reset(std::uint64_t seed);

  const WorldGeometry& geometry() const noexcept { return *geo_; }
  const MapSpec& spec() const noexcept { return geo_->spec(); }
  const std::shared_ptr<const WorldGeometry>& shared_geometry() const noexcept { return geo_; }

  // Nearest visible thing along origin + t*dir (dir a unit vector), t in [0, max_t].
  RayHit cast(Vec2 origin, Vec2 dir, double max_t) const noexcept;
  // Whether a circle of `radius` swept from a to b touches a wall or a visible solid object
  // (targets are not solid: touching one captures it).
  bool blocked(Vec2 a, Vec2 b, double radius) const noexcept;

  // Captures the first visible target touched by the circle (centre, radius), applies the
  // map's target policy, and returns its index (-1 when none).
  int capture(Vec2 centre, double radius);
  // Advances blinkers and movers by one step; the robot's circle is kept clear (an obstacle
  // never appears on or moves into it).
  void advance(Vec2 robot, double robot_radius);

  // Dynamic state, for recording, plotting and tests.
  bool target_visible(int i) const noexcept { return targets_[i].visible; }
  bool blinker_on(int i) const noexcept { return blinkers_[i].visible; }
  Vec2 mover_position(int i) const noexcept { return movers_[i].centre; }
  bool object_visible(int i) const noexcept { return objects_[i].visible; }
  int visible_targets() const noexcept;
  // Shows or hides a named [[object]]; throws InvalidArgument for an unknown name.
  void set_object_visible(std::string_view name, bool visible);
  std::int64_t steps() const noexcept { return steps_; }

 private:
  struct Dyn {
    std::vector<Segment> segs;  // absolute coordinates
    Box box;
    Colour colour = Colour::Blue;
    bool visible = true;
    // blinkers: steps left in the current period; movers: heading; targets: waiting to reappear
    int countdown = 0;
    double heading = 0.0;
    Vec2 centre;
    bool pending = false;
    std::vector<Vec2> local;  // movers: polygon vertices around the centre
  };
  static void set_shape(Dyn& d, const std::vector<Segment>& segs);
  static bool circle_touches(const Dyn& d, Vec2 centre, double radius) noexcept;
  static void cast_into(const std::vector<Dyn>& objs, HitKind kind, Vec2 origin, Vec2 dir, RayHit& best) noexcept;
  void place_mover(std::size_t i, Vec2 centre);
  bool mover_free(std::size_t self, Vec2 centre, Vec2 robot, double robot_radius) const noexcept;
  void show_target(int i, Vec2 robot, double robot_radius);

  std::shared_ptr<const WorldGeometry> geo_;
  Rng rng_;
  std::vector<Dyn> objects_, targets_, blinkers_, movers_;
  std::int64_t steps_ = 0;
};

}  // namespace rcnav::sims
