#pragma once
// The ODE side of one e-puck rollout (private to sims/): one dWorld, a static space holding
// the walls and the switchable [[object]]s, a space of sensor rays, and the robot's bodies,
// whose geoms belong to no space so that only the pairs that can touch are ever tested
// (wheels and supports against the floor plane, the body circle against the static space).
//
// Each wall segment is a vertical box 1 um thick centred on the segment: a wall with two
// sides, as in the 2D map, within 0.5 um. Boxes rather than trimeshes: Debian's ODE is built
// without thread-local collision data, and its trimesh colliders share global state, so only
// primitive colliders (sphere, box, plane, ray) may run in several threads at once.
//
// Units: the scene takes and returns centimetres; ODE itself works in metres and kilograms.
#include <ode/ode.h>

#include <vector>

#include "rcnav/sims/epuck/model.hpp"
#include "rcnav/sims/epuck/sim.hpp"
#include "rcnav/sims/map.hpp"

namespace rcnav::sims::epuck::detail {

// Makes ODE usable from the calling thread: dInitODE2 once per process, and the per-thread
// data (dAllocateODEDataForThread) once per thread. Cheap after the first call.
void ensure_ode_thread();

class OdeScene {
 public:
  OdeScene(const MapSpec& map, const EpuckModel& model, const PhysicsOptions& physics);
  ~OdeScene();
  OdeScene(const OdeScene&) = delete;
  OdeScene& operator=(const OdeScene&) = delete;

  // Puts the robot at rest at `pose` (cm, radians) on the floor.
  void place(const Pose& pose);
  // Holds the wheels' angular speeds (rad/s, + = forward) for dt seconds, in substeps of at
  // most physics_dt. Returns whether the body touched a wall or object during it.
  bool advance(double dt, double left_rad_s, double right_rad_s);
  // Planar pose of the chassis (cm, heading of its forward axis).
  Pose pose() const;
  // For every ray i (sensors.size() <= model.sensors * model.ir.rays) whose bit is set in
  // `mask`, the distance (cm) from its mount point
  // along its direction at `pose` to the nearest visible wall within max_range (horizontal
  // rays at sensor height), or +infinity; other entries of `out` are left alone. Each ray
  // starts `backoff` cm behind its mount point, inside the body, and a wall met before the
  // mount point (the body slightly pressed into it) reads 0.
  void cast(const Pose& pose, const std::vector<RaySensor>& sensors, unsigned mask, double max_range, double backoff,
            double* out);
  void set_object_visible(std::size_t object, bool visible);

 private:
  // Adds one box per segment to the static space; returns them.
  std::vector<dGeomID> add_walls(const std::vector<Segment>& segments);
  void add_contact(dContact& c, dBodyID a, dBodyID b);
  static void on_body_near(void* self, dGeomID a, dGeomID b);
  static void on_ray_near(void* self, dGeomID a, dGeomID b);

  EpuckModel model_;
  PhysicsOptions physics_;
  dWorldID world_ = nullptr;
  dThreadingImplementationID threading_ = nullptr;
  dSpaceID static_space_ = nullptr, ray_space_ = nullptr;
  dJointGroupID contacts_ = nullptr;
  dGeomID floor_ = nullptr;
  dBodyID chassis_ = nullptr, wheel_[2] = {nullptr, nullptr};
  dJointID hinge_[2] = {nullptr, nullptr};
  dGeomID body_geom_ = nullptr, wheel_geom_[2] = {nullptr, nullptr}, support_geom_[2] = {nullptr, nullptr};
  std::vector<dGeomID> walls_;                 // every box, walls and objects
  std::vector<std::vector<dGeomID>> objects_;  // the boxes of each [[object]]
  std::vector<dGeomID> rays_;
  double* ray_out_ = nullptr;     // result buffer of the cast in progress
  double ray_backoff_ = 0.0;
  bool touched_ = false;          // body-wall contact in the substep in progress
};

}  // namespace rcnav::sims::epuck::detail
