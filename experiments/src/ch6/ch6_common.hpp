#pragma once
// Shared parts of the chapter 6 (generative RC) SINAR experiments: recordings with colour
// sensors, poses back in the world frame, maps made of projected distance readings (Figs 6.4,
// 6.5, 6.7, 6.10), the map-error number the thesis lacks, and the map figure.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rcnav/experiments/config.hpp"
#include "rcnav/experiments/svg_plot.hpp"
#include "rcnav/kernels/types.hpp"
#include "rcnav/sims/map.hpp"
#include "rcnav/sims/recording.hpp"
#include "rcnav/sims/sensors.hpp"
#include "rcnav/sims/world.hpp"

namespace rcnav::experiments::ch6 {

// As record_run (same config keys, seeds and explorer), with the colour sensors on when
// `colour` (chapter 4's robot reads distances only). Colour noise = robot.colour_noise when
// the config has it, else robot.distance_noise.
sims::Recording record_sinar(const Config& config, const std::shared_ptr<const sims::WorldGeometry>& geometry,
                             std::uint64_t seed, std::int64_t steps, bool colour);

// Colour codes (colour.hpp: nothing 0, blue 1/3, yellow 2/3), one row per step.
MatrixXd colour_codes(const sims::Recording& rec);

// The robot's sensor fan from the config's [robot] table (sensor angles, mount points, range).
sims::RaySensorArray sensor_fan(const Config& config);

// Normalised pose rows (x / width, y / height, heading as pose_targets with the wrap at
// cut_deg) back to world poses (x, y, heading in radians).
MatrixXd world_poses(const MatrixXd& normalised, double width, double height, double cut_deg);

// A map made of readings: every reading below max_reading (normalised; 1 = saturated) of
// every row, projected from that row's pose along its sensor's ray into the world frame.
struct MapPoints {
  std::vector<double> x, y;
  std::size_t size() const noexcept { return x.size(); }
};
MapPoints project_readings(const MatrixXd& poses, const MatrixXd& readings, const sims::RaySensorArray& fan,
                           double max_reading);

// Noise-free readings of the static walls only (no targets, objects or blinkers) from each
// pose: what a perfect inverse model of the walls would predict (T x fan.size(), in [0, 1]).
MatrixXd wall_readings(const MatrixXd& poses, const sims::RaySensorArray& fan, const sims::WorldGeometry& geometry);

// Mean distance (map units) from the points to the nearest outline of the map's walls,
// objects, blinkers and targets (everything a ray can hit): NaN without points.
double mean_wall_distance(const MapPoints& points, const sims::MapSpec& spec);

// Map figure: the map's outlines (thin), robot positions (grey), reading points (black).
SvgPlot map_plot(const std::string& title, const sims::MapSpec& spec, const MatrixXd& poses, const MapPoints& points);

// Row counts of a chapter 6 split, checked against the warm-up: "protocol.train_samples" and
// "protocol.test_samples" at the reservoir rate.
struct Split {
  Index train = 0, test = 0;
  Index total() const noexcept { return train + test; }
};
Split read_split(const Config& config, Index warmup);

}  // namespace rcnav::experiments::ch6
