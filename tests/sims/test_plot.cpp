// SVG figures: well-formed, carry every map element, and count mispredictions right.
#include <catch2/catch.hpp>

#include <memory>
#include <string>

#include "rcnav/kernels/error.hpp"
#include "rcnav/sims/map.hpp"
#include "rcnav/sims/plot.hpp"
#include "rcnav/sims/rollout.hpp"
#include "rcnav/sims/sinar/reactive.hpp"
#include "rcnav/sims/sinar/robot.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_sims_plot {

using namespace rcnav::sims;

namespace {
std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}
}  // namespace

TEST_CASE("a world figure draws the map and the trajectory by behaviour", "[sims][plot]") {
  auto g = std::make_shared<const WorldGeometry>(load_world("S1"));
  sinar::SinarSim sim(g, sinar::sinar1(), 1);
  sinar::ReactiveController c(sim.sensors(), sinar::ee_teacher());
  c.reset(2);
  Script script;
  script.set_behaviour(100, 1.0);
  RolloutOptions ro;
  ro.steps = 200;
  const Recording rec = run_rollout(sim, c, ro, script);
  PlotOptions titled;
  titled.title = "S1 <test>";
  const std::string svg = world_svg(g->spec(), &rec, titled);
  REQUIRE(svg.rfind("<svg", 0) == 0);
  REQUIRE(svg.find("</svg>") != std::string::npos);
  REQUIRE(count(svg, "<polyline") == 2);            // EE part (black) and TS part (grey)
  REQUIRE(count(svg, "stroke=\"black\"") == 1);
  REQUIRE(count(svg, "fill=\"#e0b000\"") == 2);     // the two targets
  REQUIRE(svg.find("S1 &lt;test&gt;") != std::string::npos);
  PlotOptions tiny;
  tiny.width_px = 1;
  REQUIRE_THROWS_AS(world_svg(g->spec(), nullptr, tiny), rcnav::InvalidArgument);
}

TEST_CASE("an occupancy grid circles wrong predictions only", "[sims][plot]") {
  const MapSpec m = load_world("S6");
  const std::vector<int> truth{1, 1, 2, 2, 3, 3};
  const std::vector<int> pred{1, 2, 2, 2, 3, 9};
  const std::string svg = occupancy_svg(m, truth, pred);
  REQUIRE(count(svg, "r=\"6\"") == 2);
  REQUIRE(count(svg, "r=\"1.8\"") == 6);
  REQUIRE(svg.find("correct 66.7% of 6 steps") != std::string::npos);
  REQUIRE(count(svg, "<path d=\"M") >= 64);  // walls, targets, 64 location triangles
  const std::vector<int> bad{1, 99, 2, 2, 3, 3};
  REQUIRE_THROWS_WITH(occupancy_svg(m, truth, bad), Catch::Matchers::Contains("label 99"));
  REQUIRE_THROWS_AS(occupancy_svg(m, truth, std::vector<int>{1}), rcnav::InvalidArgument);
}

}  // namespace rcnav_test_sims_plot
