#pragma once
// World maps: the plain description of a 2D world read from a TOML map file.
//
// A map is robot-independent: SINAR and the e-puck share the format. Its length unit is a
// header field (`unit = "du"`, `"cm"` or `"m"`), and every coordinate in the file is in it.
// The format is documented in docs/sims.md; sims/worlds/*.toml are the thesis worlds.
//
// Summary of the file (all tables optional except [map]; unknown keys are errors):
//   [map]      name, unit, size = [width, height], grid_cell (ray-cast grid, 0 = auto),
//              description
//   [start]    at = [x, y], heading_deg
//   [targets]  policy = "restore_others" | "one_random" | "stay_captured"
//   [[wall]]   a shape + colour (default "blue"); open polylines allowed
//   [[object]] name, a shape, colour, visible -- a static obstacle that can be shown or
//              hidden during a run (e.g. the T-maze signs)
//   [[target]] name, a shape (yellow)              -- captured when the robot touches it
//   [[blinker]] name, a shape, on_steps = [lo, hi], off_steps = [lo, hi], start_on
//   [[mover]]  at = [x, y], radius, speed (per step), turn_std_deg, sides
//   [[location]] label, at = [x, y]                -- the robot's location is the nearest one
//   [[room]]   label, name, a closed shape          -- the room containing the robot
//   [[event]]  label, name, a closed shape, heading_deg = [lo, hi], duration (steps)
//   [[region]] name, a closed shape                -- named areas, e.g. T-maze goals
// A shape is `rect = [x0, y0, x1, y1]` or `points = [[x, y], ...]` with `closed` (default
// true). Errors name the file, the line and the key.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "rcnav/sims/colour.hpp"
#include "rcnav/sims/geometry.hpp"

namespace rcnav::sims {

enum class LengthUnit { DistanceUnit, Centimetre, Metre };
std::string_view unit_name(LengthUnit u) noexcept;  // "du", "cm", "m"

// An outline: a polyline, closed (last vertex joined to the first) or open.
struct Shape {
  std::vector<Vec2> points;
  bool closed = true;
  std::vector<Segment> segments() const;
  Box bounds() const;
  // Point-in-polygon (closed shapes only; false for open ones).
  bool contains(Vec2 p) const noexcept;
};

// What happens to the targets when one is captured.
enum class TargetPolicy {
  RestoreOthers,  // the captured one disappears and every other one is put back (S1, S2, S3)
  OneRandom,      // one target visible at a time; on capture another, chosen uniformly among
                  // the others, appears (S4-S7); the first one is also drawn at random
  StayCaptured,   // captured targets never come back
};
std::string_view policy_name(TargetPolicy p) noexcept;

struct WallSpec {
  Shape shape;
  Colour colour = Colour::Blue;
  int line = 0;  // line in the map file, for messages
};

// A named static obstacle that a run can show or hide (World::set_object_visible).
struct ObjectSpec {
  std::string name;
  Shape shape;
  Colour colour = Colour::Blue;
  bool visible = true;
  int line = 0;
};

struct TargetSpec {
  std::string name;
  Shape shape;
  int line = 0;
};

// An obstacle that appears and disappears: each visible (invisible) period lasts a number of
// steps drawn uniformly from on_steps (off_steps), integers, inclusive.
struct BlinkerSpec {
  std::string name;
  Shape shape;
  Colour colour = Colour::Blue;
  int on_min = 500, on_max = 3000;
  int off_min = 500, off_max = 3000;
  bool start_on = true;
  int line = 0;
};

// A slowly moving round obstacle (a regular polygon of `sides` vertices on a circle of
// `radius`). Each step its heading takes a Gaussian turn of turn_std_deg and it moves `speed`;
// a move that would touch a wall, another obstacle or the robot is refused and the obstacle
// picks a new uniform heading instead.
struct MoverSpec {
  Vec2 at;
  double radius = 12.0;
  double speed = 0.1;
  double turn_std_deg = 10.0;
  int sides = 8;
  Colour colour = Colour::Blue;
  int line = 0;
};

struct LocationSpec {
  int label = 0;
  Vec2 at;
  int line = 0;
};

struct RoomSpec {
  int label = 0;
  std::string name;
  Shape shape;
  int line = 0;
};

// Active for `duration` steps from the step at which the robot enters `shape` while heading
// within [heading_lo, heading_hi] (radians, counter-clockwise; lo > hi wraps through pi).
struct EventSpec {
  int label = 0;
  std::string name;
  Shape shape;
  double heading_lo = -std::numbers::pi;
  double heading_hi = std::numbers::pi;
  int duration = 200;
  int line = 0;
};

struct RegionSpec {
  std::string name;
  Shape shape;
  int line = 0;
};

struct MapSpec {
  std::string name;
  std::string description;
  std::string source;  // file the map came from, for messages ("<string>" when parsed from text)
  LengthUnit unit = LengthUnit::DistanceUnit;
  double width = 0.0, height = 0.0;  // bounds are [0, width] x [0, height]
  double grid_cell = 0.0;             // 0 = chosen automatically
  Pose start;                          // default robot start
  TargetPolicy target_policy = TargetPolicy::RestoreOthers;
  std::vector<WallSpec> walls;
  std::vector<ObjectSpec> objects;
  std::vector<TargetSpec> targets;
  std::vector<BlinkerSpec> blinkers;
  std::vector<MoverSpec> movers;
  std::vector<LocationSpec> locations;
  std::vector<RoomSpec> rooms;
  std::vector<EventSpec> events;
  std::vector<RegionSpec> regions;

  // Checks what the parser cannot (sizes, label uniqueness, ranges); throws InvalidArgument
  // naming the map, the line and the field.
  void validate() const;
  const RegionSpec* find_region(std::string_view region_name) const noexcept;
};

// Reads and validates a map file. Throws IoError (unreadable) or InvalidArgument
// ("<file>:<line>: <what>") for malformed TOML, unknown keys, wrong types or bad values.
MapSpec load_map(const std::filesystem::path& path);
// The same from text; `source` names it in messages.
MapSpec parse_map(std::string_view toml_text, std::string_view source = "<string>");

// Path of a map shipped in sims/worlds (e.g. "S6" -> <source>/sims/worlds/S6.toml). The
// folder is found from RCNAV_WORLDS_DIR if set, else the source tree compiled in.
std::filesystem::path world_path(std::string_view name);
MapSpec load_world(std::string_view name);

}  // namespace rcnav::sims
