#include "rcnav/sims/plot.hpp"

#include <fmt/format.h>

#include <cmath>

#include "rcnav/kernels/atomic_file.hpp"
#include "rcnav/kernels/error.hpp"

namespace rcnav::sims {
namespace {

std::string css_colour(Colour c) {
  switch (c) {
    case Colour::Blue: return "#1f3fbf";
    case Colour::Yellow: return "#e0b000";
    case Colour::Red: return "#d01010";
    case Colour::None: return "#808080";
  }
  return "#808080";
}

std::string escape(const std::string& s) {
  std::string out;
  for (char ch : s) {
    if (ch == '<') out += "&lt;";
    else if (ch == '>') out += "&gt;";
    else if (ch == '&') out += "&amp;";
    else out += ch;
  }
  return out;
}

// Map coordinates -> SVG pixels (y flipped), with a margin for labels.
struct Canvas {
  double scale, margin = 20.0, height_px, width_px;
  double x(double mx) const { return margin + mx * scale; }
  double y(double my) const { return height_px - margin - my * scale; }
};

Canvas canvas_for(const MapSpec& m, const PlotOptions& o) {
  Canvas c{};
  c.scale = (o.width_px - 2 * c.margin) / m.width;
  c.width_px = o.width_px;
  c.height_px = m.height * c.scale + 2 * c.margin + (o.title.empty() ? 0.0 : 20.0);
  return c;
}

std::string path_of(const Canvas& c, const Shape& s) {
  std::string d;
  for (std::size_t i = 0; i < s.points.size(); ++i)
    d += fmt::format("{}{:.2f},{:.2f} ", i ? "L" : "M", c.x(s.points[i].x), c.y(s.points[i].y));
  if (s.closed) d += "Z";
  return d;
}

std::string header(const MapSpec& m, const Canvas& c, const PlotOptions& o) {
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" viewBox=\"0 0 {:.0f} {:.0f}\" "
      "font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      c.width_px, c.height_px, c.width_px, c.height_px);
  if (!o.title.empty())
    s += fmt::format("<text x=\"{:.1f}\" y=\"14\" font-size=\"13\" text-anchor=\"middle\">{}</text>\n", c.width_px / 2, escape(o.title));
  if (o.rooms)
    for (const auto& r : m.rooms) {
      s += fmt::format("<path d=\"{}\" fill=\"#f0f0f0\" stroke=\"none\"/>\n", path_of(c, r.shape));
      const Vec2 ctr = r.shape.bounds().centre();
      s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"11\" fill=\"#999\" text-anchor=\"middle\">{}</text>\n", c.x(ctr.x),
                       c.y(ctr.y), escape(r.name));
    }
  if (o.events)
    for (const auto& e : m.events)
      s += fmt::format("<path d=\"{}\" fill=\"#d8f5d8\" stroke=\"#2a8a2a\" stroke-width=\"1\"><title>event {}: {}</title></path>\n",
                       path_of(c, e.shape), e.label, escape(e.name));
  for (const auto& w : m.walls)
    s += fmt::format("<path d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"/>\n", path_of(c, w.shape), css_colour(w.colour));
  for (const auto& ob : m.objects)
    s += fmt::format("<path d=\"{}\" fill=\"{}\" fill-opacity=\"{}\" stroke=\"{}\"><title>{}</title></path>\n", path_of(c, ob.shape),
                     css_colour(ob.colour), ob.visible ? 0.8 : 0.25, css_colour(ob.colour), escape(ob.name));
  for (const auto& t : m.targets)
    s += fmt::format("<path d=\"{}\" fill=\"{}\" stroke=\"#8a6d00\"><title>{}</title></path>\n", path_of(c, t.shape),
                     css_colour(Colour::Yellow), escape(t.name));
  for (const auto& b : m.blinkers)
    s += fmt::format("<path d=\"{}\" fill=\"{}\" fill-opacity=\"0.3\" stroke=\"{}\" stroke-dasharray=\"4,3\"><title>blinker {}</title></path>\n",
                     path_of(c, b.shape), css_colour(b.colour), css_colour(b.colour), escape(b.name));
  for (const auto& v : m.movers)
    s += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"{:.2f}\" fill=\"none\" stroke=\"{}\" stroke-dasharray=\"2,2\"/>\n",
                     c.x(v.at.x), c.y(v.at.y), v.radius * c.scale, css_colour(v.colour));
  return s;
}

std::string locations(const MapSpec& m, const Canvas& c, const PlotOptions& o) {
  std::string s;
  if (!o.location_labels) return s;
  for (const auto& l : m.locations) {
    const double x = c.x(l.at.x), y = c.y(l.at.y);
    s += fmt::format("<path d=\"M{:.1f},{:.1f} L{:.1f},{:.1f} L{:.1f},{:.1f} Z\" fill=\"#c03030\"/>", x, y - 4, x - 3.5, y + 2.5, x + 3.5,
                     y + 2.5);
    s += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"9\" fill=\"#c03030\">{}</text>\n", x + 4, y - 3, l.label);
  }
  return s;
}

const LocationSpec* find_location(const MapSpec& m, int label) {
  for (const auto& l : m.locations)
    if (l.label == label) return &l;
  return nullptr;
}

}  // namespace

void PlotOptions::validate() const {
  if (!(width_px >= 50 && std::isfinite(width_px))) throw InvalidArgument(fmt::format("plot width_px must be >= 50, got {}", width_px));
}

std::string world_svg(const MapSpec& map, const Recording* rec, const PlotOptions& o) {
  o.validate();
  const Canvas c = canvas_for(map, o);
  std::string s = header(map, c, o);
  if (rec && rec->size() > 0) {
    // One polyline per run of equal behaviour input.
    std::size_t start = 0;
    for (std::size_t t = 1; t <= rec->size(); ++t) {
      if (t < rec->size() && (rec->behaviour()[t] == 0.0) == (rec->behaviour()[start] == 0.0)) continue;
      std::string pts;
      for (std::size_t k = start; k < t; ++k) {
        const Pose p = rec->pose_at(k);
        pts += fmt::format("{:.2f},{:.2f} ", c.x(p.x), c.y(p.y));
      }
      if (t < rec->size()) {
        const Pose p = rec->pose_at(t);
        pts += fmt::format("{:.2f},{:.2f}", c.x(p.x), c.y(p.y));
      }
      s += fmt::format("<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1\"/>\n", pts,
                       rec->behaviour()[start] == 0.0 ? "black" : "#999999");
      start = t;
    }
    const Pose p0 = rec->pose_at(0);
    s += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"3\" fill=\"green\"><title>start</title></circle>\n", c.x(p0.x), c.y(p0.y));
  }
  s += locations(map, c, o);
  s += "</svg>\n";
  return s;
}

void write_world_svg(const std::filesystem::path& file, const MapSpec& map, const Recording* rec, const PlotOptions& o) {
  write_file_atomically(file, world_svg(map, rec, o));
}

std::string occupancy_svg(const MapSpec& map, std::span<const int> truth, std::span<const int> predicted, const PlotOptions& o) {
  o.validate();
  if (truth.size() != predicted.size())
    throw InvalidArgument(fmt::format("occupancy_svg: {} true labels but {} predictions", truth.size(), predicted.size()));
  const Canvas c = canvas_for(map, o);
  std::string s = header(map, c, o);
  const auto check = [&](int label, const char* what) -> const LocationSpec* {
    if (label == 0) return nullptr;
    const LocationSpec* l = find_location(map, label);
    if (!l) throw InvalidArgument(fmt::format("occupancy_svg: {} label {} is not a location of map '{}'", what, label, map.name));
    return l;
  };
  std::string line;
  for (std::size_t t = 0; t < truth.size(); ++t)
    if (const LocationSpec* l = check(truth[t], "true")) line += fmt::format("{:.1f},{:.1f} ", c.x(l->at.x), c.y(l->at.y));
  s += fmt::format("<polyline points=\"{}\" fill=\"none\" stroke=\"#aaaaaa\" stroke-width=\"3\"/>\n", line);
  std::size_t wrong = 0, total = 0;
  for (std::size_t t = 0; t < predicted.size(); ++t) {
    const LocationSpec* p = check(predicted[t], "predicted");
    if (!p || truth[t] == 0) continue;
    ++total;
    s += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"1.8\" fill=\"black\"/>", c.x(p->at.x), c.y(p->at.y));
    if (predicted[t] != truth[t]) {
      ++wrong;
      s += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"6\" fill=\"none\" stroke=\"black\"/>", c.x(p->at.x), c.y(p->at.y));
    }
    if (t % 64 == 63) s += "\n";
  }
  s += fmt::format("\n<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"11\">correct {:.1f}% of {} steps</text>\n", c.margin, c.height_px - 5,
                   total ? 100.0 * static_cast<double>(total - wrong) / static_cast<double>(total) : 0.0, total);
  s += locations(map, c, o);
  s += "</svg>\n";
  return s;
}

void write_occupancy_svg(const std::filesystem::path& file, const MapSpec& map, std::span<const int> truth,
                         std::span<const int> predicted, const PlotOptions& o) {
  write_file_atomically(file, occupancy_svg(map, truth, predicted, o));
}

}  // namespace rcnav::sims
