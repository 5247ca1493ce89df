#include "ode_scene.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <mutex>

#include "rcnav/kernels/error.hpp"

namespace rcnav::sims::epuck::detail {
namespace {

constexpr double kM = 0.01;  // metres per centimetre
constexpr double kGravity = 9.81;
constexpr double kSupportRadius = 0.5;  // cm, the two ball supports under the body
constexpr int kMaxBodyContacts = 8;

}  // namespace

void ensure_ode_thread() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (!dInitODE2(0)) throw NumericalError("ODE initialisation (dInitODE2) failed");
  });
  thread_local bool ready = false;
  if (!ready) {
    if (!dAllocateODEDataForThread(dAllocateMaskAll)) throw NumericalError("ODE per-thread data allocation failed");
    ready = true;
  }
}

OdeScene::OdeScene(const MapSpec& map, const EpuckModel& model, const PhysicsOptions& physics)
    : model_(model), physics_(physics) {
  ensure_ode_thread();
  world_ = dWorldCreate();
  // A threading implementation of its own: without one, every world steps through ODE's
  // single process-wide default, which is not safe to use from two threads at once.
  threading_ = dThreadingAllocateSelfThreadedImplementation();
  if (!threading_) throw NumericalError("ODE threading implementation allocation failed");
  dWorldSetStepThreadingImplementation(world_, dThreadingImplementationGetFunctions(threading_), threading_);
  dWorldSetGravity(world_, 0, 0, -kGravity);
  dWorldSetERP(world_, 0.2);
  dWorldSetCFM(world_, 1e-6);
  dWorldSetAutoDisableFlag(world_, 0);
  static_space_ = dHashSpaceCreate(nullptr);
  dHashSpaceSetLevels(static_space_, -4, 3);  // cells from 6 cm to 8 m
  ray_space_ = dSimpleSpaceCreate(nullptr);
  contacts_ = dJointGroupCreate(0);
  floor_ = dCreatePlane(nullptr, 0, 0, 1, 0);

  for (const auto& w : map.walls) add_walls(w.shape.segments());
  for (const auto& o : map.objects) {
    objects_.push_back(add_walls(o.shape.segments()));
    if (!o.visible)
      for (dGeomID g : objects_.back()) dGeomDisable(g);
  }

  const double r = model.wheel_radius * kM;
  chassis_ = dBodyCreate(world_);
  dMass m;
  dMassSetCylinderTotal(&m, model.chassis_mass, 3, model.body_radius * kM, model.body_height * kM);
  dBodySetMass(chassis_, &m);
  // The body circle: a sphere centred at axle height touches vertical walls on its equator,
  // exactly like a vertical cylinder, and is ODE's cheapest and most robust collider.
  body_geom_ = dCreateSphere(nullptr, model.body_radius * kM);
  dGeomSetBody(body_geom_, chassis_);
  const double support_x = (model.body_radius - 1.5 * kSupportRadius) * kM;
  for (int i = 0; i < 2; ++i) {
    support_geom_[i] = dCreateSphere(nullptr, kSupportRadius * kM);
    dGeomSetBody(support_geom_[i], chassis_);
    dGeomSetOffsetPosition(support_geom_[i], i == 0 ? support_x : -support_x, 0, kSupportRadius * kM - r);
  }
  for (int i = 0; i < 2; ++i) {
    wheel_[i] = dBodyCreate(world_);
    dMass mw;
    dMassSetSphereTotal(&mw, model.wheel_mass, r);
    dBodySetMass(wheel_[i], &mw);
    wheel_geom_[i] = dCreateSphere(nullptr, r);
    dGeomSetBody(wheel_geom_[i], wheel_[i]);
    hinge_[i] = dJointCreateHinge(world_, nullptr);
    dJointAttach(hinge_[i], chassis_, wheel_[i]);
  }

  for (std::size_t i = 0; i < model.sensors.size() * static_cast<std::size_t>(model.ir.rays); ++i) {
    dGeomID ray = dCreateRay(ray_space_, 1.0);
    dGeomSetData(ray, reinterpret_cast<void*>(i));
    rays_.push_back(ray);
  }
  place(map.start);
}

OdeScene::~OdeScene() {
  ensure_ode_thread();
  for (dGeomID g : {body_geom_, support_geom_[0], support_geom_[1], wheel_geom_[0], wheel_geom_[1], floor_})
    if (g) dGeomDestroy(g);
  for (dGeomID g : walls_) dGeomDestroy(g);
  for (dGeomID ray : rays_) dGeomDestroy(ray);
  if (contacts_) dJointGroupDestroy(contacts_);
  if (static_space_) dSpaceDestroy(static_space_);
  if (ray_space_) dSpaceDestroy(ray_space_);
  if (world_) dWorldDestroy(world_);  // also destroys bodies and joints
  if (threading_) dThreadingFreeImplementation(threading_);
}

std::vector<dGeomID> OdeScene::add_walls(const std::vector<Segment>& segments) {
  constexpr double kThickness = 1e-4;  // cm
  const double h = physics_.wall_height * kM;
  std::vector<dGeomID> boxes;
  for (const auto& s : segments) {
    const Vec2 d = s.b - s.a;
    const double len = norm(d);
    if (len <= 0) continue;
    // Half a thickness longer at each end, so that walls meeting at a corner leave no crack.
    dGeomID g = dCreateBox(static_space_, (len + kThickness) * kM, kThickness * kM, h);
    const Vec2 c = 0.5 * (s.a + s.b);
    dGeomSetPosition(g, c.x * kM, c.y * kM, 0.5 * h);
    dMatrix3 R;
    dRFromAxisAndAngle(R, 0, 0, 1, std::atan2(d.y, d.x));
    dGeomSetRotation(g, R);
    walls_.push_back(g);
    boxes.push_back(g);
  }
  return boxes;
}

void OdeScene::place(const Pose& pose) {
  ensure_ode_thread();
  const double r = model_.wheel_radius * kM, half_axle = 0.5 * model_.axle_length * kM;
  const double c = std::cos(pose.heading), s = std::sin(pose.heading);
  dMatrix3 R;
  dRFromAxisAndAngle(R, 0, 0, 1, pose.heading);
  const double x = pose.x * kM, y = pose.y * kM;
  dBodySetPosition(chassis_, x, y, r);
  dBodySetRotation(chassis_, R);
  for (int i = 0; i < 2; ++i) {
    const double side = i == 0 ? 1.0 : -1.0;  // 0 = left wheel (+y of the body)
    const double wx = x - s * side * half_axle, wy = y + c * side * half_axle;
    dBodySetPosition(wheel_[i], wx, wy, r);
    dBodySetRotation(wheel_[i], R);
    dJointSetHingeAnchor(hinge_[i], wx, wy, r);
    dJointSetHingeAxis(hinge_[i], -s, c, 0);  // the body's y axis
    dJointSetHingeParam(hinge_[i], dParamFMax, physics_.motor_torque);
    dJointSetHingeParam(hinge_[i], dParamVel, 0);
  }
  for (dBodyID b : {chassis_, wheel_[0], wheel_[1]}) {
    dBodySetLinearVel(b, 0, 0, 0);
    dBodySetAngularVel(b, 0, 0, 0);
    dBodySetForce(b, 0, 0, 0);
    dBodySetTorque(b, 0, 0, 0);
  }
}

void OdeScene::add_contact(dContact& c, dBodyID a, dBodyID b) {
  dJointID j = dJointCreateContact(world_, contacts_, &c);
  dJointAttach(j, a, b);
}

void OdeScene::on_body_near(void* self, dGeomID a, dGeomID b) {
  auto* scene = static_cast<OdeScene*>(self);
  dContact c[kMaxBodyContacts];
  const int n = dCollide(a, b, kMaxBodyContacts, &c[0].geom, sizeof(dContact));
  for (int i = 0; i < n; ++i) {
    c[i].surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
    c[i].surface.mu = scene->physics_.wall_friction;
    c[i].surface.soft_erp = scene->physics_.contact_erp;
    c[i].surface.soft_cfm = scene->physics_.contact_cfm;
    scene->add_contact(c[i], dGeomGetBody(a), dGeomGetBody(b));
  }
  if (n > 0) scene->touched_ = true;
}

bool OdeScene::advance(double dt, double left_rad_s, double right_rad_s) {
  ensure_ode_thread();
  const int n = std::max(1, static_cast<int>(std::ceil(dt / physics_.physics_dt - 1e-9)));
  const double h = dt / n;
  bool touched = false;
  // ODE's hinge rate is body1's spin minus body2's about the axis: the wheel (body2) turns
  // forward about +y_body when the rate is negative.
  dJointSetHingeParam(hinge_[0], dParamVel, -left_rad_s);
  dJointSetHingeParam(hinge_[1], dParamVel, -right_rad_s);
  for (int k = 0; k < n; ++k) {
    const dReal* R = dBodyGetRotation(chassis_);
    for (int i = 0; i < 2; ++i) {
      dContact c;
      if (dCollide(wheel_geom_[i], floor_, 1, &c.geom, sizeof(dContact)) > 0) {
        c.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM | dContactFDir1;
        c.surface.mu = physics_.wheel_friction;
        c.surface.soft_erp = physics_.contact_erp;
        c.surface.soft_cfm = physics_.contact_cfm;
        c.fdir1[0] = R[0];  // rolling direction: the body's forward axis
        c.fdir1[1] = R[4];
        c.fdir1[2] = R[8];
        add_contact(c, wheel_[i], nullptr);
      }
      if (dCollide(support_geom_[i], floor_, 1, &c.geom, sizeof(dContact)) > 0) {
        c.surface.mode = dContactSoftERP | dContactSoftCFM;
        c.surface.mu = 0.0;  // the supports slide freely
        c.surface.soft_erp = physics_.contact_erp;
        c.surface.soft_cfm = physics_.contact_cfm;
        add_contact(c, chassis_, nullptr);
      }
    }
    touched_ = false;
    dSpaceCollide2(body_geom_, reinterpret_cast<dGeomID>(static_space_), this, &OdeScene::on_body_near);
    touched = touched || touched_;
    if (!dWorldStep(world_, h)) throw NumericalError("ODE dWorldStep failed (out of memory)");
    dJointGroupEmpty(contacts_);
  }
  return touched;
}

Pose OdeScene::pose() const {
  const dReal* p = dBodyGetPosition(chassis_);
  const dReal* R = dBodyGetRotation(chassis_);
  return {p[0] / kM, p[1] / kM, std::atan2(R[4], R[0])};
}

void OdeScene::on_ray_near(void* self, dGeomID a, dGeomID b) {
  auto* scene = static_cast<OdeScene*>(self);
  dContactGeom c;
  if (dCollide(a, b, 1, &c, sizeof(dContactGeom)) < 1) return;
  const dGeomID ray = dGeomGetClass(a) == dRayClass ? a : b;
  const auto i = reinterpret_cast<std::size_t>(dGeomGetData(ray));
  const double d = std::max(0.0, c.depth / kM - scene->ray_backoff_);
  if (d < scene->ray_out_[i]) scene->ray_out_[i] = d;
}

void OdeScene::cast(const Pose& pose, const std::vector<RaySensor>& sensors, unsigned mask, double max_range, double backoff,
                    double* out) {
  ensure_ode_thread();
  const double c = std::cos(pose.heading), s = std::sin(pose.heading);
  const double z = model_.sensor_height * kM;
  for (std::size_t i = 0; i < rays_.size(); ++i) {
    if (!(mask >> i & 1U)) {
      dGeomDisable(rays_[i]);
      continue;
    }
    dGeomEnable(rays_[i]);
    const Vec2 d = unit_vector(pose.heading + sensors[i].angle);
    const Vec2 o = pose.position() + rotate(sensors[i].offset, c, s) - backoff * d;
    dGeomRaySet(rays_[i], o.x * kM, o.y * kM, z, d.x, d.y, 0);
    dGeomRaySetLength(rays_[i], (max_range + backoff) * kM);
    out[i] = std::numeric_limits<double>::infinity();
  }
  ray_out_ = out;
  ray_backoff_ = backoff;
  dSpaceCollide2(reinterpret_cast<dGeomID>(ray_space_), reinterpret_cast<dGeomID>(static_space_), this, &OdeScene::on_ray_near);
  ray_out_ = nullptr;
}

void OdeScene::set_object_visible(std::size_t object, bool visible) {
  for (dGeomID g : objects_[object]) {
    if (visible) dGeomEnable(g);
    else dGeomDisable(g);
  }
}

}  // namespace rcnav::sims::epuck::detail
