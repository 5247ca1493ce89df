#pragma once
// Minimal SVG figures (line, scatter, segments, heat maps) for experiment outputs.
// Hand-written because no Debian C++ package draws plots without a GUI toolkit; SVG opens in
// any browser and diff-able text keeps results reviewable.
#include <string>
#include <vector>

namespace rcnav::experiments {

struct Series {
  std::string label;
  std::vector<double> x, y;
  std::string color = "";      // "" = automatic palette
  bool points = false;         // scatter instead of a line
};

struct Segment {
  double x0, y0, x1, y1;
  std::string color = "#444";
  double width = 1.0;
};

class SvgPlot {
 public:
  SvgPlot(std::string title, std::string x_label, std::string y_label);
  SvgPlot& add(Series s);
  SvgPlot& add_segments(std::vector<Segment> segments);  // e.g. walls of a world
  SvgPlot& equal_aspect(bool on = true);                 // maps: 1 d.u. = 1 d.u.
  SvgPlot& log_y(bool on = true);
  // Heat map over [x0,x1] x [y0,y1]: values row-major (rows along y), NaN = blank.
  SvgPlot& heatmap(std::vector<double> values, int cols, int rows, double x0, double x1,
                   double y0, double y1);
  std::string str(int width = 640, int height = 480) const;
  void save(const std::string& path, int width = 640, int height = 480) const;  // atomic

 private:
  std::string title_, x_label_, y_label_;
  std::vector<Series> series_;
  std::vector<Segment> segments_;
  bool equal_ = false, log_y_ = false;
  std::vector<double> heat_;
  int heat_cols_ = 0, heat_rows_ = 0;
  double hx0_ = 0, hx1_ = 0, hy0_ = 0, hy1_ = 0;
};

}  // namespace rcnav::experiments
