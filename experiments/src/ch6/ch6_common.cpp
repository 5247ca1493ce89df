#include "ch6/ch6_common.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "rcnav/sims/sinar/explorer.hpp"
#include "common/figures.hpp"
#include "common/sinar_recording.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/sims/events.hpp"
#include "rcnav/sims/sinar/robot.hpp"

namespace rcnav::experiments::ch6 {

sims::Recording record_sinar(const Config& config, const std::shared_ptr<const sims::WorldGeometry>& geometry,
                             std::uint64_t seed, std::int64_t steps, bool colour) {
  if (!colour) return record_run(config, geometry, seed, steps);
  if (steps < 1) throw InvalidArgument(fmt::format("data.steps: {} must be >= 1", steps));
  auto robot_options = robot_from_config(config);  // colour noise: robot.colour_noise if given
  robot_options.colour_sensors = true;
  return record_run_with(robot_options, config, geometry, seed, steps);
}

MatrixXd colour_codes(const sims::Recording& rec) {
  const Index T = static_cast<Index>(rec.size()), n = rec.n_colour();
  if (n == 0) throw InvalidArgument("recording: has no colour sensors");
  MatrixXd c(T, n);
  const auto& v = rec.colour();
  for (Index t = 0; t < T; ++t)
    for (Index i = 0; i < n; ++i) c(t, i) = v[static_cast<std::size_t>(t * n + i)];
  return c;
}

sims::RaySensorArray sensor_fan(const Config& config) {
  const auto o = robot_from_config(config);
  return sims::RaySensorArray::fan(o.sensors, o.radius, o.range);
}

MatrixXd world_poses(const MatrixXd& normalised, double width, double height, double cut_deg) {
  if (normalised.cols() != 3) throw InvalidArgument(fmt::format("poses: {} columns, need 3", normalised.cols()));
  MatrixXd p(normalised.rows(), 3);
  const double cut = cut_deg * std::numbers::pi / 180.0;
  for (Index t = 0; t < p.rows(); ++t) {
    p(t, 0) = normalised(t, 0) * width;
    p(t, 1) = normalised(t, 1) * height;
    p(t, 2) = sims::wrap_angle(normalised(t, 2) * 2.0 * std::numbers::pi - std::numbers::pi + cut);
  }
  return p;
}

MapPoints project_readings(const MatrixXd& poses, const MatrixXd& readings, const sims::RaySensorArray& fan,
                           double max_reading) {
  if (poses.rows() != readings.rows() || poses.cols() != 3 || readings.cols() != fan.size())
    throw InvalidArgument(fmt::format("map: poses {} x {} and readings {} x {} do not fit a fan of {} sensors",
                                      poses.rows(), poses.cols(), readings.rows(), readings.cols(), fan.size()));
  MapPoints m;
  for (Index t = 0; t < poses.rows(); ++t) {
    const sims::Pose pose{poses(t, 0), poses(t, 1), poses(t, 2)};
    for (int i = 0; i < fan.size(); ++i) {
      const double r = readings(t, i);
      if (!std::isfinite(r) || r >= max_reading) continue;  // saturated: nothing seen
      sims::Vec2 origin, dir;
      fan.ray(pose, i, &origin, &dir);
      const sims::Vec2 p = origin + (std::max(0.0, r) * fan.range()) * dir;
      m.x.push_back(p.x);
      m.y.push_back(p.y);
    }
  }
  return m;
}

MatrixXd wall_readings(const MatrixXd& poses, const sims::RaySensorArray& fan, const sims::WorldGeometry& geometry) {
  MatrixXd r(poses.rows(), fan.size());
  for (Index t = 0; t < poses.rows(); ++t) {
    const sims::Pose pose{poses(t, 0), poses(t, 1), poses(t, 2)};
    for (int i = 0; i < fan.size(); ++i) {
      sims::Vec2 origin, dir;
      fan.ray(pose, i, &origin, &dir);
      int seg = -1;
      const double d = geometry.walls().cast(origin, dir, fan.range(), &seg);
      r(t, i) = std::isfinite(d) ? std::clamp(d / fan.range(), 0.0, 1.0) : 1.0;
    }
  }
  return r;
}

double mean_wall_distance(const MapPoints& points, const sims::MapSpec& spec) {
  std::vector<sims::Segment> segs;
  auto add = [&](const sims::Shape& s) {
    for (const auto& g : s.segments()) segs.push_back(g);
  };
  for (const auto& w : spec.walls) add(w.shape);
  for (const auto& o : spec.objects) add(o.shape);
  for (const auto& b : spec.blinkers) add(b.shape);
  for (const auto& t : spec.targets) add(t.shape);
  if (points.size() == 0 || segs.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0;
  for (std::size_t k = 0; k < points.size(); ++k) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& s : segs) best = std::min(best, sims::point_segment_distance({points.x[k], points.y[k]}, s));
    sum += best;
  }
  return sum / static_cast<double>(points.size());
}

SvgPlot map_plot(const std::string& title, const sims::MapSpec& spec, const MatrixXd& poses, const MapPoints& points) {
  SvgPlot plot(title, "x (d.u.)", "y (d.u.)");
  auto walls = wall_segments(spec);
  for (auto& w : walls) w.color = "#c6dbef", w.width = 1.0;
  plot.add_segments(std::move(walls)).equal_aspect();
  Series robot{"robot positions", {}, {}, "#999999", true};
  for (Index t = 0; t < poses.rows(); ++t) robot.x.push_back(poses(t, 0)), robot.y.push_back(poses(t, 1));
  Series seen{"sensor readings", points.x, points.y, "#000000", true};
  plot.add(std::move(robot)).add(std::move(seen));
  return plot;
}

Split read_split(const Config& config, Index warmup) {
  Split s;
  s.train = config.integer_in("protocol.train_samples", 1, 100'000'000);
  s.test = config.integer_in("protocol.test_samples", 1, 100'000'000);
  if (s.train <= warmup)
    throw InvalidArgument(
        fmt::format("protocol.train_samples: {} must exceed reservoir.warmup ({})", s.train, warmup));
  return s;
}

}  // namespace rcnav::experiments::ch6
