#include "ch4/event_data.hpp"

#include <chrono>
#include <string>

#include "common/epuck_recording.hpp"
#include "common/sinar_recording.hpp"
#include "rcnav/kernels/error.hpp"

namespace rcnav::experiments::ch4 {

EventData record_event_data(const Config& config, std::uint64_t seed) {
  const std::string robot = config.string("world.robot");
  const auto steps = config.integer_in("data.steps", 1, 100'000'000);
  const Relabel relabel = parse_relabel(config.string("targets.relabel"));
  EventData out;
  out.steps = steps;
  const auto t0 = std::chrono::steady_clock::now();
  MatrixXd inputs;
  sims::Recording rec;
  if (robot == "sinar") {
    const auto geometry = load_geometry(config);
    rec = record_run(config, geometry, seed, steps);
    out.labels = event_labels(geometry->spec());
    inputs = sensor_inputs(rec, config.boolean("data.turn_input"), robot_from_config(config).max_turn_deg);
    out.stats = {{"collisions", rec.collisions()}, {"captures", rec.captures()}};
  } else if (robot == "epuck") {
    auto run = record_epuck_run(config, seed, steps);
    out.labels = event_labels(run.world.map());
    inputs = std::move(run.inputs);
    rec = std::move(run.recording);
    out.stats = std::move(run.stats);
  } else {
    throw InvalidArgument("world.robot: '" + robot + "' is not sinar or epuck");
  }
  out.simulation_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (out.labels.empty()) throw InvalidArgument("world.map: '" + config.string("world.map") + "' defines no [[event]]");
  out.data = make_class_data(std::move(inputs), class_indices(rec.event(), out.labels), out.labels, relabel);
  return out;
}

}  // namespace rcnav::experiments::ch4
