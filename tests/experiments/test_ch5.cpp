// Chapter 5, the hierarchical RC navigator (ch5.hrc.E4, ch5.hrc.E5, ch5.hrc.noprev): a tiny
// configuration of each runs end to end on ODE physics with its rows, claims and figures; the
// navigation module's stage-2 inputs are the localisation module's predictions (its readout
// equals one fitted on those predictions given as plain inputs, and differs from one fitted on
// the true room labels); batched closed-loop routes equal one-by-one routes; the route verdicts
// against the supervisor's own shortest routes and a hand-made detour; bad configs fail clearly.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include "ch5/hrc_parts.hpp"
#include "common/graph_controller.hpp"
#include "rcnav/engine/reservoir_graph.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/sims/epuck/route_supervisor.hpp"
#include "rcnav/sims/rollout.hpp"
#include "experiment_runs.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_experiments_ch5 {

using namespace rcnav::experiments;
using namespace rcnav::experiments::ch5;
namespace fs = std::filesystem;
using rcnav::Index;
using rcnav::MatrixXd;
using rcnav::test::row_named;

namespace {

const std::vector<std::string> kTiny = {
    "data.loc_steps=6000",     "data.nav_steps=4000",       "data.test_steps=3000",  "loc.size=30",
    "nav.size=30",             "loc.warmup=20",             "nav.warmup=10",         "protocol.reservoirs=2",
    "protocol.nav_reservoirs=1", "routes.count=3",          "routes.max_steps=400",  "routes.warmup_steps=50"};

RunSummary run_tiny(const std::string& id, std::vector<std::string> extra = {}) {
  auto o = kTiny;
  o.insert(o.end(), extra.begin(), extra.end());
  return rcnav::test::run_with(id, o, rcnav::test::fresh_dir("ch5", id));
}

// A config of E4 with small reservoirs (keys as in ch5.hrc.E4.toml).
Config tiny_config(const std::string& map) {
  return Config::parse("[world]\nmap = \"" + map +
                           "\"\n[robot]\nvariant = \"epuck3\"\ndynamics = \"physics\"\nslip_noise = 0.03\n"
                           "[model]\nloc_rate = 10\nnav_rate = 5\nloc_sampling = \"mean\"\nnav_sampling = \"mean\"\n",
                       "<test>");
}

rcnav::engine::ReservoirSpec tiny_spec(double leak, double input_fraction, std::uint64_t seed) {
  rcnav::engine::ReservoirSpec s;
  s.size = 40;
  s.spectral_radius = 0.98;
  s.input_fraction = input_fraction;
  s.input_scaling = 1.0;
  s.leak = leak;
  s.ridge = 1e-4;
  s.warmup = 10;
  s.seed = seed;
  return s;
}

void check_rows_in_range(const RunSummary& s) {
  for (const auto& row : s.result.rows) {
    INFO(row.metric);
    if (row.unit == "%" && std::isfinite(row.rcnav_mean)) REQUIRE((row.rcnav_mean >= 0.0 && row.rcnav_mean <= 100.0));
  }
  for (const auto& f : s.result.figures) REQUIRE(fs::file_size(s.out_dir / f.file) > 200);
}

}  // namespace

TEST_CASE("ch5.hrc.E4 runs end to end: localisation, closed-loop routes, kidnapping", "[ch5]") {
  const auto s = run_tiny("ch5.hrc.E4", {"kidnap.trials=2", "routes.max_steps=600"});
  check_rows_in_range(s);
  REQUIRE(row_named(s, "localisation test CR, current room").thesis.value() == Approx(97.5));
  REQUIRE(row_named(s, "localisation test CR, current room").n == 2);
  REQUIRE(row_named(s, "localisation test CR, previous room").thesis.value() == Approx(97.8));
  REQUIRE(row_named(s, "task completion").thesis.value() == Approx(100.0));
  REQUIRE(row_named(s, "task completion").n == 1);  // one navigation pair
  REQUIRE(row_named(s, "shortest path").thesis.value() == Approx(100.0));
  REQUIRE(row_named(s, "route runs with a collision").thesis.value() == Approx(0.0));
  REQUIRE(row_named(s, "kidnapping: recovered").thesis.value() == Approx(100.0));
  REQUIRE(s.result.claims.size() == 4);  // shortest, collisions, kidnapping, transitions
  REQUIRE(s.result.details()["routes"].get<int>() == 3);
  REQUIRE(s.result.details()["route_list"][0].get<std::string>() == "1->2");
  REQUIRE(s.result.details()["route_list"][2].get<std::string>() == "2->1");
  REQUIRE(s.result.details()["areas"].size() == 4);  // 3 rooms + the corridor
  REQUIRE(s.result.figures.size() >= 3);           // Fig. 5.6(a), 5.7 current and previous
}

TEST_CASE("ch5.hrc.E5 runs end to end over the 9 rooms and the goal rooms 1, 3, 7, 9", "[ch5]") {
  const auto s = run_tiny("ch5.hrc.E5");
  check_rows_in_range(s);
  REQUIRE(row_named(s, "localisation test CR, current room").thesis.value() == Approx(96.33));
  REQUIRE(row_named(s, "localisation test CR, previous room").thesis.value() == Approx(93.63));
  REQUIRE(row_named(s, "shortest path").thesis.value() == Approx(65.2));
  REQUIRE(s.result.details()["areas"].size() == 9);
  REQUIRE(s.result.details()["goals"].size() == 4);
  REQUIRE(s.result.details()["route_list"][0].get<std::string>() == "1->3");
  REQUIRE(s.result.claims.size() == 2);  // completion with detours, transitions
}

TEST_CASE("ch5.hrc.noprev drives the same routes with and without the predicted previous room", "[ch5]") {
  const auto s = run_tiny("ch5.hrc.noprev");
  check_rows_in_range(s);
  REQUIRE(row_named(s, "task completion, ").n == 1);
  REQUIRE(row_named(s, "task completion (no previous room)").n == 1);
  REQUIRE(!row_named(s, "task completion (no previous room)").thesis.has_value());
  REQUIRE(row_named(s, "shortest path (no previous room)").n == 1);
  REQUIRE(s.result.claims.size() == 2);
  REQUIRE(s.result.claims[0].text.find("previous room") != std::string::npos);
}

TEST_CASE("the HRC graph has the sizes of Tables 5.1 and 5.2", "[ch5]") {
  const auto e4 = load_hrc_world(tiny_config("E4"));
  const auto e5 = load_hrc_world(tiny_config("E5"));
  HrcOptions o;
  const auto g4 = rcnav::engine::ReservoirGraph::generate(hrc_spec(e4, tiny_spec(0.01, 0.3, 1), tiny_spec(1, 0.5, 2), o));
  const auto g5 = rcnav::engine::ReservoirGraph::generate(hrc_spec(e5, tiny_spec(0.01, 0.3, 1), tiny_spec(1, 0.5, 2), o));
  REQUIRE(g4.input_size(g4.index("nav")) == 19);
  REQUIRE(g4.output_size(g4.index("loc")) == 8);
  REQUIRE(g5.input_size(g5.index("nav")) == 30);
  REQUIRE(g5.output_size(g5.index("loc")) == 18);
  o.previous_room = false;
  const auto n4 = rcnav::engine::ReservoirGraph::generate(hrc_spec(e4, tiny_spec(0.01, 0.3, 1), tiny_spec(1, 0.5, 2), o));
  REQUIRE(n4.input_size(n4.index("nav")) == 15);
}

TEST_CASE("stage 2 fits the navigation module on the localisation module's predictions, not the labels", "[ch5]") {
  const auto w = load_hrc_world(tiny_config("E4"));
  const auto s1 = record_supervised(w, 11, 6000);
  const auto s2 = record_supervised(w, 12, 3000);
  REQUIRE(s1.routes >= 2);
  const HrcOptions o;
  auto g = rcnav::engine::ReservoirGraph::generate(hrc_spec(w, tiny_spec(0.01, 0.3, 1), tiny_spec(1, 0.5, 2), o));
  g.fit_module("loc", std::span(&s1.external, 1), std::span(&s1.rooms, 1));
  g.fit_module("nav", std::span(&s2.external, 1), std::span(&s2.wheels, 1));
  const Index A = static_cast<Index>(w.areas.size()), T = s2.external.rows();

  // The same navigation reservoir with every input external: [sensors, rooms (2A), goal].
  auto plain_spec = [&] {
    rcnav::engine::GraphSpec p;
    p.external_inputs = 8 + 2 * A + 3;
    rcnav::engine::ModuleSpec nav = hrc_spec(w, tiny_spec(0.01, 0.3, 1), tiny_spec(1, 0.5, 2), o).modules[1];
    nav.inputs = {rcnav::engine::InputSource::external(0, 8 + 2 * A + 3)};
    p.modules = {nav};
    return p;
  };
  auto with_rooms = [&](const MatrixXd& rooms) {
    MatrixXd x(T, 8 + 2 * A + 3);
    x << s2.external.leftCols(8), rooms, s2.external.rightCols(3);
    return x;
  };
  // The localisation predictions at the base rate, as the navigation module sees them (held).
  const MatrixXd held = rcnav::engine::hold_upsample(g.predict(g.index("loc"), s2.external), o.loc_rate, T);
  const MatrixXd from_pred = with_rooms(held), from_labels = with_rooms(s2.rooms);
  REQUIRE((held - s2.rooms).cwiseAbs().maxCoeff() > 1.0);  // the predictions make mistakes

  auto p1 = rcnav::engine::ReservoirGraph::generate(plain_spec());
  p1.fit_module("nav", std::span(&from_pred, 1), std::span(&s2.wheels, 1));
  auto p2 = rcnav::engine::ReservoirGraph::generate(plain_spec());
  p2.fit_module("nav", std::span(&from_labels, 1), std::span(&s2.wheels, 1));
  const MatrixXd& hrc = g.readouts(g.index("nav"))[0].weights;
  const MatrixXd& pred = p1.readouts(0)[0].weights;
  const MatrixXd& lab = p2.readouts(0)[0].weights;
  REQUIRE(hrc.rows() == pred.rows());
  REQUIRE((hrc - pred).cwiseAbs().maxCoeff() <= 1e-9 * (1.0 + pred.cwiseAbs().maxCoeff()));
  REQUIRE((hrc - lab).cwiseAbs().maxCoeff() > 1e-3);
}

TEST_CASE("batched closed-loop routes equal routes run one by one, bit for bit", "[ch5]") {
  const auto w = load_hrc_world(tiny_config("E4"));
  const auto s1 = record_supervised(w, 21, 5000);
  const auto s2 = record_supervised(w, 22, 3000);
  auto g = rcnav::engine::ReservoirGraph::generate(hrc_spec(w, tiny_spec(0.01, 0.3, 3), tiny_spec(1, 0.5, 4), HrcOptions{}));
  g.fit_module("loc", std::span(&s1.external, 1), std::span(&s1.rooms, 1));
  g.fit_module("nav", std::span(&s2.external, 1), std::span(&s2.wheels, 1));
  const auto tasks = route_tasks(w, 4, 5.0, 30.0, 99);
  RouteRunOptions ro;
  ro.max_steps = 300;
  ro.warmup_steps = 20;
  ro.batched = true;
  const auto batch = run_routes(g, w, tasks, ro);
  ro.batched = false;
  const auto single = run_routes(g, w, tasks, ro);
  REQUIRE(batch.size() == 4);
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    INFO("route " << i);
    REQUIRE(batch[i].size() == single[i].size());
    REQUIRE(batch[i].room() == single[i].room());
    REQUIRE(batch[i].collision() == single[i].collision());
    // The kernels' batched reservoir step equals its single-column step bit for bit, so the
    // closed loops do too.
    double worst = 0;
    for (std::size_t k = 0; k < batch[i].pose().size(); ++k)
      worst = std::max(worst, std::abs(batch[i].pose()[k] - single[i].pose()[k]));
    REQUIRE(worst == 0.0);
  }
}

TEST_CASE("route verdicts: the supervisor's routes are shortest, a detour completes but is not shortest", "[ch5]") {
  const auto w = load_hrc_world(tiny_config("E4"));
  // The route supervisor from room 1 to room 3 goes 1-4-3 (docs/epuck.md: every E4 route by the
  // shortest path).
  auto robot = w.robot;
  robot.slip_noise = 0.0;
  rcnav::sims::epuck::EpuckSim sim(w.world.geometry, robot, 5, w.world.nav.start(1)->pose);
  rcnav::sims::epuck::RouteOptions opt;
  opt.goal = 3;
  rcnav::sims::epuck::RouteSupervisor teacher(robot.model, w.world.geometry, w.world.nav, opt);
  teacher.reset(1);
  rcnav::sims::RolloutOptions run;
  run.steps = 6000;
  run.stop = [&](const rcnav::sims::RobotSim&, const rcnav::sims::Observation& obs) {
    return w.world.geometry->room_at(obs.pose.position()) == 3;
  };
  const auto rec = rcnav::sims::run_rollout(sim, teacher, run);
  const auto ok = judge_route(w, rec, 1, 3, 0);
  REQUIRE(ok.completed);
  REQUIRE(ok.shortest);
  REQUIRE(ok.rooms == std::vector<int>{1, 4, 3});
  REQUIRE(ok.steps == static_cast<std::int64_t>(rec.size()));
  REQUIRE(judge_route(w, rec, 1, 3, 10).steps == static_cast<std::int64_t>(rec.size()) - 10);

  // By hand: 1, corridor, room 2, corridor, room 3 (a wrong room, then the goal), one collision.
  rcnav::sims::Recording detour(8, 0);
  const std::vector<double> d(8, 1.0);
  for (int room : {1, 1, 4, 0, 2, 4, 4, 3, 3}) {
    rcnav::sims::Observation obs;
    obs.distance = d;
    rcnav::sims::Labels l;
    l.room = room;
    rcnav::sims::StepOutcome out;
    out.collided = room == 2;
    detour.append(obs, {}, {}, l, out);
  }
  const auto bad = judge_route(w, detour, 1, 3, 0);
  REQUIRE(bad.completed);
  REQUIRE(!bad.shortest);
  REQUIRE(bad.rooms == std::vector<int>{1, 4, 2, 4, 3});
  REQUIRE(bad.steps == 8);  // up to and including the first step in room 3
  REQUIRE(bad.collision_steps == 1);
  REQUIRE(judge_route(w, detour, 1, 2, 0).shortest);  // to room 2 the same steps are a shortest route (1-4-2)
}

TEST_CASE("route tasks cycle over the ordered goal-room pairs with seeded jitter", "[ch5]") {
  const auto w = load_hrc_world(tiny_config("E4"));
  const auto t = route_tasks(w, 8, 5.0, 30.0, 7);
  REQUIRE(t.size() == 8);
  const std::vector<std::pair<int, int>> pairs = {{1, 2}, {1, 3}, {2, 1}, {2, 3}, {3, 1}, {3, 2}, {1, 2}, {1, 3}};
  for (std::size_t i = 0; i < t.size(); ++i) {
    REQUIRE(t[i].from == pairs[i].first);
    REQUIRE(t[i].to == pairs[i].second);
    const auto& s = w.world.nav.start(t[i].from)->pose;
    REQUIRE(std::abs(t[i].start.x - s.x) <= 5.0);
    REQUIRE(std::abs(t[i].start.heading - s.heading) <= 30.0 * M_PI / 180.0 + 1e-12);
  }
  REQUIRE(t[0].start.x != t[6].start.x);  // the same pair, another start
  const auto again = route_tasks(w, 8, 5.0, 30.0, 7);
  REQUIRE(again[3].start.y == t[3].start.y);
  REQUIRE(again[3].seed == t[3].seed);
}

TEST_CASE("ch5 configs fail with one-line errors naming the key", "[ch5]") {
  REQUIRE_THROWS_WITH(run_tiny("ch5.hrc.E4", {"model.loc_sampling=\"median\""}), Catch::Contains("model.loc_sampling"));
  REQUIRE_THROWS_WITH(run_tiny("ch5.hrc.E4", {"robot.variant=\"epuck9\""}), Catch::Contains("robot.variant"));
  REQUIRE_THROWS_WITH(run_tiny("ch5.hrc.E4", {"world.map=\"E1\""}), Catch::Contains("world.map"));
  REQUIRE_THROWS_WITH(run_tiny("ch5.hrc.E4", {"routes.count=0"}), Catch::Contains("routes.count"));
}

}  // namespace rcnav_test_experiments_ch5
