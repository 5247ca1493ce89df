#pragma once
// Ray-cast distance and colour sensors, robot-independent: a sensor is a mount point and a
// direction in the body frame (x forward, y left); it reports the distance from its mount
// point to the first thing its ray hits, normalised by its range, and the colour of it.
//
// Readings (SINAR convention, thesis 3.2.1): distance 0 = touching, 1 = at or beyond the
// range (saturated) or nothing; colour codes as in colour.hpp (nothing beyond the range).
// Gaussian noise N(0, std) is added in normalised units, then readings are clipped to [0, 1].
#include <span>
#include <vector>

#include "rcnav/kernels/random.hpp"
#include "rcnav/sims/world.hpp"

namespace rcnav::sims {

struct RaySensor {
  double angle = 0.0;  // direction, radians from the heading (+ = left)
  Vec2 offset;         // mount point in the body frame
};

// Standard deviations of the sensor noise in normalised units (fraction of the range):
// 0.01 = N(0, 3 d.u.) for a 300 d.u. range.
struct SensorNoise {
  double distance_std = 0.0;
  double colour_std = 0.0;
  void validate() const;  // both >= 0 and finite
};

class RaySensorArray {
 public:
  RaySensorArray() = default;
  RaySensorArray(std::vector<RaySensor> sensors, double range);
  // n sensors spread uniformly from `first_deg` to `last_deg` (one sensor: straight ahead),
  // mounted on the rim of a circular body of `body_radius`: SINAR's frontal fan.
  static RaySensorArray fan(int n, double body_radius, double range, double first_deg = -90.0, double last_deg = 90.0);

  int size() const noexcept { return static_cast<int>(sensors_.size()); }
  double range() const noexcept { return range_; }
  const std::vector<RaySensor>& sensors() const noexcept { return sensors_; }
  // Ray origin and unit direction of sensor i at `pose`, in the world frame.
  void ray(const Pose& pose, int i, Vec2* origin, Vec2* dir) const noexcept;

  // Fills distance[i] and colour[i] (colour may be empty: not read) for every sensor.
  // Noise is drawn from `rng` only for a positive std, distance then colour, sensor by sensor.
  void read(const World& world, const Pose& pose, const SensorNoise& noise, Rng& rng, std::span<double> distance,
            std::span<double> colour) const;
  // Noise-free raw hits (distance in map units), e.g. for plots and tests.
  RayHit hit(const World& world, const Pose& pose, int i) const noexcept;

 private:
  std::vector<RaySensor> sensors_;
  std::vector<double> cos_, sin_;  // of each sensor's angle, so a step needs one sin/cos
  double range_ = 0.0;
};

}  // namespace rcnav::sims
