#pragma once
// Figures of worlds as SVG (no plotting dependency; any browser or converter renders them):
// the map with a trajectory (thesis Figs 3.3-3.5, 3.11, 4.3, 4.7, 4.8, 7.2) and the
// occupancy grid of true versus predicted locations (Figs 4.12, 4.17).
//
// Drawing conventions: walls and objects in their colours (blue obstacles, yellow targets,
// red signs; blinkers dashed), rooms shaded, event regions outlined in green, locations as
// small labelled triangles; y up as in the map.
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "rcnav/sims/map.hpp"
#include "rcnav/sims/recording.hpp"

namespace rcnav::sims {

struct PlotOptions {
  double width_px = 800.0;       // drawing width; the height follows the map's aspect ratio
  bool location_labels = true;   // draw [[location]] triangles and their labels
  bool rooms = true;
  bool events = true;
  std::string title;
  void validate() const;
};

// The map, and the trajectory of `recording` when given: a polyline of its poses, black where
// the behaviour input is 0 and grey where it is not (Fig. 3.5(b)).
std::string world_svg(const MapSpec& map, const Recording* recording = nullptr, const PlotOptions& options = {});
void write_world_svg(const std::filesystem::path& file, const MapSpec& map, const Recording* recording = nullptr,
                     const PlotOptions& options = {});

// Occupancy grid (Fig. 4.12): the true location sequence as a grey line through the location
// centres, predicted locations as black points at their centres, wrong predictions circled.
// Labels are [[location]] labels; both spans have one entry per step (0 = none, skipped).
std::string occupancy_svg(const MapSpec& map, std::span<const int> true_labels, std::span<const int> predicted,
                          const PlotOptions& options = {});
void write_occupancy_svg(const std::filesystem::path& file, const MapSpec& map, std::span<const int> true_labels,
                         std::span<const int> predicted, const PlotOptions& options = {});

}  // namespace rcnav::sims
