#pragma once
// The exploring target-seeking controller of chapters 4, 6 and 7 (S3-S7): "only a randomly
// chosen attractive object is visible at a time ... the controller keeps on capturing
// targets indefinitely". A scripted teacher with privileged knowledge of the map: it drives
// to the currently visible target along shortest paths, so that trajectories sweep the
// whole world as targets are captured and others appear at random.
//
// Each step:
//   1. path: a distance-to-target field over a grid of free cells (cells whose centre keeps
//      the robot at least `clearance` away from walls, visible switchable objects and
//      blinkers) gives the direction of steepest descent; the robot aims at the point
//      `lookahead` d.u. down that path;
//   2. turn = heading_gain * (aim heading - heading), plus the reactive rule's repulsion
//      from what is near (reactive.hpp's near term, which also keeps it off moving
//      obstacles) and its escape after a collision, plus N(0, noise_deg);
//   3. when no target is reachable (a blinker closes the only way), it wanders with the
//      reactive explorer rule until a path opens.
// Fields depend on which blinkers and switchable objects are visible: a blinker that closes
// a door makes the robot turn back and take another way. They are computed lazily and can be
// shared (NavigationCache) by the navigators of many copies of a world, e.g. a batch.
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "rcnav/kernels/random.hpp"
#include "rcnav/sims/controller.hpp"
#include "rcnav/sims/sensors.hpp"
#include "rcnav/sims/sinar/reactive.hpp"
#include "rcnav/sims/world.hpp"

namespace rcnav::sims::sinar {

struct NavigatorOptions {
  double cell = 5.0;           // grid resolution of the distance fields (map units)
  double clearance = 10.0;     // free space kept between the robot's rim and the walls
  double lookahead = 20.0;     // how far down the path the robot aims
  double heading_gain = 0.15;  // fraction of the heading error turned per step
  double noise_deg = 2.0;      // std of the Gaussian noise on the turn command
  ReactiveOptions reactive = explorer();  // near/escape terms, and the fallback wander rule
  void validate() const;
};

// Distance-to-target fields of one map for one robot radius and grid, per state of the
// map's blinkers and switchable objects, built on first use. Thread-safe; results do not
// depend on which navigator asked first.
class NavigationCache {
 public:
  NavigationCache(std::shared_ptr<const WorldGeometry> geometry, double radius, const NavigatorOptions& options);
  ~NavigationCache();
  int columns() const noexcept { return nx_; }
  int rows() const noexcept { return ny_; }
  double cell() const noexcept { return cell_; }
  // Field of `target` for the dynamic state `state` (blinker visibility, then objects'):
  // path length in map units from each cell centre to the target, +inf if unreachable.
  const std::vector<float>& field(const std::vector<std::uint8_t>& state, int target);

 private:
  struct Entry;
  std::shared_ptr<const WorldGeometry> geo_;
  double radius_, clearance_, cell_;
  int nx_ = 0, ny_ = 0;
  std::mutex mutex_;
  std::map<std::vector<std::uint8_t>, std::unique_ptr<Entry>> entries_;
};

class NavigatorController final : public Controller {
 public:
  // `world` is the robot's own world copy (it must outlive the controller); `radius` the
  // robot's body radius. `cache` may be shared by navigators of the same map, radius and
  // options (nullptr: a private one).
  NavigatorController(const World& world, double radius, const RaySensorArray& sensors, NavigatorOptions options = {},
                      std::shared_ptr<NavigationCache> cache = nullptr);
  void reset(std::uint64_t seed) override;
  Action act(const Observation& obs) override;

  // Path length from p to target i along the grid (infinity when unreachable); for tests.
  double path_length(int target, Vec2 p);

 private:
  const std::vector<float>& field(int target);
  int cell_of(Vec2 p) const noexcept;

  const World* world_;
  double radius_;
  NavigatorOptions options_;
  ReactiveController fallback_;
  std::shared_ptr<NavigationCache> cache_;
  Rng rng_{0};
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint8_t> state_;  // current blinker and object visibility
  int field_target_ = -1;
  const std::vector<float>* field_ = nullptr;
};

}  // namespace rcnav::sims::sinar
