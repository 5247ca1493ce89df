#include "rcnav/sims/epuck/model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "rcnav/kernels/error.hpp"

namespace rcnav::sims::epuck {
namespace {

constexpr std::array<double, 8> kAnglesDeg = {-18.0, -45.0, -90.0, -142.0, 142.0, 90.0, 45.0, 18.0};

void require(bool ok, std::string_view what, std::string_view field, double value, std::string_view rule) {
  if (!ok) throw InvalidArgument(fmt::format("{} {} must be {}, got {}", what, field, rule, value));
}

// Shared by the three turret variants of the simulator.
EpuckModel turret_model(Variant v) {
  EpuckModel m;
  m.variant = v;
  m.body_radius = 5.0;
  m.sensors = turret_sensor_layout(5.0);
  m.sensor_height = 6.5;
  m.chassis_mass = 0.18;
  m.body_height = 8.0;
  return m;
}

}  // namespace

std::string_view variant_name(Variant v) noexcept {
  switch (v) {
    case Variant::Epuck1: return "epuck1";
    case Variant::Epuck2: return "epuck2";
    case Variant::Epuck3: return "epuck3";
    case Variant::Epuck4: return "epuck4";
    case Variant::TurretA: return "turretA";
    case Variant::Real: return "real";
  }
  return "epuck2";
}

std::optional<Variant> parse_variant(std::string_view name) noexcept {
  for (Variant v : {Variant::Epuck1, Variant::Epuck2, Variant::Epuck3, Variant::Epuck4, Variant::TurretA, Variant::Real})
    if (variant_name(v) == name) return v;
  return std::nullopt;
}

double IrModel::normalise(double d) const noexcept {
  if (!(d > min_range)) return 0.0;  // also NaN-safe: a NaN distance reads as touching
  if (d >= max_range) return 1.0;
  return (d - min_range) / (max_range - min_range);
}

void IrModel::validate() const {
  require(min_range >= 0 && std::isfinite(min_range), "IR sensor", "min_range", min_range, ">= 0");
  require(max_range > min_range && std::isfinite(max_range), "IR sensor", "max_range", max_range, "> min_range");
  require(noise_std >= 0 && std::isfinite(noise_std), "IR sensor", "noise_std", noise_std, ">= 0");
  require(noise_rel >= 0 && std::isfinite(noise_rel), "IR sensor", "noise_rel", noise_rel, ">= 0");
  require(rays >= 1 && rays <= 4, "IR sensor", "rays", rays, "in [1, 4]");
  require(cone_deg >= 0 && cone_deg < 180, "IR sensor", "cone_deg", cone_deg, "in [0, 180)");
}

std::vector<RaySensor> stock_sensor_layout() {
  // Mount points of the e-puck's proximity sensors (x forward, y left, cm).
  static constexpr std::array<std::array<double, 2>, 8> kMount = {
      {{3.35, -1.05}, {2.3, -2.6}, {0.0, -3.3}, {-3.0, -1.8}, {-3.0, 1.8}, {0.0, 3.3}, {2.3, 2.6}, {3.35, 1.05}}};
  std::vector<RaySensor> s(8);
  for (std::size_t i = 0; i < 8; ++i) s[i] = {deg2rad(kAnglesDeg[i]), {kMount[i][0], kMount[i][1]}};
  return s;
}

std::vector<RaySensor> turret_sensor_layout(double radius_cm) {
  std::vector<RaySensor> s(8);
  for (std::size_t i = 0; i < 8; ++i) {
    const double a = deg2rad(kAnglesDeg[i]);
    s[i] = {a, radius_cm * unit_vector(a)};
  }
  return s;
}

double EpuckModel::cm_per_step() const noexcept { return 2.0 * std::numbers::pi * wheel_radius / steps_per_revolution; }

void EpuckModel::validate() const {
  const std::string_view w = "e-puck model";
  const auto positive = [&](double x, std::string_view f) { require(x > 0 && std::isfinite(x), w, f, x, "> 0"); };
  positive(body_radius, "body_radius");
  positive(wheel_radius, "wheel_radius");
  positive(axle_length, "axle_length");
  require(axle_length < 2 * body_radius, w, "axle_length", axle_length, "< the body diameter");
  positive(steps_per_revolution, "steps_per_revolution");
  positive(max_wheel_speed, "max_wheel_speed");
  require(min_wheel_speed >= 0 && min_wheel_speed <= max_wheel_speed, w, "min_wheel_speed", min_wheel_speed,
          "in [0, max_wheel_speed]");
  require(!sensors.empty(), w, "sensors (count)", 0, ">= 1");
  require(sensors.size() * static_cast<std::size_t>(std::max(1, ir.rays)) <= 32, w, "sensors * ir.rays",
          static_cast<double>(sensors.size()) * ir.rays, "<= 32");
  for (const auto& s : sensors) {
    require(std::isfinite(s.angle), w, "sensor angle", s.angle, "finite");
    // The stock mounts lie up to 0.01 cm outside the 7 cm body: allow a millimetre.
    require(norm(s.offset) <= body_radius + 0.1, w, "sensor mount distance", norm(s.offset), "<= body_radius + 0.1");
  }
  positive(sensor_height, "sensor_height");
  ir.validate();
  positive(control_dt, "control_dt");
  const int n = static_cast<int>(sensors.size());
  require(read_groups >= 0 && (read_groups == 0 || n % read_groups == 0), w, "read_groups", read_groups,
          "0 or a divisor of the number of sensors");
  require(read_interval >= 0 && read_groups * read_interval <= control_dt + 1e-12, w, "read_interval", read_interval,
          ">= 0 with read_groups * read_interval <= control_dt");
  require(camera_xy_std >= 0 && std::isfinite(camera_xy_std), w, "camera_xy_std", camera_xy_std, ">= 0");
  require(camera_heading_std_deg >= 0 && std::isfinite(camera_heading_std_deg), w, "camera_heading_std_deg",
          camera_heading_std_deg, ">= 0");
  positive(chassis_mass, "chassis_mass");
  positive(wheel_mass, "wheel_mass");
  positive(body_height, "body_height");
}

EpuckModel epuck_model(Variant v) {
  EpuckModel m;
  switch (v) {
    case Variant::Epuck1:
      m.ir = {0.0, 5.0, 1.5, 0.0};
      break;
    case Variant::Epuck2:
      m.ir = {0.0, 15.0, 4.5, 0.0};
      break;
    case Variant::Epuck3:
      m = turret_model(v);
      m.ir = {5.0, 80.0, 3.0, 0.0};
      m.max_wheel_speed = 300.0;
      break;
    case Variant::Epuck4:
      m = turret_model(v);
      m.ir = {0.0, 80.0, 3.0, 0.0};
      m.control_dt = 0.064;
      break;
    case Variant::TurretA:
      m = turret_model(v);
      m.ir = {0.0, 30.0, 3.0, 0.0};
      m.control_dt = 0.064;
      break;
    case Variant::Real:
      m = turret_model(v);
      m.wheel_radius = 2.1;
      m.ir = {4.0, 30.0, 0.3, 0.02, 3, 30.0};
      m.max_wheel_speed = 385.0;
      m.min_wheel_speed = 15.0;
      m.control_dt = 0.2;
      m.read_groups = 4;
      m.read_interval = 0.025;
      m.camera_xy_std = 0.5;
      m.camera_heading_std_deg = 1.0;
      break;
  }
  m.variant = v;
  return m;
}

}  // namespace rcnav::sims::epuck
