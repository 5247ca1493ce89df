#pragma once
// Figure pieces shared by the chapter 3 experiments: world outlines and trajectories.
#include <string>
#include <vector>

#include "rcnav/experiments/svg_plot.hpp"
#include "rcnav/sims/map.hpp"
#include "rcnav/sims/recording.hpp"

namespace rcnav::experiments::ch3 {

// Walls (blue-grey), static objects such as the T-maze signs (red) and targets (gold).
std::vector<Segment> world_segments(const sims::MapSpec& map);

// Vertical lines at the given x positions, from y0 to y1 (behaviour switches).
std::vector<Segment> vertical_lines(const std::vector<double>& xs, double y0, double y1);

// The path of rows [begin, end) of a recording, every `stride`-th row (and the last).
Series path_series(const sims::Recording& rec, std::size_t begin, std::size_t end, std::size_t stride,
                   std::string label, std::string color);

// The path split into one series per behaviour period (EE black, TS grey, as Fig. 3.5(b)).
std::vector<Series> behaviour_paths(const sims::Recording& rec, std::size_t stride);

}  // namespace rcnav::experiments::ch3
