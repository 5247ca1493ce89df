#include "ch7/sfa_common.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "common/figures.hpp"
#include "common/protocol.hpp"
#include "rcnav/experiments/svg_plot.hpp"
#include "rcnav/kernels/error.hpp"

namespace rcnav::experiments::ch7 {

RcSfaSettings settings_from_config(const Config& cfg, const sims::MapSpec& map) {
  RcSfaSettings s;
  s.reservoir = reservoir_from_config(cfg);
  s.sfa.out_dim = cfg.integer_in("sfa.units", 1, 100000);
  s.sfa.relative_cutoff = cfg.number_in("sfa.relative_cutoff", 0.0, 0.999);
  s.sfa.validate();
  s.ica.components = cfg.integer_in("ica.units", 1, 100000);
  if (s.ica.components > s.sfa.out_dim)
    throw InvalidArgument(fmt::format("ica.units: {} exceeds sfa.units = {} (ICA runs on the SFA outputs)",
                                      s.ica.components, s.sfa.out_dim));
  s.ica.fun = kernels::ica_nonlinearity_from_name(cfg.string("ica.fun"));
  s.ica.decorrelation = kernels::ica_decorrelation_from_name(cfg.string("ica.decorrelation"));
  s.ica.tolerance = cfg.number_in("ica.tolerance", 1e-15, 1.0);
  s.ica.max_iterations = static_cast<int>(cfg.integer_in("ica.max_iterations", 1, 1000000));
  s.ica.validate();
  s.grid.x_min = 0.0, s.grid.x_max = map.width, s.grid.y_min = 0.0, s.grid.y_max = map.height;
  s.grid.cell_size = cfg.number_in("decoder.cell_size", 1e-6, 1e9);
  const std::string likelihood = cfg.string("decoder.likelihood");
  if (likelihood == "poisson")
    s.grid.likelihood = engine::PlaceGridOptions::Likelihood::Poisson;
  else if (likelihood == "gaussian")
    s.grid.likelihood = engine::PlaceGridOptions::Likelihood::Gaussian;
  else
    throw InvalidArgument(fmt::format("decoder.likelihood: '{}' is not one of poisson, gaussian", likelihood));
  s.grid.validate();
  s.train_fraction = cfg.number_in("protocol.train_fraction", 0.01, 0.99);
  return s;
}

// A unit's mean activation on a grid of cells (NaN where the robot never was).
std::vector<double> field_map(const MatrixXd& activations, Index unit, const MatrixXd& positions,
                              const engine::PlaceGridOptions& g, Index nx, Index ny) {
  std::vector<double> sum(static_cast<std::size_t>(nx * ny), 0.0), count(sum.size(), 0.0);
  const double dx = (g.x_max - g.x_min) / static_cast<double>(nx), dy = (g.y_max - g.y_min) / static_cast<double>(ny);
  for (Index t = 0; t < activations.rows(); ++t) {
    const Index ix = std::clamp<Index>(static_cast<Index>((positions(t, 0) - g.x_min) / dx), 0, nx - 1);
    const Index iy = std::clamp<Index>(static_cast<Index>((positions(t, 1) - g.y_min) / dy), 0, ny - 1);
    sum[static_cast<std::size_t>(iy * nx + ix)] += activations(t, unit);
    count[static_cast<std::size_t>(iy * nx + ix)] += 1.0;
  }
  for (std::size_t i = 0; i < sum.size(); ++i) sum[i] = count[i] > 0 ? sum[i] / count[i] : NAN;
  return sum;
}

void unit_field_figures(const UnitFieldFigures& what, const std::vector<Index>& units, const MatrixXd& activations,
                        const MatrixXd& positions, const engine::PlaceGridOptions& g, Index nx, Index ny,
                        const sims::MapSpec& map, const std::string& out_dir, std::vector<Figure>& figures) {
  for (const Index unit : units) {
    if (unit >= activations.cols()) continue;
    const std::string file = fmt::format("{}{}_position.svg", what.stem, unit + 1);
    field_figure(fmt::format("{}: {} unit {} against position (test data{})", what.figure, what.layer, unit + 1,
                             what.title_note),
                 activations, unit, positions, g, nx, ny, map, (std::filesystem::path(out_dir) / file).string());
    figures.push_back({file, fmt::format("{}: {} unit {} {}", what.figure, what.layer, unit + 1, what.caption_tail)});
  }
}

void field_figure(const std::string& title, const MatrixXd& activations, Index unit, const MatrixXd& positions,
                  const engine::PlaceGridOptions& g, Index nx, Index ny, const sims::MapSpec& map,
                  const std::string& path) {
  SvgPlot plot(title, "x", "y");
  plot.heatmap(field_map(activations, unit, positions, g, nx, ny), static_cast<int>(nx), static_cast<int>(ny),
               g.x_min, g.x_max, g.y_min, g.y_max);
  plot.add_segments(wall_segments(map)).equal_aspect();
  plot.save(path);
}

// Fig. 7.7 / 7.8: true and decoded trajectories, and x(t), y(t) with the error.
void trajectory_figures(const std::string& fig, const MatrixXd& decoded, const MatrixXd& truth, Index first_step,
                        const sims::MapSpec& map, const std::string& map_path, const std::string& time_path,
                        const std::string& unit) {
  const Index stride = std::max<Index>(1, truth.rows() / 3000);
  Series t_path{"true", {}, {}, "#000000", false}, d_path{"decoded", {}, {}, "#17becf", true};
  Series tx{"x true", {}, {}, "#000000", false}, px{"x decoded", {}, {}, "#17becf", false};
  Series ty{"y true", {}, {}, "#555555", false}, py{"y decoded", {}, {}, "#1f77b4", false};
  Series err{"Euclidean error", {}, {}, "#d62728", false};
  for (Index t = 0; t < truth.rows(); t += stride) {
    const double step = static_cast<double>(first_step + t);
    t_path.x.push_back(truth(t, 0)), t_path.y.push_back(truth(t, 1));
    d_path.x.push_back(decoded(t, 0)), d_path.y.push_back(decoded(t, 1));
    tx.x.push_back(step), tx.y.push_back(truth(t, 0)), px.x.push_back(step), px.y.push_back(decoded(t, 0));
    ty.x.push_back(step), ty.y.push_back(truth(t, 1)), py.x.push_back(step), py.y.push_back(decoded(t, 1));
    err.x.push_back(step), err.y.push_back((truth.row(t) - decoded.row(t)).norm());
  }
  SvgPlot m(fig + "(a): true (black) and decoded (cyan) positions, test data", "x", "y");
  m.add_segments(wall_segments(map)).equal_aspect();
  m.add(std::move(t_path)).add(std::move(d_path));
  if (!map_path.empty()) m.save(map_path);
  SvgPlot p(fig + "(b): x(t), y(t) true and decoded, and the Euclidean error", "time step", unit);
  p.add(std::move(tx)).add(std::move(px)).add(std::move(ty)).add(std::move(py)).add(std::move(err));
  p.save(time_path, 900, 420);
}

}  // namespace rcnav::experiments::ch7
