#include "rcnav/sims/sinar/robot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "rcnav/kernels/error.hpp"

namespace rcnav::sims::sinar {

void RobotOptions::validate() const {
  const auto require = [](bool ok, const char* field, double value, const char* rule) {
    if (!ok) throw InvalidArgument(fmt::format("SINAR robot option {} must be {}, got {}", field, rule, value));
  };
  require(sensors >= 1 && sensors <= 360, "sensors", sensors, "in [1, 360] (one ray per degree at most)");
  require(range > 0 && std::isfinite(range), "range", range, "> 0");
  require(radius > 0 && std::isfinite(radius), "radius", radius, "> 0");
  noise.validate();
  require(max_turn_deg >= 0 && max_turn_deg <= 180, "max_turn_deg", max_turn_deg, "in [0, 180]");
  require(constant_speed >= 0 && std::isfinite(constant_speed), "constant_speed", constant_speed, ">= 0");
  require(max_speed >= 0 && std::isfinite(max_speed), "max_speed", max_speed, ">= 0");
  require(turn_noise_deg >= 0 && turn_noise_deg <= 180, "turn_noise_deg", turn_noise_deg, "in [0, 180]");
  require(speed_noise >= 0 && std::isfinite(speed_noise), "speed_noise", speed_noise, ">= 0");
  require(step_back >= 0 && std::isfinite(step_back), "step_back", step_back, ">= 0");
  require(collision_turn_deg >= 0 && collision_turn_deg <= 180, "collision_turn_deg", collision_turn_deg, "in [0, 180]");
}

RobotOptions sinar1() { return RobotOptions{}; }

RobotOptions sinar2() {
  RobotOptions o;
  o.sensors = 3;
  o.noise = {0.05, 0.05};
  o.speed_mode = SpeedMode::Actuated;
  o.turn_noise_deg = 2.0;
  o.speed_noise = 0.5;
  return o;
}

RobotOptions sinar3() {
  RobotOptions o = sinar2();
  o.sensors = 7;
  return o;
}

RobotOptions sinar_ch4() {
  RobotOptions o;
  o.noise = {0.2, 0.01};
  return o;
}

SinarSim::SinarSim(std::shared_ptr<const WorldGeometry> geometry, RobotOptions options, std::uint64_t seed)
    : SinarSim(geometry, options, seed, geometry ? geometry->spec().start : Pose{}) {}

SinarSim::SinarSim(std::shared_ptr<const WorldGeometry> geometry, RobotOptions options, std::uint64_t seed, const Pose& start)
    : options_((options.validate(), options)),
      world_(std::move(geometry), derive_seed(seed, {1})),
      sensors_(RaySensorArray::fan(options_.sensors, options_.radius, options_.range)),
      sensor_rng_(derive_seed(seed, {2})),
      motor_rng_(derive_seed(seed, {3})),
      distance_(static_cast<std::size_t>(options_.sensors)),
      colour_(options_.colour_sensors ? static_cast<std::size_t>(options_.sensors) : 0) {
  reset(seed, start);
}

void SinarSim::check_free(const Pose& p, const char* what) const {
  const MapSpec& m = world_.spec();
  const double r = options_.radius;
  if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.heading)))
    throw InvalidArgument(fmt::format("{}: robot pose ({}, {}, {}) is not finite", what, p.x, p.y, p.heading));
  if (p.x < 0 || p.y < 0 || p.x > m.width || p.y > m.height)
    throw InvalidArgument(fmt::format("{}: robot at ({}, {}) lies outside map '{}' [0, {}] x [0, {}]", what, p.x, p.y, m.name,
                                      m.width, m.height));
  if (world_.blocked(p.position(), p.position(), r))
    throw InvalidArgument(fmt::format("{}: robot at ({}, {}) with radius {} overlaps a wall or obstacle of map '{}'", what, p.x,
                                      p.y, r, m.name));
}

void SinarSim::reset(std::uint64_t seed, const Pose& start) {
  world_.reset(derive_seed(seed, {1}));
  sensor_rng_ = Rng(derive_seed(seed, {2}));
  motor_rng_ = Rng(derive_seed(seed, {3}));
  check_free(start, "reset");
  pose_ = start;
  pose_.heading = wrap_angle(pose_.heading);
  applied_ = {};
  steps_ = collisions_ = captures_ = 0;
  collided_ = captured_ = false;
  behaviour_ = 0.0;
}

void SinarSim::reset(std::uint64_t seed) { reset(seed, world_.spec().start); }

const Observation& SinarSim::sense() {
  sensors_.read(world_, pose_, options_.noise, sensor_rng_, distance_, colour_);
  obs_.distance = distance_;
  obs_.colour = colour_;
  obs_.pose = pose_;
  obs_.step = steps_;
  obs_.behaviour = behaviour_;
  obs_.collided = collided_;
  obs_.captured = captured_;
  obs_.held = false;
  return obs_;
}

StepOutcome SinarSim::step(const Action& action, bool hold) {
  StepOutcome out;
  const double r = options_.radius;
  if (hold) {
    applied_ = {};
  } else {
    const double lim = options_.max_turn_deg;
    double turn = std::clamp(action.turn_deg, -lim, lim);
    if (options_.turn_noise_deg > 0) turn = std::clamp(turn + options_.turn_noise_deg * motor_rng_.normal(), -lim, lim);
    double speed = options_.speed_mode == SpeedMode::Constant ? options_.constant_speed
                                                              : std::clamp(action.speed, 0.0, options_.max_speed);
    if (options_.speed_noise > 0) {
      const double top = options_.speed_mode == SpeedMode::Constant ? SegmentGrid::kMiss : options_.max_speed;
      speed = std::clamp(speed + options_.speed_noise * motor_rng_.normal(), 0.0, top);
    }
    applied_ = {turn, speed};
    const double heading = wrap_angle(pose_.heading + deg2rad(turn));
    const Vec2 dir = unit_vector(heading);
    const Vec2 from = pose_.position();
    const Vec2 to = from + speed * dir;
    pose_.heading = heading;
    if (speed > 0 && world_.blocked(from, to, r)) {
      out.collided = true;
      ++collisions_;
      const Vec2 back = from - options_.step_back * dir;
      if (options_.step_back > 0 && !world_.blocked(from, back, r)) {
        pose_.x = back.x;
        pose_.y = back.y;
      }
      const double c = options_.collision_turn_deg;
      pose_.heading = wrap_angle(pose_.heading + motor_rng_.sign() * deg2rad(motor_rng_.uniform(0.5 * c, c)));
    } else {
      pose_.x = to.x;
      pose_.y = to.y;
    }
  }
  out.captured = world_.capture(pose_.position(), r);
  if (out.captured >= 0) ++captures_;
  world_.advance(pose_.position(), r);
  collided_ = out.collided;
  captured_ = out.captured >= 0;
  ++steps_;
  return out;
}

void SinarSim::teleport(const Pose& pose) {
  check_free(pose, "teleport");
  pose_ = pose;
  pose_.heading = wrap_angle(pose_.heading);
}

}  // namespace rcnav::sims::sinar
