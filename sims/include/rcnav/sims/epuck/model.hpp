#pragma once
// The e-puck robot models of the thesis (4.2.1, 5.3.1, A.2.2, B.2; Tables 4.1 and B.2):
// body, wheels, motors, infra-red sensors and timing of each variant, as plain data.
// docs/epuck.md explains every number and which ones are rcnav's choices.
//
// Frames and units: lengths in centimetres (e-puck maps are in cm), body frame x forward and
// y to the left, angles counter-clockwise; wheel speeds in motor steps per second, 1,000 steps
// per wheel revolution (positive = forward).
//
//   variant  body              IR range     IR noise (std)        wheels        step
//   epuck1   original, 7 cm    (0, 5] cm    1.5 cm                +-1000 st/s   32 ms
//   epuck2   original, 7 cm    (0, 15] cm   4.5 cm                +-1000 st/s   32 ms
//   epuck3   turret, 10 cm     [5, 80] cm   3 cm (rcnav)          +-300 st/s    32 ms
//   epuck4   turret, 10 cm     (0, 80] cm   3 cm (rcnav)          +-1000 st/s   64 ms
//   turretA  turret, 10 cm     (0, 30] cm   3 cm                  +-1000 st/s   64 ms
//   real     turret, 10 cm     [4, 30] cm   0.3 cm + 2 % (rcnav)  +-[15, 385]   200 ms
// (the real turret's sensors are beams of 3 rays over 30 degrees, the others single rays)
// Wheel radius 2.00 cm for the simulated models (300 steps/s = 3.77 cm/s, Section 5.3.1) and
// 2.10 cm for the real stand-in (385 steps/s = 5.08 cm/s, Section 4.2.1.3).
#include <optional>
#include <string_view>
#include <vector>

#include "rcnav/sims/sensors.hpp"

namespace rcnav::sims::epuck {

enum class Variant { Epuck1, Epuck2, Epuck3, Epuck4, TurretA, Real };
std::string_view variant_name(Variant v) noexcept;  // "epuck1", ..., "turretA", "real"
std::optional<Variant> parse_variant(std::string_view name) noexcept;

// Response of one infra-red distance sensor: the distance d from its mount point to the first
// wall along its ray is clamped to [min_range, max_range] and mapped linearly to [0, 1]
// (0 = at or closer than min_range, 1 = at or beyond max_range or nothing). Noise
// N(0, noise_std + noise_rel * d) cm is added to min(d, max_range) before clamping, so a
// saturated sensor still reads 1 half of the time. A sensor may cast `rays` rays spread
// evenly over a cone of cone_deg degrees and report the nearest hit (a beam, not a line:
// it sees a wall's end that a single ray would miss).
struct IrModel {
  double min_range = 0.0;  // cm
  double max_range = 5.0;  // cm
  double noise_std = 0.0;  // cm
  double noise_rel = 0.0;  // fraction of the distance
  int rays = 1;            // rays per sensor (1 = a single ray along the sensor's axis)
  double cone_deg = 0.0;   // full angle covered by the rays
  double normalise(double distance_cm) const noexcept;
  void validate() const;  // InvalidArgument naming the field
};

// The 8 sensors of the stock e-puck, ps0..ps7, mounted on the original body (cm, radians):
// -18, -45, -90, -142, +142, +90, +45, +18 degrees (ps0 front right, ps7 front left).
std::vector<RaySensor> stock_sensor_layout();
// The same 8 directions on the rim of a turret of radius `radius_cm`.
std::vector<RaySensor> turret_sensor_layout(double radius_cm);

struct EpuckModel {
  Variant variant = Variant::Epuck2;
  double body_radius = 3.5;         // cm: collision circle of the body (turret included)
  double wheel_radius = 2.0;        // cm
  double axle_length = 5.3;         // cm, distance between the two wheels' contact points
  double steps_per_revolution = 1000.0;
  double max_wheel_speed = 1000.0;  // steps/s: |command| is clipped to it
  double min_wheel_speed = 0.0;     // steps/s: a nonzero |command| below it becomes 0 (under
                                    // half of it) or +-min_wheel_speed (real e-puck: 15)
  std::vector<RaySensor> sensors = stock_sensor_layout();
  double sensor_height = 3.0;       // cm above the floor (only the physics scene uses it)
  IrModel ir;
  double control_dt = 0.032;        // s per step (one sense-act iteration)
  // Staggered reading (real e-puck): the sensors are read in `read_groups` groups of
  // sensors (i, i + n/groups, ...) at `read_interval` apart, the last group read_interval
  // before the end of a step, while the robot moves. 0 = all sensors at the end of the step.
  int read_groups = 0;
  double read_interval = 0.025;     // s
  // Overhead camera (real e-puck): pose reported with Gaussian noise; 0 = exact pose.
  double camera_xy_std = 0.0;       // cm
  double camera_heading_std_deg = 0.0;
  double chassis_mass = 0.13;       // kg (without the wheels)
  double wheel_mass = 0.01;         // kg each
  double body_height = 5.0;         // cm (inertia of the chassis)

  // Forward distance per motor step (cm): 2 pi r / steps_per_revolution.
  double cm_per_step() const noexcept;
  void validate() const;  // InvalidArgument naming the field and value
};

EpuckModel epuck_model(Variant v);

}  // namespace rcnav::sims::epuck
