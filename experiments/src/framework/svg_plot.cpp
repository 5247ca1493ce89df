#include "rcnav/experiments/svg_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "rcnav/kernels/atomic_file.hpp"

namespace rcnav::experiments {

namespace {
const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"};

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else o += c;
  }
  return o;
}

std::string heat_color(double t) {  // viridis-like ramp, t in [0, 1]
  t = std::clamp(t, 0.0, 1.0);
  const int r = static_cast<int>(68 + t * (253 - 68));
  const int g = static_cast<int>(1 + t * (231 - 1));
  const int b = static_cast<int>(84 + (t < 0.5 ? t * 2 * (140 - 84) : (1 - t) * 2 * (140 - 37) + 37 - 84 + 84));
  return fmt::format("rgb({},{},{})", r, g, std::clamp(b, 0, 255));
}
}  // namespace

SvgPlot::SvgPlot(std::string title, std::string x_label, std::string y_label)
    : title_(std::move(title)), x_label_(std::move(x_label)), y_label_(std::move(y_label)) {}

SvgPlot& SvgPlot::add(Series s) {
  series_.push_back(std::move(s));
  return *this;
}
SvgPlot& SvgPlot::add_segments(std::vector<Segment> segments) {
  segments_.insert(segments_.end(), segments.begin(), segments.end());
  return *this;
}
SvgPlot& SvgPlot::equal_aspect(bool on) {
  equal_ = on;
  return *this;
}
SvgPlot& SvgPlot::log_y(bool on) {
  log_y_ = on;
  return *this;
}
SvgPlot& SvgPlot::heatmap(std::vector<double> values, int cols, int rows, double x0, double x1, double y0,
                          double y1) {
  heat_ = std::move(values);
  heat_cols_ = cols, heat_rows_ = rows, hx0_ = x0, hx1_ = x1, hy0_ = y0, hy1_ = y1;
  return *this;
}

std::string SvgPlot::str(int width, int height) const {
  const double inf = std::numeric_limits<double>::infinity();
  double xmin = inf, xmax = -inf, ymin = inf, ymax = -inf;
  auto fy = [&](double y) { return log_y_ ? std::log10(std::max(y, 1e-300)) : y; };
  auto extend = [&](double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    xmin = std::min(xmin, x), xmax = std::max(xmax, x), ymin = std::min(ymin, y), ymax = std::max(ymax, y);
  };
  for (const auto& s : series_)
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) extend(s.x[i], fy(s.y[i]));
  for (const auto& g : segments_) extend(g.x0, g.y0), extend(g.x1, g.y1);
  if (heat_cols_ > 0) extend(hx0_, hy0_), extend(hx1_, hy1_);
  if (!(xmin < xmax)) xmin -= 1, xmax += 1;
  if (!(ymin < ymax)) ymin -= 1, ymax += 1;
  const double ml = 70, mr = 130, mt = 40, mb = 50;
  double pw = width - ml - mr, ph = height - mt - mb;
  if (equal_) {
    const double s = std::min(pw / (xmax - xmin), ph / (ymax - ymin));
    pw = s * (xmax - xmin), ph = s * (ymax - ymin);
  }
  auto px = [&](double x) { return ml + (x - xmin) / (xmax - xmin) * pw; };
  auto py = [&](double y) { return mt + ph - (y - ymin) / (ymax - ymin) * ph; };

  std::string o = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-family=\"sans-serif\" font-size=\"12\">\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      "<text x=\"{}\" y=\"22\" font-size=\"14\" text-anchor=\"middle\">{}</text>\n",
      width, height, ml + pw / 2, escape(title_));
  if (heat_cols_ > 0 && heat_rows_ > 0) {
    double lo = inf, hi = -inf;
    for (double v : heat_)
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    const double cw = (hx1_ - hx0_) / heat_cols_, ch = (hy1_ - hy0_) / heat_rows_;
    for (int r = 0; r < heat_rows_; ++r)
      for (int c = 0; c < heat_cols_; ++c) {
        const double v = heat_[static_cast<std::size_t>(r * heat_cols_ + c)];
        if (!std::isfinite(v)) continue;
        const double x0 = px(hx0_ + c * cw), x1 = px(hx0_ + (c + 1) * cw);
        const double y0 = py(hy0_ + (r + 1) * ch), y1 = py(hy0_ + r * ch);
        o += fmt::format("<rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" height=\"{:.2f}\" fill=\"{}\"/>\n", x0, y0,
                         x1 - x0 + 0.3, y1 - y0 + 0.3, heat_color(hi > lo ? (v - lo) / (hi - lo) : 0.5));
      }
  }
  o += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>\n", ml, mt, pw, ph);
  for (int i = 0; i <= 4; ++i) {
    const double xv = xmin + (xmax - xmin) * i / 4, yv = ymin + (ymax - ymin) * i / 4;
    o += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{:.3g}</text>\n", px(xv), mt + ph + 16, xv);
    o += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\">{:.3g}</text>\n", ml - 6, py(yv) + 4,
                     log_y_ ? std::pow(10.0, yv) : yv);
  }
  o += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n", ml + pw / 2, mt + ph + 36, escape(x_label_));
  o += fmt::format("<text x=\"16\" y=\"{}\" text-anchor=\"middle\" transform=\"rotate(-90 16 {})\">{}</text>\n",
                   mt + ph / 2, mt + ph / 2, escape(y_label_));
  for (const auto& g : segments_)
    o += fmt::format("<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" stroke=\"{}\" stroke-width=\"{}\"/>\n",
                     px(g.x0), py(g.y0), px(g.x1), py(g.y1), g.color, g.width);
  int k = 0;
  for (const auto& s : series_) {
    const std::string color = s.color.empty() ? kPalette[k % 8] : s.color;
    std::string pts;
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      if (s.points)
        o += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"1.5\" fill=\"{}\"/>\n", px(s.x[i]), py(fy(s.y[i])), color);
      else
        pts += fmt::format("{:.2f},{:.2f} ", px(s.x[i]), py(fy(s.y[i])));
    }
    if (!s.points && !pts.empty())
      o += fmt::format("<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"1.2\" points=\"{}\"/>\n", color, pts);
    if (!s.label.empty())
      o += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"12\" height=\"3\" fill=\"{}\"/><text x=\"{}\" y=\"{}\">{}</text>\n",
                       ml + pw + 10, mt + 10 + 16 * k, color, ml + pw + 26, mt + 15 + 16 * k, escape(s.label));
    ++k;
  }
  o += "</svg>\n";
  return o;
}

void SvgPlot::save(const std::string& path, int width, int height) const {
  write_file_atomically(path, str(width, height));
}

}  // namespace rcnav::experiments
