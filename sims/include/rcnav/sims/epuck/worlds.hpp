#pragma once
// The e-puck worlds E1-E5 and the Appendix A arena: a map in the shared format
// (sims/worlds/<name>.toml, centimetres) plus the navigation data that format has no place
// for, in sims/worlds/epuck/<name>.nav.toml:
//
//   [paths]                       waypoint graph over the map's [[location]] labels (E1, E2)
//   edges   = [[1, 2], ...]       paths usable both ways
//   oneway  = [[5, 6], ...]       paths usable from the first label to the second only
//   reverse = [5, ...]            labels where turning back is one more equally likely option
//   speed   = [[1, 0.63], ...]    cm/s while heading to a label (default: the controller's)
//   [[door]]  rooms = [a, b], at = [x, y]        a doorway between two [[room]]s (E3-E5)
//   [[start]] room = r, at = [x, y], heading_deg  a start pose for routes leaving room r
//   [[route]] rooms = [a, ..., b]                a preferred room sequence from a to b
//   goal_rooms = [1, 3, 7, 9]                    rooms used as route starts and goals
//
// A waypoint follower at a label chooses uniformly among the labels it can go to next: the
// neighbours other than the one it came from (all of them at a `reverse` label; the one it
// came from at a dead end). Errors name the file, the line and the key.
#include <filesystem>
#include <memory>
#include <string_view>
#include <vector>

#include "rcnav/sims/map.hpp"
#include "rcnav/sims/world.hpp"

namespace rcnav::sims::epuck {

struct PathNode {
  int label = 0;
  Vec2 at;
  double speed = 0.0;     // cm/s while heading here; 0 = the controller's default
  bool reverse = false;   // turning back is allowed here
  std::vector<int> next;  // indices (into PathGraph::nodes) reachable from here
};

struct PathGraph {
  std::vector<PathNode> nodes;
  bool empty() const noexcept { return nodes.empty(); }
  // Index of the node with this label, or -1.
  int index(int label) const noexcept;
  // Index of the node nearest to p (-1 when empty).
  int nearest(Vec2 p) const noexcept;
};

struct DoorSpec {
  int room_a = 0, room_b = 0;
  Vec2 at;
  int line = 0;
};

struct StartSpec {
  int room = 0;
  Pose pose;
  int line = 0;
};

struct NavSpec {
  PathGraph paths;
  std::vector<DoorSpec> doors;
  std::vector<StartSpec> starts;
  std::vector<std::vector<int>> routes;  // preferred room sequences
  std::vector<int> goal_rooms;
  // The door between rooms a and b (either order), or nullptr.
  const DoorSpec* door(int a, int b) const noexcept;
  // The start pose listed for room r, or nullptr.
  const StartSpec* start(int room) const noexcept;
};

// Parses navigation data against its map (labels and rooms must exist there); throws
// InvalidArgument "<source>:<line>: <what>".
NavSpec parse_nav(std::string_view toml_text, const MapSpec& map, std::string_view source = "<string>");
NavSpec load_nav(const std::filesystem::path& path, const MapSpec& map);

struct EpuckWorld {
  std::shared_ptr<const WorldGeometry> geometry;
  NavSpec nav;  // empty when the world has no .nav.toml
  const MapSpec& map() const noexcept { return geometry->spec(); }
};

// "E1" .. "E5", "appA_arena": the map from world_path(name) and, when present,
// <worlds>/epuck/<name>.nav.toml.
EpuckWorld load_epuck_world(std::string_view name);

}  // namespace rcnav::sims::epuck
