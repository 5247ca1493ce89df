#include "rcnav/sims/epuck/sim.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "ode_scene.hpp"
#include "rcnav/kernels/error.hpp"

namespace rcnav::sims::epuck {
namespace {

// Rays start this far (cm) behind each sensor's mount point, inside the body: when contact
// dynamics press the body a little into a wall (ODE corrects penetration over a few steps),
// the sensor reads 0 instead of seeing through the wall.
constexpr double kSensorBackoff = 1.0;

void require(bool ok, std::string_view field, double value, std::string_view rule) {
  if (!ok) throw InvalidArgument(fmt::format("e-puck option {} must be {}, got {}", field, rule, value));
}

// Unit vector pointing from the wall point nearest to p towards p (walls and visible
// objects), or {0, 0} when there is none.
Vec2 away_from_walls(const World& world, Vec2 p) {
  double best = 1e300;
  Vec2 normal{0, 0};
  const auto consider = [&](const Segment& s) {
    const Vec2 ab = s.b - s.a;
    const double len2 = norm2(ab);
    const double t = len2 > 0 ? std::clamp(dot(p - s.a, ab) / len2, 0.0, 1.0) : 0.0;
    const Vec2 q = s.a + t * ab;
    const double d = norm(p - q);
    if (d < best && d > 0) {
      best = d;
      normal = (1.0 / d) * (p - q);
    }
  };
  for (const auto& s : world.geometry().walls().segments()) consider(s);
  const auto& objects = world.spec().objects;
  for (std::size_t i = 0; i < objects.size(); ++i)
    if (world.object_visible(static_cast<int>(i)))
      for (const auto& s : objects[i].shape.segments()) consider(s);
  return normal;
}

}  // namespace

void PhysicsOptions::validate() const {
  require(physics_dt > 0 && physics_dt <= 1.0, "physics.physics_dt", physics_dt, "in (0, 1] s");
  require(wheel_friction >= 0 && std::isfinite(wheel_friction), "physics.wheel_friction", wheel_friction, ">= 0");
  require(wall_friction >= 0 && std::isfinite(wall_friction), "physics.wall_friction", wall_friction, ">= 0");
  require(motor_torque > 0 && std::isfinite(motor_torque), "physics.motor_torque", motor_torque, "> 0");
  require(contact_erp > 0 && contact_erp <= 1, "physics.contact_erp", contact_erp, "in (0, 1]");
  require(contact_cfm >= 0 && std::isfinite(contact_cfm), "physics.contact_cfm", contact_cfm, ">= 0");
  require(wall_height > 0 && std::isfinite(wall_height), "physics.wall_height", wall_height, "> 0");
}

void EpuckOptions::validate() const {
  model.validate();
  physics.validate();
  require(slip_noise >= 0 && slip_noise < 1, "slip_noise", slip_noise, "in [0, 1)");
  require(!(sensing == Sensing::OdeRays && dynamics == Dynamics::Kinematic), "sensing", 0,
          "Auto or WorldCast in kinematic mode (OdeRays needs the physics scene)");
  require(dynamics == Dynamics::Kinematic || physics.wall_height > model.sensor_height, "physics.wall_height",
          physics.wall_height, "above the sensors' height");
}

EpuckSim::EpuckSim(std::shared_ptr<const WorldGeometry> geometry, EpuckOptions options, std::uint64_t seed)
    : EpuckSim(geometry, std::move(options), seed, geometry ? geometry->spec().start : Pose{}) {}

EpuckSim::EpuckSim(std::shared_ptr<const WorldGeometry> geometry, EpuckOptions options, std::uint64_t seed, const Pose& start)
    : options_((options.validate(), std::move(options))),
      world_((geometry ? void() : throw InvalidArgument("EpuckSim: the world geometry is null"), std::move(geometry)),
             derive_seed(seed, {1})),
      sensor_array_(options_.model.sensors, options_.model.ir.max_range),
      raw_(options_.model.sensors.size()),
      distance_(options_.model.sensors.size()) {
  const IrModel& ir = options_.model.ir;
  for (const auto& s : options_.model.sensors)
    for (int k = 0; k < ir.rays; ++k) {
      const double off = ir.rays == 1 ? 0.0 : deg2rad(ir.cone_deg) * (k / (ir.rays - 1.0) - 0.5);
      rays_.push_back({s.angle + off, s.offset});
    }
  ray_raw_.resize(rays_.size());
  const MapSpec& m = world_.spec();
  if (m.unit != LengthUnit::Centimetre)
    throw InvalidArgument(fmt::format("map '{}' has unit \"{}\": e-puck worlds must be in centimetres (unit = \"cm\")", m.name,
                                      unit_name(m.unit)));
  if (options_.dynamics == Dynamics::Physics) {
    if (!m.blinkers.empty() || !m.movers.empty())
      throw InvalidArgument(fmt::format("map '{}' has blinking or moving obstacles, which the e-puck physics mode does not "
                                        "simulate (use dynamics = Kinematic)",
                                        m.name));
    if (use_ode_rays() && !m.targets.empty())
      throw InvalidArgument(fmt::format("map '{}' has targets, which ODE rays do not see (use sensing = WorldCast)", m.name));
    scene_ = std::make_unique<detail::OdeScene>(m, options_.model, options_.physics);
  }
  reset(seed, start);
}

EpuckSim::~EpuckSim() = default;
EpuckSim::EpuckSim(EpuckSim&&) noexcept = default;
EpuckSim& EpuckSim::operator=(EpuckSim&&) noexcept = default;

bool EpuckSim::use_ode_rays() const noexcept {
  return options_.dynamics == Dynamics::Physics &&
         (options_.sensing == Sensing::Auto || options_.sensing == Sensing::OdeRays);
}

void EpuckSim::check_free(const Pose& p, const char* what) const {
  const MapSpec& m = world_.spec();
  const double r = options_.model.body_radius;
  if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.heading)))
    throw InvalidArgument(fmt::format("{}: robot pose ({}, {}, {}) is not finite", what, p.x, p.y, p.heading));
  if (p.x < 0 || p.y < 0 || p.x > m.width || p.y > m.height)
    throw InvalidArgument(
        fmt::format("{}: robot at ({}, {}) lies outside map '{}' [0, {}] x [0, {}]", what, p.x, p.y, m.name, m.width, m.height));
  if (world_.blocked(p.position(), p.position(), r))
    throw InvalidArgument(fmt::format("{}: e-puck at ({}, {}) with radius {} cm overlaps a wall or obstacle of map '{}'", what,
                                      p.x, p.y, r, m.name));
}

void EpuckSim::reset(std::uint64_t seed, const Pose& start) {
  world_.reset(derive_seed(seed, {1}));
  sensor_rng_ = Rng(derive_seed(seed, {2}));
  slip_rng_ = Rng(derive_seed(seed, {3}));
  camera_rng_ = Rng(derive_seed(seed, {4}));
  check_free(start, "reset");
  place(start);
  applied_ = {};
  steps_ = collisions_ = 0;
  collided_ = captured_ = false;
  behaviour_ = 0.0;
}

void EpuckSim::reset(std::uint64_t seed) { reset(seed, world_.spec().start); }

void EpuckSim::place(const Pose& p) {
  pose_ = p;
  pose_.heading = wrap_angle(p.heading);
  if (scene_) {
    scene_->place(pose_);
    for (std::size_t i = 0; i < world_.spec().objects.size(); ++i)
      scene_->set_object_visible(i, world_.object_visible(static_cast<int>(i)));
  }
  raw_valid_ = false;
  seen_pose_ = camera(pose_);
}

void EpuckSim::teleport(const Pose& pose) {
  check_free(pose, "teleport");
  place(pose);
}

Pose EpuckSim::pose() const { return seen_pose_; }

Pose EpuckSim::camera(const Pose& p) {
  const EpuckModel& m = options_.model;
  if (m.camera_xy_std <= 0 && m.camera_heading_std_deg <= 0) return p;
  Pose seen = p;
  seen.x += m.camera_xy_std * camera_rng_.normal();
  seen.y += m.camera_xy_std * camera_rng_.normal();
  seen.heading = wrap_angle(p.heading + deg2rad(m.camera_heading_std_deg) * camera_rng_.normal());
  return seen;
}

void EpuckSim::cast_group(const Pose& p, int group, double* out) const {
  const int n = static_cast<int>(options_.model.sensors.size());
  const int per = options_.model.ir.rays;
  const int groups = std::max(1, options_.model.read_groups);
  const double range = options_.model.ir.max_range;
  const auto in_group = [&](int sensor) { return group < 0 || sensor % groups == group; };
  if (use_ode_rays()) {
    unsigned mask = 0;
    for (int j = 0; j < n * per; ++j)
      if (in_group(j / per)) mask |= 1U << j;
    scene_->cast(p, rays_, mask, range, kSensorBackoff, ray_raw_.data());
  } else {
    const double c = std::cos(p.heading), s = std::sin(p.heading);
    for (int j = 0; j < n * per; ++j) {
      if (!in_group(j / per)) continue;
      const RaySensor& r = rays_[static_cast<std::size_t>(j)];
      const Vec2 d = unit_vector(p.heading + r.angle);
      const Vec2 o = p.position() + rotate(r.offset, c, s) - kSensorBackoff * d;
      const RayHit h = world_.cast(o, d, range + kSensorBackoff);
      ray_raw_[static_cast<std::size_t>(j)] =
          h.kind == HitKind::Nothing ? std::numeric_limits<double>::infinity() : std::max(0.0, h.distance - kSensorBackoff);
    }
  }
  for (int i = 0; i < n; ++i) {
    if (!in_group(i)) continue;
    double d = std::numeric_limits<double>::infinity();
    for (int k = 0; k < per; ++k) d = std::min(d, ray_raw_[static_cast<std::size_t>(i * per + k)]);
    out[i] = d;
  }
}

void EpuckSim::cast_all(const Pose& p, double* out) const { cast_group(p, -1, out); }

double EpuckSim::raw_distance(int i) const {
  std::vector<double> all(options_.model.sensors.size());
  cast_all(pose_, all.data());
  return all.at(static_cast<std::size_t>(i));
}

const Observation& EpuckSim::sense() {
  if (scene_)
    for (std::size_t i = 0; i < world_.spec().objects.size(); ++i)
      scene_->set_object_visible(i, world_.object_visible(static_cast<int>(i)));
  if (!raw_valid_) {
    cast_all(pose_, raw_.data());
    raw_valid_ = true;
  }
  const IrModel& ir = options_.model.ir;
  const bool noisy = options_.sensor_noise && (ir.noise_std > 0 || ir.noise_rel > 0);
  for (std::size_t i = 0; i < raw_.size(); ++i) {
    double d = std::min(raw_[i], ir.max_range);
    if (noisy) d += (ir.noise_std + ir.noise_rel * d) * sensor_rng_.normal();
    distance_[i] = ir.normalise(d);
  }
  obs_.distance = distance_;
  obs_.colour = {};
  obs_.pose = seen_pose_;
  obs_.step = steps_;
  obs_.behaviour = behaviour_;
  obs_.collided = collided_;
  obs_.captured = captured_;
  obs_.held = false;
  return obs_;
}

StepOutcome EpuckSim::step(const Action& action, bool hold) { return step_wheels(action_to_wheels(options_.model, action), hold); }

StepOutcome EpuckSim::step_wheels(WheelSpeeds wheels, bool hold) {
  const EpuckModel& m = options_.model;
  WheelSpeeds w = hold ? WheelSpeeds{} : limit_wheels(m, wheels);
  if (options_.slip_noise > 0 && !hold) {
    w.left *= 1.0 + options_.slip_noise * slip_rng_.normal();
    w.right *= 1.0 + options_.slip_noise * slip_rng_.normal();
  }
  applied_ = w;
  if (scene_)
    for (std::size_t i = 0; i < world_.spec().objects.size(); ++i)
      scene_->set_object_visible(i, world_.object_visible(static_cast<int>(i)));

  const double vl = wheel_cm_per_s(m, w.left), vr = wheel_cm_per_s(m, w.right);
  const double rad_per_step = 2.0 * std::numbers::pi / m.steps_per_revolution;
  const double max_dt = options_.physics.physics_dt;
  const double r = m.body_radius;
  bool collided = false;
  // Moves the robot for `dt` seconds with the wheel speeds above.
  const auto advance = [&](double dt) {
    if (dt <= 0) return;
    if (scene_) {
      collided = scene_->advance(dt, w.left * rad_per_step, w.right * rad_per_step) || collided;
      pose_ = scene_->pose();
      return;
    }
    const int n = std::max(1, static_cast<int>(std::ceil(dt / max_dt - 1e-9)));
    for (int k = 0; k < n; ++k) {
      const Pose next = integrate_arc(pose_, vl, vr, m.axle_length, dt / n);
      if (world_.blocked(pose_.position(), next.position(), r)) {
        // The body slides along the wall: the part of the move into the nearest wall is
        // dropped (the wheels slip), the rest is kept if it is free.
        collided = true;
        const Vec2 move = next.position() - pose_.position();
        const Vec2 n = away_from_walls(world_, pose_.position());
        const Vec2 slide = move - std::min(0.0, dot(move, n)) * n;
        const Vec2 to = pose_.position() + slide;
        if (norm2(slide) > 0 && !world_.blocked(pose_.position(), to, r)) {
          pose_.x = to.x;
          pose_.y = to.y;
        }
        pose_.heading = next.heading;
      } else {
        pose_ = next;
      }
    }
  };
  if (m.read_groups > 0) {
    // Staggered reading: group g is read at dt - (groups - g) * interval, while moving.
    double t = 0.0;
    for (int g = 0; g < m.read_groups; ++g) {
      const double at = m.control_dt - (m.read_groups - g) * m.read_interval;
      advance(at - t);
      t = std::max(t, at);
      cast_group(pose_, g, raw_.data());
    }
    advance(m.control_dt - t);
    raw_valid_ = true;
  } else {
    advance(m.control_dt);
    raw_valid_ = false;
  }

  StepOutcome out;
  out.collided = collided;
  out.captured = world_.capture(pose_.position(), r);
  world_.advance(pose_.position(), r);
  collided_ = out.collided;
  captured_ = out.captured >= 0;
  if (collided) ++collisions_;
  ++steps_;
  seen_pose_ = camera(pose_);
  return out;
}

}  // namespace rcnav::sims::epuck
