// e-puck infra-red sensors: readings against hand-computed distances (ODE rays and the 2D
// ray cast), saturation, minimum range, noise statistics, staggered reading, camera noise.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <vector>

#include "rcnav/sims/epuck/sim.hpp"
#include "rcnav/sims/map.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_sims_epuck_sensors {

using namespace rcnav::sims;
using namespace rcnav::sims::epuck;

namespace {

// A 100 x 100 cm square room.
std::shared_ptr<const WorldGeometry> square_room() {
  return std::make_shared<const WorldGeometry>(parse_map(R"(
[map]
name = "square"
unit = "cm"
size = [100, 100]
[start]
at = [50, 50]
[[wall]]
rect = [0, 0, 100, 100]
)",
                                                         "square"));
}

// Distance from o along unit direction d to the boundary of the square [0, 100]^2 (o inside).
double to_square(Vec2 o, Vec2 d) {
  double t = 1e300;
  if (d.x > 1e-12) t = std::min(t, (100 - o.x) / d.x);
  if (d.x < -1e-12) t = std::min(t, (0 - o.x) / d.x);
  if (d.y > 1e-12) t = std::min(t, (100 - o.y) / d.y);
  if (d.y < -1e-12) t = std::min(t, (0 - o.y) / d.y);
  return t;
}

EpuckOptions quiet(Variant v, Dynamics dyn) {
  EpuckOptions o;
  o.model = epuck_model(v);
  o.dynamics = dyn;
  o.slip_noise = 0;
  o.sensor_noise = false;
  return o;
}

}  // namespace

TEST_CASE("IR readings equal hand-computed distances to the walls", "[epuck][sensors]") {
  const auto geo = square_room();
  const Pose pose{30, 40, deg2rad(70)};
  for (Dynamics dyn : {Dynamics::Physics, Dynamics::Kinematic}) {
    for (Variant v : {Variant::Epuck3, Variant::Epuck4}) {
      EpuckSim sim(geo, quiet(v, dyn), 1, pose);
      const EpuckModel& m = sim.options().model;
      const Observation& obs = sim.sense();
      for (std::size_t i = 0; i < m.sensors.size(); ++i) {
        // Mount point on the turret rim at the sensor's angle, ray along that angle.
        const double a = pose.heading + m.sensors[i].angle;
        const Vec2 o{pose.x + m.body_radius * std::cos(a), pose.y + m.body_radius * std::sin(a)};
        const double d = to_square(o, {std::cos(a), std::sin(a)});
        // ODE walls are boxes 1 um thick centred on the map's segments: hits come up to
        // 0.5 um / sin(incidence) early.
        const double tol = dyn == Dynamics::Physics ? 1e-3 : 1e-9;
        INFO("variant " << variant_name(v) << " physics " << (dyn == Dynamics::Physics) << " sensor " << i << " distance " << d);
        if (d < m.ir.max_range) CHECK(sim.raw_distance(static_cast<int>(i)) == Approx(d).margin(tol));
        else CHECK(std::isinf(sim.raw_distance(static_cast<int>(i))));
        CHECK(obs.distance[i] == Approx(m.ir.normalise(d)).margin(tol));
      }
    }
  }
  // Literal values: the robot at the centre heading east, front-right sensor (-18 deg) of the
  // turret sees the wall x = 100 at 50 / cos 18 - 5 = 47.573 cm: (47.573 - 5) / 75 = 0.56764.
  EpuckSim sim(geo, quiet(Variant::Epuck3, Dynamics::Physics), 1, {50, 50, 0});
  CHECK(sim.raw_distance(0) == Approx(50 / std::cos(deg2rad(18)) - 5).margin(1e-3));
  CHECK(sim.sense().distance[0] == Approx(0.567642).epsilon(1e-5));
  CHECK(sim.sense().distance[2] == Approx((45.0 - 5.0) / 75.0).margin(1e-5));  // -90 deg: wall y = 0
}

TEST_CASE("ODE rays and the 2D ray cast agree on the stock e-puck", "[epuck][sensors]") {
  const auto geo = square_room();
  for (double heading : {0.0, 0.4, -2.0, 3.0}) {
    const Pose pose{8 + 20 * std::fabs(heading), 9, heading};
    EpuckSim ode(geo, quiet(Variant::Epuck2, Dynamics::Physics), 1, pose);
    EpuckSim flat(geo, quiet(Variant::Epuck2, Dynamics::Kinematic), 1, pose);
    const auto a = std::vector<double>(ode.sense().distance.begin(), ode.sense().distance.end());
    const auto b = std::vector<double>(flat.sense().distance.begin(), flat.sense().distance.end());
    for (std::size_t i = 0; i < a.size(); ++i) CHECK(a[i] == Approx(b[i]).margin(1e-4));
  }
}

TEST_CASE("readings saturate at the range and read 0 below the minimum range", "[epuck][sensors]") {
  const auto geo = square_room();
  // e-puck 1 (range 5 cm) in the middle of the room sees nothing.
  EpuckSim far(geo, quiet(Variant::Epuck1, Dynamics::Physics), 1, {50, 50, 0});
  for (double r : far.sense().distance) CHECK(r == 1.0);
  CHECK(std::isinf(far.raw_distance(0)));
  // e-puck 3 (range [5, 80] cm) 2 cm from the wall: its side sensor reads 0.
  EpuckSim near(geo, quiet(Variant::Epuck3, Dynamics::Physics), 1, {50, 7, 0});  // body radius 5: rim 2 cm from y = 0
  CHECK(near.raw_distance(2) == Approx(2.0).margin(1e-3));
  CHECK(near.sense().distance[2] == 0.0);
  // e-puck 1 at 3 cm from the wall: 3 / 5 = 0.6 on the sensor facing it (stock mount at y = -3.3).
  EpuckSim close(geo, quiet(Variant::Epuck1, Dynamics::Physics), 1, {50, 6.3, 0});
  CHECK(close.sense().distance[2] == Approx(3.0 / 5.0).margin(1e-3));
}

TEST_CASE("sensor noise has the documented Gaussian statistics", "[epuck][sensors]") {
  const auto geo = square_room();
  EpuckOptions o = quiet(Variant::TurretA, Dynamics::Kinematic);  // range 30 cm, N(0, 3 cm)
  o.sensor_noise = true;
  EpuckSim sim(geo, o, 42, {50, 20, 0});  // sensor 2 (-90 deg) 15 cm from the wall y = 0
  const int n = 4000;
  double sum = 0, sum2 = 0;
  for (int k = 0; k < n; ++k) {
    const double r = sim.sense().distance[2];
    sum += r;
    sum2 += r * r;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  CHECK(mean == Approx(15.0 / 30.0).margin(4 * 0.1 / std::sqrt(n)));
  CHECK(sd == Approx(3.0 / 30.0).epsilon(0.06));
  // Without noise the same reading is exact, and the same seed repeats the same draws.
  EpuckSim a(geo, o, 7, {50, 20, 0}), b(geo, o, 7, {50, 20, 0});
  for (int k = 0; k < 10; ++k) CHECK(a.sense().distance[2] == b.sense().distance[2]);
}

TEST_CASE("the real e-puck reads its sensors in 4 pairs while moving", "[epuck][sensors]") {
  const auto geo = square_room();
  EpuckOptions o = quiet(Variant::Real, Dynamics::Kinematic);
  o.model.camera_xy_std = o.model.camera_heading_std_deg = 0;
  const Pose start{15, 15, 0.3};  // near a corner: every sensor sees a wall within 30 cm
  EpuckSim sim(geo, o, 1, start);
  const WheelSpeeds w{-150, 150};
  sim.step_wheels(w);
  const std::vector<double> seen(sim.sense().distance.begin(), sim.sense().distance.end());
  const EpuckModel& m = o.model;
  const double vl = wheel_cm_per_s(m, w.left), vr = wheel_cm_per_s(m, w.right);
  EpuckOptions still = o;
  still.model.read_groups = 0;
  for (int g = 0; g < 4; ++g) {
    // Group g = sensors g and g + 4, read at 100 + 25 g ms into the 200 ms step.
    const double t = 0.2 - (4 - g) * 0.025;
    EpuckSim probe(geo, still, 1, integrate_arc(start, vl, vr, m.axle_length, t));
    const Observation& obs = probe.sense();
    for (int i : {g, g + 4}) CHECK(seen[static_cast<std::size_t>(i)] == Approx(obs.distance[static_cast<std::size_t>(i)]).margin(1e-12));
  }
  // The pose after the step is the end of the 200 ms arc, and the last pair was read 25 ms before.
  const Pose end = integrate_arc(start, vl, vr, m.axle_length, 0.2);
  CHECK(sim.true_pose().heading == Approx(end.heading));
  EpuckSim at_end(geo, still, 1, end);
  CHECK(seen[3] != Approx(at_end.sense().distance[3]).margin(1e-6));
}

TEST_CASE("the overhead camera reports the pose with Gaussian noise", "[epuck][sensors]") {
  const auto geo = square_room();
  EpuckOptions o = quiet(Variant::Real, Dynamics::Kinematic);
  EpuckSim sim(geo, o, 3, {50, 50, 0});
  const int n = 2000;
  double sx = 0, sx2 = 0, sh2 = 0;
  for (int k = 0; k < n; ++k) {
    sim.step_wheels({0, 0});
    const double ex = sim.pose().x - sim.true_pose().x, eh = wrap_angle(sim.pose().heading - sim.true_pose().heading);
    sx += ex;
    sx2 += ex * ex;
    sh2 += eh * eh;
    CHECK(sim.sense().pose.x == sim.pose().x);
  }
  CHECK(sx / n == Approx(0).margin(4 * 0.5 / std::sqrt(n)));
  CHECK(std::sqrt(sx2 / n) == Approx(0.5).epsilon(0.08));
  CHECK(std::sqrt(sh2 / n) == Approx(deg2rad(1.0)).epsilon(0.08));
}

TEST_CASE("a body pressed into a wall reads 0, not the far side", "[epuck][sensors]") {
  const auto geo = square_room();
  EpuckOptions o = quiet(Variant::Epuck4, Dynamics::Physics);
  EpuckSim sim(geo, o, 1, {50, 50, 0});
  double worst = 1.0;
  for (int k = 0; k < 300; ++k) {
    sim.step_wheels({1000, 1000});  // full speed into the wall x = 100
    if (sim.true_pose().x > 90) worst = std::min(worst, 1.0 - sim.sense().distance[0]);
  }
  CHECK(sim.true_pose().x > 94.0);
  CHECK(sim.true_pose().x < 100.0 - 5.0 + 0.5);  // pressed at most 0.5 cm into the wall
  CHECK(sim.sense().distance[0] < 0.01);
  CHECK(sim.sense().distance[7] < 0.01);
  CHECK(worst > 0.9);
}

}  // namespace rcnav_test_sims_epuck_sensors
