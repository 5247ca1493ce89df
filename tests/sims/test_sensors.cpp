// Distance and colour sensors: hand-computed readings, normalisation and saturation at the
// 300 d.u. range, the colour encoding, and the noise model.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>

#include "rcnav/kernels/error.hpp"
#include "rcnav/sims/map.hpp"
#include "rcnav/sims/sensors.hpp"
#include "rcnav/sims/sinar/robot.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_sims_sensors {

using namespace rcnav::sims;

namespace {

// A 1000 x 1000 room with a blue wall, a yellow target and a red object placed at known
// distances from (500, 500).
std::shared_ptr<const WorldGeometry> room() {
  return std::make_shared<const WorldGeometry>(parse_map(R"(
[map]
name = "room"
size = [1000, 1000]
[[wall]]
rect = [0, 0, 1000, 1000]
[[wall]]
points = [[600, 0], [600, 1000]]
closed = false
[[object]]
name = "sign"
rect = [400, 550, 600, 560]
colour = "red"
[[target]]
rect = [300, 420, 320, 440]
)",
                                                          "room"));
}

}  // namespace

TEST_CASE("a fan spreads sensors uniformly over -90..+90 degrees", "[sims][sensors]") {
  const auto f = RaySensorArray::fan(17, 10, 300);
  REQUIRE(f.size() == 17);
  for (int i = 0; i < 17; ++i) REQUIRE(rad2deg(f.sensors()[i].angle) == Approx(-90 + 11.25 * i));
  REQUIRE(norm(f.sensors()[3].offset) == Approx(10));
  const auto three = RaySensorArray::fan(3, 10, 300);
  REQUIRE(rad2deg(three.sensors()[0].angle) == Approx(-90));
  REQUIRE(rad2deg(three.sensors()[1].angle) == Approx(0));
  REQUIRE(rad2deg(three.sensors()[2].angle) == Approx(90));
  REQUIRE(rad2deg(RaySensorArray::fan(1, 10, 300).sensors()[0].angle) == Approx(0));
  REQUIRE_THROWS_AS(RaySensorArray::fan(0, 10, 300), rcnav::InvalidArgument);
  REQUIRE_THROWS_AS(RaySensorArray::fan(3, 10, -300), rcnav::InvalidArgument);
}

TEST_CASE("noise-free readings match hand-computed geometry", "[sims][sensors]") {
  World w(room(), 1);
  // Robot of radius 10 at (500, 500) heading east (+x): the wall x = 600 is 90 d.u. from the
  // rim straight ahead; sensor k at angle a sees it at 100 / cos(a) - 10 while that is
  // within range 300, i.e. |a| < acos(100 / 310) = 71.2 degrees.
  const auto fan = RaySensorArray::fan(17, 10, 300);
  rcnav::Rng rng(1);
  std::vector<double> d(17), c(17);
  fan.read(w, {500, 500, 0}, SensorNoise{}, rng, d, c);
  for (int k = 0; k < 17; ++k) {
    const double a = fan.sensors()[k].angle;
    const double hit = 100.0 / std::cos(a) - 10.0;
    const double left_sign = (550.0 - 500.0 - 10.0 * std::sin(a)) / std::sin(a);  // the red plate's face y = 550
    const bool sees_sign = a > 0 && left_sign > 0 && 500 + 10 * std::cos(a) + left_sign * std::cos(a) <= 600;
    if (sees_sign) {
      REQUIRE(d[k] == Approx(std::min(left_sign, 300.0) / 300.0));
      REQUIRE(c[k] == Approx(left_sign <= 300 ? 1.0 : 0.0));
    } else if (std::abs(a) < std::acos(100.0 / 310.0)) {
      REQUIRE(d[k] == Approx(hit / 300.0));
      REQUIRE(c[k] == Approx(1.0 / 3.0));  // blue
    } else if (a < 0) {
      // Right side (south): the outer wall y = 0 is 490 d.u. away: saturated, nothing seen.
      REQUIRE(d[k] == 1.0);
      REQUIRE(c[k] == 0.0);
    }
  }
  // Straight ahead: exactly 90 d.u. -> 0.3.
  REQUIRE(d[8] == Approx(0.3));
}

TEST_CASE("readings saturate at the range and report 0 when touching", "[sims][sensors]") {
  World w(room(), 1);
  const auto fan = RaySensorArray::fan(1, 10, 300);
  // Heading west from (980, 500): the outer wall at x = 1000 is behind; the wall x = 600 is
  // 370 d.u. away from the rim: beyond the range.
  REQUIRE(fan.hit(w, {980, 500, std::numbers::pi}, 0).kind == HitKind::Nothing);
  rcnav::Rng rng(1);
  std::vector<double> d(1), c(1);
  fan.read(w, {980, 500, std::numbers::pi}, SensorNoise{}, rng, d, c);
  REQUIRE(d[0] == 1.0);
  REQUIRE(c[0] == 0.0);
  // Exactly at 300 from the rim: a hit at the range, reading 1 (and its colour).
  fan.read(w, {910, 500, std::numbers::pi}, SensorNoise{}, rng, d, c);
  REQUIRE(d[0] == Approx(1.0));
  REQUIRE(c[0] == Approx(1.0 / 3.0));
  // Rim touching the wall: 0.
  fan.read(w, {590, 500, 0}, SensorNoise{}, rng, d, c);
  REQUIRE(d[0] == Approx(0.0).margin(1e-12));
  // The yellow target straight ahead (west) at x = 320 from (420, 430): 100 - 10 = 90 d.u.
  fan.read(w, {420, 430, std::numbers::pi}, SensorNoise{}, rng, d, c);
  REQUIRE(d[0] == Approx(0.3));
  REQUIRE(colour_from_code(c[0]) == Colour::Yellow);
}

TEST_CASE("colour codes are evenly spaced and decode to their class", "[sims][sensors]") {
  REQUIRE(colour_code(Colour::None) == 0.0);
  REQUIRE(colour_code(Colour::Blue) == Approx(1.0 / 3));
  REQUIRE(colour_code(Colour::Yellow) == Approx(2.0 / 3));
  REQUIRE(colour_code(Colour::Red) == 1.0);
  for (Colour c : {Colour::None, Colour::Blue, Colour::Yellow, Colour::Red}) {
    REQUIRE(colour_from_code(colour_code(c) + 0.15) == c);
    REQUIRE(colour_from_code(colour_code(c) - 0.15) == c);
    REQUIRE(parse_colour(colour_name(c)) == c);
  }
  REQUIRE_FALSE(parse_colour("green").has_value());
}

TEST_CASE("sensor noise has the requested std and keeps readings between 0 and 1", "[sims][sensors]") {
  World w(room(), 1);
  const auto fan = RaySensorArray::fan(1, 10, 300);
  rcnav::Rng rng(9);
  std::vector<double> d(1), c(1);
  const int n = 20000;
  double s = 0, s2 = 0, cs2 = 0;
  for (int i = 0; i < n; ++i) {
    fan.read(w, {500, 500, 0}, SensorNoise{0.01, 0.05}, rng, d, c);  // true reading 0.3, blue
    s += d[0] - 0.3;
    s2 += (d[0] - 0.3) * (d[0] - 0.3);
    cs2 += (c[0] - 1.0 / 3) * (c[0] - 1.0 / 3);
  }
  REQUIRE(std::abs(s / n) < 4 * 0.01 / std::sqrt(n));
  REQUIRE(std::sqrt(s2 / n) == Approx(0.01).epsilon(0.03));
  REQUIRE(std::sqrt(cs2 / n) == Approx(0.05).epsilon(0.03));
  // Heavy noise (Table 4.1, 0.2) on a saturated reading is clipped to [0, 1].
  for (int i = 0; i < 1000; ++i) {
    fan.read(w, {980, 500, std::numbers::pi}, SensorNoise{0.2, 0.2}, rng, d, c);
    REQUIRE(d[0] >= 0.0);
    REQUIRE(d[0] <= 1.0);
    REQUIRE(c[0] >= 0.0);
    REQUIRE(c[0] <= 1.0);
  }
  REQUIRE_THROWS_AS((SensorNoise{-0.1, 0}.validate()), rcnav::InvalidArgument);
}

TEST_CASE("robot presets follow Table B.1", "[sims][sensors]") {
  using namespace rcnav::sims::sinar;
  REQUIRE(sinar1().sensors == 17);
  REQUIRE(sinar1().noise.distance_std == Approx(3.0 / 300));
  REQUIRE(sinar1().constant_speed == Approx(0.28));
  REQUIRE(sinar2().sensors == 3);
  REQUIRE(sinar3().sensors == 7);
  REQUIRE(sinar2().noise.distance_std == Approx(15.0 / 300));
  REQUIRE(sinar2().speed_mode == SpeedMode::Actuated);
  REQUIRE(sinar2().max_speed == 17);
  REQUIRE(sinar_ch4().noise.distance_std == Approx(60.0 / 300));
  for (const auto& o : {sinar1(), sinar2(), sinar3(), sinar_ch4()}) REQUIRE(o.range == 300);
  RobotOptions bad = sinar1();
  bad.range = -1;
  REQUIRE_THROWS_WITH(bad.validate(), Catch::Matchers::Contains("range"));
}

}  // namespace rcnav_test_sims_sensors
