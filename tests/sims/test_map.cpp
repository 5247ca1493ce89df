// Map files: the format, its error messages (file, line, key), and the shipped worlds.
#include <catch2/catch.hpp>

#include <string>

#include "rcnav/kernels/error.hpp"
#include "rcnav/sims/map.hpp"
#include "rcnav/sims/world.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_sims_map {

using namespace rcnav::sims;
using Catch::Matchers::Contains;

namespace {

const char* kSmall = R"(
location = [{label = 1, at = [10, 10]}, {label = 2, at = [90, 40]}]

[map]
name = "box"
unit = "cm"
size = [100, 50]

[start]
at = [20, 25]
heading_deg = 90

[targets]
policy = "one_random"

[[wall]]
rect = [0, 0, 100, 50]

[[wall]]
points = [[50, 0], [50, 20]]
closed = false
colour = "red"

[[target]]
name = "t"
rect = [80, 20, 90, 30]

[[blinker]]
rect = [60, 30, 70, 40]
on_steps = [5, 10]
off_steps = [2, 3]
start_on = false

[[mover]]
at = [30, 40]
radius = 4
speed = 0.5

[[room]]
label = 1
rect = [0, 0, 50, 50]

[[event]]
label = 3
rect = [40, 20, 60, 50]
heading_deg = [-45, 45]
duration = 7

[[region]]
name = "goal"
rect = [90, 0, 100, 10]
)";

std::string error_of(const std::string& text) {
  try {
    parse_map(text, "bad.toml");
  } catch (const rcnav::InvalidArgument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a map file with every kind of entry is read", "[sims][map]") {
  const MapSpec m = parse_map(kSmall, "small.toml");
  REQUIRE(m.name == "box");
  REQUIRE(m.unit == LengthUnit::Centimetre);
  REQUIRE(m.width == 100);
  REQUIRE(m.height == 50);
  REQUIRE(m.start.heading == Approx(std::numbers::pi / 2));
  REQUIRE(m.target_policy == TargetPolicy::OneRandom);
  REQUIRE(m.walls.size() == 2);
  REQUIRE(m.walls[0].shape.segments().size() == 4);
  REQUIRE(m.walls[1].shape.segments().size() == 1);  // open polyline
  REQUIRE(m.walls[1].colour == Colour::Red);
  REQUIRE(m.walls[1].line == 19);  // the line of its [[wall]] header
  REQUIRE(m.targets.size() == 1);
  REQUIRE(m.blinkers.at(0).on_min == 5);
  REQUIRE(m.blinkers.at(0).off_max == 3);
  REQUIRE_FALSE(m.blinkers.at(0).start_on);
  REQUIRE(m.movers.at(0).radius == 4);
  REQUIRE(m.locations.size() == 2);
  REQUIRE(m.rooms.at(0).shape.contains({10, 10}));
  REQUIRE(m.events.at(0).duration == 7);
  REQUIRE(m.find_region("goal") != nullptr);
  REQUIRE(m.find_region("nope") == nullptr);
}

TEST_CASE("bad map files name the file, the line and the key", "[sims][map]") {
  const std::string head = "[map]\nname = \"x\"\nsize = [10, 10]\n";
  SECTION("unknown key") {
    const auto msg = error_of(head + "[[wall]]\nrect = [0, 0, 10, 10]\ncolr = \"blue\"\n");
    REQUIRE_THAT(msg, Contains("bad.toml:6:") && Contains("unknown key 'colr'") && Contains("[[wall]]"));
  }
  SECTION("unknown table") {
    REQUIRE_THAT(error_of(head + "[[walls]]\nrect = [0, 0, 10, 10]\n"), Contains("unknown key 'walls'") && Contains(":4:"));
  }
  SECTION("malformed TOML") {
    REQUIRE_THAT(error_of(head + "[[wall]]\nrect = [0, 0, 10\n"), Contains("bad.toml:5:") && Contains("malformed TOML"));
  }
  SECTION("wrong type") {
    REQUIRE_THAT(error_of(head + "[[wall]]\nrect = \"box\"\n"), Contains(":5:") && Contains("'rect'"));
  }
  SECTION("missing name") {
    REQUIRE_THAT(error_of("[map]\nsize = [1, 1]\n"), Contains("'name'"));
  }
  SECTION("bad unit") {
    REQUIRE_THAT(error_of("[map]\nname = \"x\"\nunit = \"ft\"\nsize = [1, 1]\n[[wall]]\nrect = [0, 0, 1, 1]\n"),
                 Contains(":3:") && Contains("'unit'") && Contains("ft"));
  }
  SECTION("empty world") {
    REQUIRE_THAT(error_of(head), Contains("empty world"));
  }
  SECTION("degenerate rectangle") {
    REQUIRE_THAT(error_of(head + "[[wall]]\nrect = [5, 0, 5, 10]\n"), Contains(":5:") && Contains("x1 > x0"));
  }
  SECTION("duplicate location label") {
    REQUIRE_THAT(error_of(head + "[[wall]]\nrect = [0, 0, 10, 10]\n[[location]]\nlabel = 1\nat = [1, 1]\n[[location]]\nlabel = 1\nat = [2, 2]\n"),
                 Contains(":9:") && Contains("used twice"));
  }
  SECTION("negative size") {
    REQUIRE_THAT(error_of("[map]\nname = \"x\"\nsize = [-1, 10]\n"), Contains("'size'") && Contains("positive"));
  }
  SECTION("bad blinker period") {
    REQUIRE_THAT(error_of(head + "[[blinker]]\nrect = [0, 0, 1, 1]\non_steps = [10, 5]\n"), Contains(":6:") && Contains("on_steps"));
  }
  SECTION("mover inside a wall") {
    const auto text = head + "[[wall]]\nrect = [0, 0, 10, 10]\n[[mover]]\nat = [1, 5]\nradius = 2\n";
    REQUIRE_THROWS_WITH(WorldGeometry(parse_map(text, "bad.toml")), Contains("bad.toml:6:") && Contains("overlaps a wall"));
  }
}

TEST_CASE("a missing map file is an I/O error", "[sims][map]") {
  REQUIRE_THROWS_AS(load_map("/nonexistent/map.toml"), rcnav::IoError);
  REQUIRE_THROWS_AS(load_world("no_such_world"), rcnav::InvalidArgument);
}

TEST_CASE("every shipped world loads and matches the thesis facts", "[sims][map]") {
  SECTION("S1: two targets, restore the other") {
    const MapSpec m = load_world("S1");
    REQUIRE(m.targets.size() == 2);
    REQUIRE(m.target_policy == TargetPolicy::RestoreOthers);
  }
  SECTION("T-mazes: B's corridor is twice A's, left wall at x = 300, two hidden signs") {
    const MapSpec a = load_world("tmazeA"), b = load_world("tmazeB");
    const Box ca = a.find_region("corridor")->shape.bounds(), cb = b.find_region("corridor")->shape.bounds();
    REQUIRE(ca.lo.x == 300);
    REQUIRE(cb.lo.x == 300);
    REQUIRE((cb.hi.y - cb.lo.y) == Approx(2 * (ca.hi.y - ca.lo.y)));
    for (const MapSpec* m : {&a, &b}) {
      REQUIRE(m->objects.size() == 2);
      for (const auto& o : m->objects) {
        REQUIRE(o.colour == Colour::Red);
        REQUIRE_FALSE(o.visible);
      }
    }
  }
}

}  // namespace rcnav_test_sims_map
