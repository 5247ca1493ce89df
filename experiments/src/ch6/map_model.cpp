#include "ch6/map_model.hpp"

#include <fmt/format.h>

#include "common/sinar_recording.hpp"
#include "rcnav/engine/esn.hpp"
#include "rcnav/engine/grc.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/resample.hpp"

namespace rcnav::experiments::ch6 {

MapData map_data(const Config& config, const sims::MapSpec& map, std::uint64_t seed,
                 const engine::ReservoirSpec& spec, Index rows, bool colour) {
  const int dt = spec.downsample;
  const auto geometry = std::make_shared<const sims::WorldGeometry>(map);
  const auto rec = record_sinar(config, geometry, seed, rows * dt, colour);
  const double cut = config.number("targets.heading_cut_deg");
  MapData d;
  d.pose = kernels::decimate(pose_targets(rec, map.width, map.height, cut), dt).topRows(rows);
  d.distance = engine::downsample(spec, sensor_inputs(rec, false, 1.0)).topRows(rows);
  if (colour) d.colour = engine::downsample(spec, colour_codes(rec)).topRows(rows);
  d.world = world_poses(d.pose, map.width, map.height, cut);
  return d;
}

MatrixXd generate_inverse(const engine::ReservoirSpec& spec, const MatrixXd& pose, const MatrixXd& nodes,
                          const Split& split) {
  if (pose.rows() < split.total() || nodes.rows() < split.total())
    throw InvalidArgument(fmt::format("data: {} rows for {} train + {} test", pose.rows(), split.train, split.test));
  auto s = spec;
  s.downsample = 1;  // the data are decimated already
  engine::Esn esn = engine::make_generative(s, pose.cols(), nodes.cols());
  engine::train_generative(esn, pose.topRows(split.train), nodes.topRows(split.train));
  // Forced over the training rows (the robot drives), free from the first test row on.
  const std::vector<bool> all(static_cast<std::size_t>(nodes.cols()), true), none(all.size(), false);
  const auto run = engine::generate(esn, MatrixXd(pose.topRows(split.total())), MatrixXd(nodes.topRows(split.total())),
                                    engine::ForcingSchedule::switch_at(split.train, all, none));
  return run.outputs[0].bottomRows(split.test);
}

}  // namespace rcnav::experiments::ch6
