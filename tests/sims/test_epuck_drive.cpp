// e-puck kinematics: the thesis's speed conversions, wheels <-> Action, limits, exact arcs.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "rcnav/kernels/error.hpp"
#include "rcnav/sims/epuck/drive.hpp"
#include "rcnav/sims/epuck/model.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_sims_epuck_drive {

using namespace rcnav::sims;
using namespace rcnav::sims::epuck;

TEST_CASE("wheel radii reproduce the thesis's two speed conversions", "[epuck][drive]") {
  // Section 5.3.1 (simulated e-puck): 300 steps/s = 3.77 cm/s.
  const EpuckModel sim = epuck_model(Variant::Epuck3);
  CHECK(wheel_cm_per_s(sim, 300) == Approx(3.77).epsilon(0.001));
  // Section 4.2.1.3 (real e-puck): 385 steps/s = 5.08 cm/s and 15 steps/s = 0.198 cm/s.
  const EpuckModel real = epuck_model(Variant::Real);
  CHECK(wheel_cm_per_s(real, 385) == Approx(5.08).epsilon(0.001));
  CHECK(wheel_cm_per_s(real, 15) == Approx(0.198).epsilon(0.001));
  // 1,000 steps per revolution: one revolution advances 2 pi r.
  CHECK(wheel_cm_per_s(sim, 1000) == Approx(2 * std::numbers::pi * sim.wheel_radius));
  CHECK(wheel_steps_per_s(sim, wheel_cm_per_s(sim, 123.0)) == Approx(123.0));
}

TEST_CASE("variant table matches Tables 4.1 and B.2", "[epuck][drive]") {
  CHECK(epuck_model(Variant::Epuck1).ir.max_range == 5.0);
  CHECK(epuck_model(Variant::Epuck1).ir.noise_std == 1.5);
  CHECK(epuck_model(Variant::Epuck2).ir.max_range == 15.0);
  CHECK(epuck_model(Variant::Epuck2).ir.noise_std == 4.5);
  CHECK(epuck_model(Variant::Epuck3).ir.min_range == 5.0);
  CHECK(epuck_model(Variant::Epuck3).ir.max_range == 80.0);
  CHECK(epuck_model(Variant::Epuck3).max_wheel_speed == 300.0);
  CHECK(epuck_model(Variant::Epuck4).ir.max_range == 80.0);
  CHECK(epuck_model(Variant::TurretA).ir.max_range == 30.0);
  CHECK(epuck_model(Variant::TurretA).ir.noise_std == 3.0);
  CHECK(epuck_model(Variant::Real).ir.min_range == 4.0);
  CHECK(epuck_model(Variant::Real).ir.max_range == 30.0);
  CHECK(epuck_model(Variant::Real).control_dt == 0.2);
  // 11 steps of the Appendix A models last 704 ms.
  CHECK(11 * epuck_model(Variant::TurretA).control_dt == Approx(0.704));
  CHECK(2 * epuck_model(Variant::Epuck1).body_radius == 7.0);
  CHECK(2 * epuck_model(Variant::Epuck3).body_radius == 10.0);
  for (Variant v : {Variant::Epuck1, Variant::Epuck2, Variant::Epuck3, Variant::Epuck4, Variant::TurretA, Variant::Real}) {
    CHECK_NOTHROW(epuck_model(v).validate());
    CHECK(parse_variant(variant_name(v)) == v);
  }
  CHECK_FALSE(parse_variant("epuck9").has_value());
}

TEST_CASE("wheels_to_action and action_to_wheels are exact inverses", "[epuck][drive]") {
  const EpuckModel m = epuck_model(Variant::Epuck2);
  for (WheelSpeeds w : {WheelSpeeds{300, 300}, WheelSpeeds{-200, 200}, WheelSpeeds{100, 250}, WheelSpeeds{0, -40}}) {
    const Action a = wheels_to_action(m, w);
    const WheelSpeeds back = action_to_wheels(m, a);
    CHECK(back.left == Approx(w.left).margin(1e-9));
    CHECK(back.right == Approx(w.right).margin(1e-9));
  }
  // Equal wheels: no turn, distance = v dt. Opposite wheels: no distance, turn = 2 v dt / axle.
  const Action straight = wheels_to_action(m, {300, 300});
  CHECK(straight.turn_deg == 0.0);
  CHECK(straight.speed == Approx(300 * m.cm_per_step() * m.control_dt));
  const Action spin = wheels_to_action(m, {-100, 100});
  CHECK(spin.speed == Approx(0.0).margin(1e-12));
  CHECK(spin.turn_deg == Approx(rad2deg(2 * 100 * m.cm_per_step() / m.axle_length * m.control_dt)));
}

TEST_CASE("wheel limits clip to the maximum and round below the minimum", "[epuck][drive]") {
  const EpuckModel real = epuck_model(Variant::Real);
  const auto lim = [&](double w) { return limit_wheels(real, {w, -w}); };
  CHECK(lim(1000).left == 385);
  CHECK(lim(1000).right == -385);
  CHECK(lim(100).left == 100);
  CHECK(lim(10).left == 15);   // nearer to 15 than to 0
  CHECK(lim(10).right == -15);
  CHECK(lim(5).left == 0);     // nearer to 0
  CHECK(lim(0).left == 0);
  CHECK(limit_wheels(real, {std::nan(""), 1e300}).left == 0);
  CHECK(limit_wheels(real, {std::nan(""), 1e300}).right == 385);
}

TEST_CASE("integrate_arc follows the closed-form differential-drive arc", "[epuck][drive]") {
  const double axle = 5.3;
  // Straight: x advances v t.
  Pose p = integrate_arc({1, 2, 0.3}, 3, 3, axle, 2.0);
  CHECK(p.x == Approx(1 + 6 * std::cos(0.3)));
  CHECK(p.y == Approx(2 + 6 * std::sin(0.3)));
  CHECK(p.heading == Approx(0.3));
  // Turn in place: no displacement, heading += 2 v t / axle.
  p = integrate_arc({0, 0, 0}, -1, 1, axle, 1.5);
  CHECK(p.x == Approx(0).margin(1e-12));
  CHECK(p.y == Approx(0).margin(1e-12));
  CHECK(p.heading == Approx(2 * 1.5 / axle));
  // Arc of radius R = axle/2 (v_l + v_r)/(v_r - v_l) about the centre (0, R) from (0, 0).
  const double vl = 1, vr = 3, R = axle / 2 * (vl + vr) / (vr - vl);
  const double t = 4.0, theta = (vr - vl) / axle * t;
  p = integrate_arc({0, 0, 0}, vl, vr, axle, t);
  CHECK(p.x == Approx(R * std::sin(theta)));
  CHECK(p.y == Approx(R - R * std::cos(theta)));
  CHECK(p.heading == Approx(wrap_angle(theta)));
  // Splitting the time does not change the end pose.
  Pose q{0, 0, 0};
  for (int k = 0; k < 8; ++k) q = integrate_arc(q, vl, vr, axle, t / 8);
  CHECK(q.x == Approx(p.x));
  CHECK(q.y == Approx(p.y));
}

TEST_CASE("invalid models name the field", "[epuck][drive]") {
  EpuckModel m = epuck_model(Variant::Epuck2);
  m.wheel_radius = -1;
  CHECK_THROWS_WITH(m.validate(), Catch::Contains("wheel_radius"));
  m = epuck_model(Variant::Epuck2);
  m.ir.max_range = m.ir.min_range;
  CHECK_THROWS_WITH(m.validate(), Catch::Contains("max_range"));
  m = epuck_model(Variant::Real);
  m.read_groups = 3;
  CHECK_THROWS_WITH(m.validate(), Catch::Contains("read_groups"));
  m = epuck_model(Variant::Epuck2);
  m.sensors[0].offset = {10, 0};
  CHECK_THROWS_AS(m.validate(), rcnav::InvalidArgument);
}

}  // namespace rcnav_test_sims_epuck_drive
