#pragma once
// Figures shared by the chapter 4 experiments (SVG through SvgPlot).
#include <string>
#include <vector>

#include "rcnav/experiments/svg_plot.hpp"
#include "rcnav/sims/map.hpp"
#include "rcnav/sims/recording.hpp"

namespace rcnav::experiments {

// The walls (and static objects) of a map as plot segments.
std::vector<Segment> wall_segments(const sims::MapSpec& spec);

// Label against time (Figs. 4.4, 4.13): the true label as a grey line, predicted labels as
// black points, mispredictions as red points; every `stride`-th step is drawn.
SvgPlot label_time_plot(const std::string& title, const std::string& y_label, const std::vector<int>& truth,
                        const std::vector<int>& predicted, int stride, long first_step = 0);

// Occupancy grid (Figs. 4.12, 4.17): the true path over steps [begin, end) as a grey line, the
// centres of predicted locations as black points (correct) or red points (wrong).
SvgPlot occupancy_plot(const std::string& title, const sims::MapSpec& spec, const sims::Recording& rec,
                       const std::vector<int>& truth, const std::vector<int>& predicted, std::size_t begin,
                       std::size_t end, int stride);

}  // namespace rcnav::experiments
