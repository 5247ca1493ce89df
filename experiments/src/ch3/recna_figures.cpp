#include "recna_figures.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "plots.hpp"
#include "rcnav/experiments/svg_plot.hpp"

namespace rcnav::experiments::ch3 {
namespace {

std::vector<double> switch_times(const SwitchSchedule& s) {
  std::vector<double> x;
  for (auto t : s.switch_steps()) x.push_back(static_cast<double>(t));
  return x;
}

// Fig. 3.5 / 3.8: (a) x(t) and y(t) with the switches, (b) the map path by behaviour.
void coordinates_and_path(const sims::Recording& rec, const sims::MapSpec& map, const SwitchSchedule& schedule,
                          const std::string& stem, const std::string& fig, const std::filesystem::path& dir,
                          std::vector<Figure>& out) {
  const std::size_t stride = std::max<std::size_t>(1, rec.size() / 4000);
  Series xs{"x", {}, {}, "#000"}, ys{"y", {}, {}, "#888"};
  double lo = 0.0, hi = std::max(map.width, map.height);
  for (std::size_t t = 0; t < rec.size(); t += stride) {
    xs.x.push_back(static_cast<double>(t));
    xs.y.push_back(rec.pose()[3 * t]);
    ys.x.push_back(static_cast<double>(t));
    ys.y.push_back(rec.pose()[3 * t + 1]);
  }
  SvgPlot a(fmt::format("{}(a): robot coordinates in {} (switches as vertical lines)", fig, map.name), "timestep",
            "d.u.");
  a.add(xs).add(ys).add_segments(vertical_lines(switch_times(schedule), lo, hi));
  a.save((dir / (stem + "_coordinates.svg")).string());
  out.push_back({stem + "_coordinates.svg", fig + "(a): x (black) and y (grey) of the robot in " + map.name});

  SvgPlot b(fmt::format("{}(b): trajectory in {} (EE black, TS grey)", fig, map.name), "x (d.u.)", "y (d.u.)");
  b.equal_aspect().add_segments(world_segments(map));
  for (auto& s : behaviour_paths(rec, std::max<std::size_t>(1, stride / 2))) b.add(std::move(s));
  b.save((dir / (stem + "_trajectory.svg")).string(), 640, 520);
  out.push_back({stem + "_trajectory.svg", fig + "(b): trajectory in " + map.name + ", EE black, TS grey"});
}

}  // namespace

std::vector<Figure> write_recna_figures(const RecnaFigureData& d, const std::filesystem::path& dir) {
  std::vector<Figure> out;
  // Fig. 3.4: the two teachers in the training world.
  if (d.ee_teacher && d.ts_teacher && d.train_map) {
    const std::size_t n = std::min<std::size_t>(6000, std::min(d.ee_teacher->size(), d.ts_teacher->size()));
    for (int b = 0; b < 2; ++b) {
      const auto& rec = b ? *d.ts_teacher : *d.ee_teacher;
      const std::string name = b ? "fig3_4b_ts_teacher.svg" : "fig3_4a_ee_teacher.svg";
      SvgPlot p(fmt::format("Fig. 3.4({}): {} teacher in {}, first {} steps", b ? "b" : "a", b ? "TS" : "EE",
                            d.train_map->name, n),
                "x (d.u.)", "y (d.u.)");
      p.equal_aspect().add_segments(world_segments(*d.train_map));
      p.add(path_series(rec, 0, n, 3, b ? "TS teacher" : "EE teacher", "#000"));
      p.save((dir / name).string(), 640, 520);
      out.push_back({name, fmt::format("Fig. 3.4({}): {} teacher trajectory", b ? "b" : "a", b ? "TS" : "EE")});
    }
  }
  if (d.test_train && d.train_map)
    coordinates_and_path(*d.test_train, *d.train_map, d.schedule, "fig3_5", "Fig. 3.5", dir, out);
  // Fig. 3.6: chosen reservoir units over time.
  if (d.unit_states.cols() > 0) {
    SvgPlot p(fmt::format("Fig. 3.6: {} reservoir units (n_r = {}) in closed loop", d.units.size(), d.reservoir_size),
              "timestep", "state");
    for (Index k = 0; k < d.unit_states.cols(); ++k) {
      Series s;
      s.label = fmt::format("unit {}", d.units[static_cast<std::size_t>(k)]);
      s.x = d.unit_times;
      s.y.assign(d.unit_states.col(k).data(), d.unit_states.col(k).data() + d.unit_states.rows());
      p.add(std::move(s));
    }
    p.add_segments(vertical_lines(switch_times(d.schedule), -1.0, 1.0));
    p.save((dir / "fig3_6_states.svg").string());
    out.push_back({"fig3_6_states.svg", "Fig. 3.6: reservoir states over time, switches as vertical lines"});
  }
  // Fig. 3.7: principal components by selected behaviour (two projections of the 3 PCs).
  if (d.pcs.cols() >= 3) {
    for (int view = 0; view < 2; ++view) {
      const Index cx = 0, cy = view == 0 ? 1 : 2;
      SvgPlot p(fmt::format("Fig. 3.7: PC{} vs PC{} of the reservoir states (EE black, TS grey)", cx + 1, cy + 1),
                fmt::format("PC{}", cx + 1), fmt::format("PC{}", cy + 1));
      Series ee{"EE", {}, {}, "#000", true}, ts{"TS", {}, {}, "#aaa", true};
      for (Index t = 0; t < d.pcs.rows(); ++t) {
        auto& s = d.pcs_ts[static_cast<std::size_t>(t)] ? ts : ee;
        s.x.push_back(d.pcs(t, cx));
        s.y.push_back(d.pcs(t, cy));
      }
      p.add(std::move(ee)).add(std::move(ts));
      const std::string name = fmt::format("fig3_7_pc{}{}.svg", cx + 1, cy + 1);
      p.save((dir / name).string());
      out.push_back({name, fmt::format("Fig. 3.7: reservoir states on PC{} and PC{}, by selected behaviour", cx + 1, cy + 1)});
    }
  }
  if (d.test_gen && d.gen_map)
    coordinates_and_path(*d.test_gen, *d.gen_map, d.schedule, "fig3_8", "Fig. 3.8", dir, out);
  // Fig. 3.9: turning command of the EE teacher and of the network.
  for (int b = 0; b < 2; ++b) {
    const auto& sig = b ? d.network_turn : d.teacher_turn;
    if (sig.empty()) continue;
    Series s{b ? "RECNA" : "teacher", {}, sig, "#000"};
    for (std::size_t t = 0; t < sig.size(); ++t) s.x.push_back(static_cast<double>(t));
    SvgPlot p(fmt::format("Fig. 3.9({}): EE turning output of the {}", b ? "b" : "a", b ? "RECNA network" : "teacher"),
              "timestep", "turn (degrees)");
    p.add(std::move(s));
    const std::string name = b ? "fig3_9b_network_turn.svg" : "fig3_9a_teacher_turn.svg";
    p.save((dir / name).string());
    out.push_back({name, fmt::format("Fig. 3.9({}): turning output, {} (EE)", b ? "b" : "a", b ? "RECNA" : "teacher")});
  }
  return out;
}

}  // namespace rcnav::experiments::ch3
