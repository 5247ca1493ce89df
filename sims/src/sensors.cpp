#include "rcnav/sims/sensors.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "rcnav/kernels/error.hpp"

namespace rcnav::sims {

void SensorNoise::validate() const {
  // Readings are normalised to [0, 1]: a larger std would drown every reading.
  if (!(distance_std >= 0.0 && distance_std <= 1.0))
    throw InvalidArgument(fmt::format("sensor noise distance_std must be in [0, 1], got {}", distance_std));
  if (!(colour_std >= 0.0 && colour_std <= 1.0))
    throw InvalidArgument(fmt::format("sensor noise colour_std must be in [0, 1], got {}", colour_std));
}

RaySensorArray::RaySensorArray(std::vector<RaySensor> sensors, double range) : sensors_(std::move(sensors)), range_(range) {
  if (!(range > 0.0 && std::isfinite(range)))
    throw InvalidArgument(fmt::format("sensor range must be > 0, got {}", range));
  if (sensors_.empty()) throw InvalidArgument("a sensor array needs at least one sensor");
  for (const auto& s : sensors_) {
    cos_.push_back(std::cos(s.angle));
    sin_.push_back(std::sin(s.angle));
  }
}

RaySensorArray RaySensorArray::fan(int n, double body_radius, double range, double first_deg, double last_deg) {
  if (n < 1) throw InvalidArgument(fmt::format("number of sensors must be >= 1, got {}", n));
  if (!(body_radius >= 0.0)) throw InvalidArgument(fmt::format("body radius must be >= 0, got {}", body_radius));
  std::vector<RaySensor> s(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double deg = n == 1 ? 0.5 * (first_deg + last_deg) : first_deg + (last_deg - first_deg) * i / (n - 1);
    s[static_cast<std::size_t>(i)].angle = deg2rad(deg);
    s[static_cast<std::size_t>(i)].offset = body_radius * unit_vector(deg2rad(deg));
  }
  return RaySensorArray(std::move(s), range);
}

void RaySensorArray::ray(const Pose& pose, int i, Vec2* origin, Vec2* dir) const noexcept {
  const double c = std::cos(pose.heading), s = std::sin(pose.heading);
  const auto k = static_cast<std::size_t>(i);
  *origin = pose.position() + rotate(sensors_[k].offset, c, s);
  *dir = rotate({cos_[k], sin_[k]}, c, s);
}

RayHit RaySensorArray::hit(const World& world, const Pose& pose, int i) const noexcept {
  Vec2 o, d;
  ray(pose, i, &o, &d);
  return world.cast(o, d, range_);
}

void RaySensorArray::read(const World& world, const Pose& pose, const SensorNoise& noise, Rng& rng,
                          std::span<double> distance, std::span<double> colour) const {
  const double c = std::cos(pose.heading), s = std::sin(pose.heading);
  const Vec2 p = pose.position();
  const bool with_colour = !colour.empty();
  const double inv_range = 1.0 / range_;
  for (std::size_t k = 0; k < sensors_.size(); ++k) {
    const Vec2 o = p + rotate(sensors_[k].offset, c, s);
    const Vec2 d = rotate({cos_[k], sin_[k]}, c, s);
    const RayHit h = world.cast(o, d, range_);
    double dist = h.kind == HitKind::Nothing ? 1.0 : std::min(h.distance * inv_range, 1.0);
    if (noise.distance_std > 0.0) dist = std::clamp(dist + noise.distance_std * rng.normal(), 0.0, 1.0);
    distance[k] = dist;
    if (with_colour) {
      double code = colour_code(h.kind == HitKind::Nothing ? Colour::None : h.colour);
      if (noise.colour_std > 0.0) code = std::clamp(code + noise.colour_std * rng.normal(), 0.0, 1.0);
      colour[k] = code;
    }
  }
}

}  // namespace rcnav::sims
