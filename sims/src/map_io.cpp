// TOML map files -> MapSpec, with messages naming the file, the line and the key.
#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <toml++/toml.h>

#include "rcnav/kernels/error.hpp"
#include "rcnav/sims/map.hpp"

#ifndef RCNAV_SIMS_WORLDS_DIR
#define RCNAV_SIMS_WORLDS_DIR ""
#endif

namespace rcnav::sims {
namespace {

// Caps that refuse a map before anything is allocated or looped over (docs/cli.md): rcnav's
// largest maps are a few thousand units across, a grid of 10^7 cells takes 80 MB, and a
// mover's polygon approximates a circle.
constexpr double kMaxMapNumber = 1e7;
constexpr double kMaxGridCells = 1e7;
constexpr int kMaxMoverSides = 1000;

// Messages are one line whatever the input holds: control bytes become \xNN.
std::string printable(std::string_view text) {
  std::string out;
  for (unsigned char c : text) {
    if (c < 0x20 || c == 0x7f) out += fmt::format("\\x{:02x}", c);
    else out += static_cast<char>(c);
  }
  return out;
}

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const toml::node* where, const std::string& what) const {
    const int line = where ? static_cast<int>(where->source().begin.line) : 0;
    throw InvalidArgument(fmt::format("{}:{}: {}", source_, line, printable(what)));
  }
  static int line_of(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

  // Every key of `tbl` must be in `allowed`.
  void check_keys(const toml::table& tbl, std::string_view where, std::initializer_list<std::string_view> allowed) const {
    for (auto&& [key, value] : tbl) {
      bool ok = false;
      for (auto a : allowed) ok = ok || key.str() == a;
      if (!ok) {
        std::string list;
        for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(&value, fmt::format("unknown key '{}' in {} (expected one of: {})", key.str(), where, list));
      }
    }
  }

  double number(const toml::table& tbl, std::string_view key, std::string_view where, double fallback, bool required = false) const {
    const toml::node* n = tbl.get(key);
    if (!n) {
      if (required) fail(&tbl, fmt::format("missing key '{}' in {}", key, where));
      return fallback;
    }
    if (!n->is_number()) fail(n, fmt::format("key '{}' in {} must be a number", key, where));
    return real(*n, key, where);
  }
  // A number of the map as a double: integers beyond 2^53 (no exact double) and values that are
  // not finite or larger than kMaxMapNumber in magnitude are refused, naming the key.
  double real(const toml::node& n, std::string_view key, std::string_view where) const {
    double v = 0;
    if (const auto i = n.as_integer()) {
      if (i->get() > (std::int64_t{1} << 53) || i->get() < -(std::int64_t{1} << 53))
        fail(&n, fmt::format("key '{}' in {}: integer {} is too large (above 2^53)", key, where, i->get()));
      v = static_cast<double>(i->get());
    } else {
      v = n.as_floating_point()->get();
    }
    if (!std::isfinite(v) || std::abs(v) > kMaxMapNumber)
      fail(&n, fmt::format("key '{}' in {} must be a finite number of magnitude <= {:g}, got {}", key, where,
                           kMaxMapNumber, v));
    return v;
  }
  int integer(const toml::table& tbl, std::string_view key, std::string_view where, int fallback, bool required = false) const {
    const toml::node* n = tbl.get(key);
    if (!n) {
      if (required) fail(&tbl, fmt::format("missing key '{}' in {}", key, where));
      return fallback;
    }
    if (!n->is_integer()) fail(n, fmt::format("key '{}' in {} must be an integer", key, where));
    const std::int64_t v = n->as_integer()->get();
    if (v > std::numeric_limits<int>::max() || v < std::numeric_limits<int>::min())
      fail(n, fmt::format("key '{}' in {}: integer {} is out of range", key, where, v));
    return static_cast<int>(v);
  }
  bool boolean(const toml::table& tbl, std::string_view key, std::string_view where, bool fallback) const {
    const toml::node* n = tbl.get(key);
    if (!n) return fallback;
    if (!n->is_boolean()) fail(n, fmt::format("key '{}' in {} must be true or false", key, where));
    return *n->value<bool>();
  }
  std::string string(const toml::table& tbl, std::string_view key, std::string_view where, std::string fallback) const {
    const toml::node* n = tbl.get(key);
    if (!n) return fallback;
    if (!n->is_string()) fail(n, fmt::format("key '{}' in {} must be a string", key, where));
    return std::string(*n->value<std::string_view>());
  }
  std::vector<double> numbers(const toml::node& n, std::string_view key, std::string_view where, std::size_t count) const {
    const toml::array* a = n.as_array();
    if (!a || (count && a->size() != count))
      fail(&n, fmt::format("key '{}' in {} must be an array of {} numbers", key, where, count));
    std::vector<double> out;
    for (const toml::node& e : *a) {
      if (!e.is_number()) fail(&e, fmt::format("key '{}' in {} must hold numbers", key, where));
      out.push_back(real(e, key, where));
    }
    return out;
  }
  Vec2 point(const toml::table& tbl, std::string_view key, std::string_view where) const {
    const toml::node* n = tbl.get(key);
    if (!n) fail(&tbl, fmt::format("missing key '{}' in {}", key, where));
    const auto v = numbers(*n, key, where, 2);
    return {v[0], v[1]};
  }
  Colour colour(const toml::table& tbl, std::string_view where, Colour fallback) const {
    const toml::node* n = tbl.get("colour");
    if (!n) return fallback;
    const auto name = n->value<std::string_view>();
    const auto c = name ? parse_colour(*name) : std::nullopt;
    if (!c) fail(n, fmt::format("key 'colour' in {} must be one of none, blue, yellow, red", where));
    return *c;
  }
  // `rect = [x0, y0, x1, y1]` or `points = [[x, y], ...]` (+ `closed`).
  Shape shape(const toml::table& tbl, std::string_view where, bool must_be_closed) const {
    Shape s;
    const toml::node* rect = tbl.get("rect");
    const toml::node* pts = tbl.get("points");
    if (rect && pts) fail(rect, fmt::format("{} has both 'rect' and 'points'", where));
    if (!rect && !pts) fail(&tbl, fmt::format("{} needs 'rect' or 'points'", where));
    if (rect) {
      const auto r = numbers(*rect, "rect", where, 4);
      if (!(r[2] > r[0] && r[3] > r[1]))
        fail(rect, fmt::format("key 'rect' in {} must be [x0, y0, x1, y1] with x1 > x0 and y1 > y0", where));
      s.points = {{r[0], r[1]}, {r[2], r[1]}, {r[2], r[3]}, {r[0], r[3]}};
      if (tbl.get("closed")) fail(tbl.get("closed"), fmt::format("key 'closed' in {} applies only to 'points'", where));
      return s;
    }
    const toml::array* a = pts->as_array();
    if (!a) fail(pts, fmt::format("key 'points' in {} must be an array of [x, y] pairs", where));
    for (const toml::node& e : *a) {
      const auto v = numbers(e, "points", where, 2);
      s.points.push_back({v[0], v[1]});
    }
    s.closed = boolean(tbl, "closed", where, true);
    if (must_be_closed && !s.closed) fail(pts, fmt::format("{} must be a closed shape", where));
    const std::size_t need = s.closed ? 3 : 2;
    if (s.points.size() < need)
      fail(pts, fmt::format("key 'points' in {} needs at least {} points, got {}", where, need, s.points.size()));
    return s;
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

// Iterates an array of tables (`[[name]]` or `name = [{...}, ...]`).
template <class F>
void for_each_table(const Reader& r, const toml::table& root, std::string_view key, F&& f) {
  const toml::node* n = root.get(key);
  if (!n) return;
  const toml::array* a = n->as_array();
  if (!a) r.fail(n, fmt::format("'{}' must be an array of tables ([[{}]])", key, key));
  for (const toml::node& e : *a) {
    const toml::table* t = e.as_table();
    if (!t) r.fail(&e, fmt::format("every '{}' entry must be a table", key));
    f(*t);
  }
}

MapSpec read_map(const toml::table& root, const Reader& r) {
  MapSpec m;
  m.source = r.source();
  r.check_keys(root, "the map file",
               {"map", "start", "targets", "wall", "object", "target", "blinker", "mover", "location", "room", "event", "region"});

  const toml::table* head = root.get_as<toml::table>("map");
  if (!head) r.fail(&root, "missing table [map]");
  r.check_keys(*head, "[map]", {"name", "unit", "size", "grid_cell", "description"});
  m.name = r.string(*head, "name", "[map]", "");
  if (m.name.empty()) r.fail(head, "missing key 'name' in [map]");
  m.description = r.string(*head, "description", "[map]", "");
  const std::string unit = r.string(*head, "unit", "[map]", "du");
  if (unit == "du") m.unit = LengthUnit::DistanceUnit;
  else if (unit == "cm") m.unit = LengthUnit::Centimetre;
  else if (unit == "m") m.unit = LengthUnit::Metre;
  else r.fail(head->get("unit"), fmt::format("key 'unit' in [map] must be \"du\", \"cm\" or \"m\", got \"{}\"", unit));
  const toml::node* size = head->get("size");
  if (!size) r.fail(head, "missing key 'size' in [map]");
  const auto wh = r.numbers(*size, "size", "[map]", 2);
  m.width = wh[0];
  m.height = wh[1];
  if (!(m.width > 0 && m.height > 0)) r.fail(size, fmt::format("key 'size' in [map] must be positive, got [{}, {}]", m.width, m.height));
  m.grid_cell = r.number(*head, "grid_cell", "[map]", 0.0);
  if (m.grid_cell < 0) r.fail(head->get("grid_cell"), fmt::format("key 'grid_cell' in [map] must be >= 0, got {}", m.grid_cell));
  if (m.grid_cell > 0 && (m.width / m.grid_cell) * (m.height / m.grid_cell) > kMaxGridCells)
    r.fail(head->get("grid_cell"),
           fmt::format("key 'grid_cell' in [map]: {} makes {:.3g} cells of the {} x {} map, more than {:g}",
                       m.grid_cell, (m.width / m.grid_cell) * (m.height / m.grid_cell), m.width, m.height, kMaxGridCells));

  if (const toml::table* st = root.get_as<toml::table>("start")) {
    r.check_keys(*st, "[start]", {"at", "heading_deg"});
    const Vec2 p = r.point(*st, "at", "[start]");
    m.start = {p.x, p.y, deg2rad(r.number(*st, "heading_deg", "[start]", 0.0))};
  } else if (root.get("start")) {
    r.fail(root.get("start"), "'start' must be a table [start]");
  }

  if (const toml::table* tg = root.get_as<toml::table>("targets")) {
    r.check_keys(*tg, "[targets]", {"policy"});
    const std::string p = r.string(*tg, "policy", "[targets]", "restore_others");
    if (p == "restore_others") m.target_policy = TargetPolicy::RestoreOthers;
    else if (p == "one_random") m.target_policy = TargetPolicy::OneRandom;
    else if (p == "stay_captured") m.target_policy = TargetPolicy::StayCaptured;
    else r.fail(tg->get("policy"), fmt::format("key 'policy' in [targets] must be restore_others, one_random or stay_captured, got \"{}\"", p));
  } else if (root.get("targets")) {
    r.fail(root.get("targets"), "'targets' must be a table [targets]");
  }

  for_each_table(r, root, "wall", [&](const toml::table& t) {
    r.check_keys(t, "[[wall]]", {"rect", "points", "closed", "colour"});
    m.walls.push_back({r.shape(t, "[[wall]]", false), r.colour(t, "[[wall]]", Colour::Blue), Reader::line_of(t)});
  });
  for_each_table(r, root, "object", [&](const toml::table& t) {
    r.check_keys(t, "[[object]]", {"name", "rect", "points", "closed", "colour", "visible"});
    ObjectSpec o;
    o.name = r.string(t, "name", "[[object]]", "");
    if (o.name.empty()) r.fail(&t, "missing key 'name' in [[object]]");
    o.shape = r.shape(t, "[[object]]", false);
    o.colour = r.colour(t, "[[object]]", Colour::Blue);
    o.visible = r.boolean(t, "visible", "[[object]]", true);
    o.line = Reader::line_of(t);
    m.objects.push_back(std::move(o));
  });
  for_each_table(r, root, "target", [&](const toml::table& t) {
    r.check_keys(t, "[[target]]", {"name", "rect", "points", "closed"});
    TargetSpec s;
    s.name = r.string(t, "name", "[[target]]", fmt::format("T{}", m.targets.size() + 1));
    s.shape = r.shape(t, "[[target]]", true);
    s.line = Reader::line_of(t);
    m.targets.push_back(std::move(s));
  });
  for_each_table(r, root, "blinker", [&](const toml::table& t) {
    r.check_keys(t, "[[blinker]]", {"name", "rect", "points", "closed", "colour", "on_steps", "off_steps", "start_on"});
    BlinkerSpec b;
    b.name = r.string(t, "name", "[[blinker]]", fmt::format("B{}", m.blinkers.size() + 1));
    b.shape = r.shape(t, "[[blinker]]", true);
    b.colour = r.colour(t, "[[blinker]]", Colour::Blue);
    for (auto [key, lo, hi] : {std::tuple{"on_steps", &b.on_min, &b.on_max}, std::tuple{"off_steps", &b.off_min, &b.off_max}}) {
      if (const toml::node* n = t.get(key)) {
        const auto v = r.numbers(*n, key, "[[blinker]]", 2);
        if (!(v[0] >= 1 && v[1] >= v[0]) || v[0] != std::floor(v[0]) || v[1] != std::floor(v[1]))
          r.fail(n, fmt::format("key '{}' in [[blinker]] must be integers [lo, hi] with 1 <= lo <= hi, got [{}, {}]", key, v[0], v[1]));
        *lo = static_cast<int>(v[0]);
        *hi = static_cast<int>(v[1]);
      }
    }
    b.start_on = r.boolean(t, "start_on", "[[blinker]]", true);
    b.line = Reader::line_of(t);
    m.blinkers.push_back(std::move(b));
  });
  for_each_table(r, root, "mover", [&](const toml::table& t) {
    r.check_keys(t, "[[mover]]", {"at", "radius", "speed", "turn_std_deg", "sides", "colour"});
    MoverSpec s;
    s.at = r.point(t, "at", "[[mover]]");
    s.radius = r.number(t, "radius", "[[mover]]", s.radius);
    s.speed = r.number(t, "speed", "[[mover]]", s.speed);
    s.turn_std_deg = r.number(t, "turn_std_deg", "[[mover]]", s.turn_std_deg);
    s.sides = r.integer(t, "sides", "[[mover]]", s.sides);
    s.colour = r.colour(t, "[[mover]]", Colour::Blue);
    s.line = Reader::line_of(t);
    if (!(s.radius > 0)) r.fail(t.get("radius"), fmt::format("key 'radius' in [[mover]] must be > 0, got {}", s.radius));
    if (!(s.speed >= 0)) r.fail(t.get("speed"), fmt::format("key 'speed' in [[mover]] must be >= 0, got {}", s.speed));
    if (!(s.turn_std_deg >= 0)) r.fail(t.get("turn_std_deg"), fmt::format("key 'turn_std_deg' in [[mover]] must be >= 0, got {}", s.turn_std_deg));
    if (s.sides < 3 || s.sides > kMaxMoverSides)
      r.fail(t.get("sides"), fmt::format("key 'sides' in [[mover]] must be in [3, {}], got {}", kMaxMoverSides, s.sides));
    m.movers.push_back(s);
  });
  for_each_table(r, root, "location", [&](const toml::table& t) {
    r.check_keys(t, "[[location]]", {"label", "at"});
    m.locations.push_back({r.integer(t, "label", "[[location]]", 0, true), r.point(t, "at", "[[location]]"), Reader::line_of(t)});
  });
  for_each_table(r, root, "room", [&](const toml::table& t) {
    r.check_keys(t, "[[room]]", {"label", "name", "rect", "points", "closed"});
    RoomSpec s;
    s.label = r.integer(t, "label", "[[room]]", 0, true);
    s.name = r.string(t, "name", "[[room]]", fmt::format("room {}", s.label));
    s.shape = r.shape(t, "[[room]]", true);
    s.line = Reader::line_of(t);
    m.rooms.push_back(std::move(s));
  });
  for_each_table(r, root, "event", [&](const toml::table& t) {
    r.check_keys(t, "[[event]]", {"label", "name", "rect", "points", "closed", "heading_deg", "duration"});
    EventSpec e;
    e.label = r.integer(t, "label", "[[event]]", 0, true);
    e.name = r.string(t, "name", "[[event]]", fmt::format("event {}", e.label));
    e.shape = r.shape(t, "[[event]]", true);
    if (const toml::node* h = t.get("heading_deg")) {
      const auto v = r.numbers(*h, "heading_deg", "[[event]]", 2);
      e.heading_lo = wrap_angle(deg2rad(v[0]));
      e.heading_hi = wrap_angle(deg2rad(v[1]));
    }
    e.duration = r.integer(t, "duration", "[[event]]", e.duration);
    if (e.duration < 1) r.fail(t.get("duration"), fmt::format("key 'duration' in [[event]] must be >= 1, got {}", e.duration));
    e.line = Reader::line_of(t);
    m.events.push_back(std::move(e));
  });
  for_each_table(r, root, "region", [&](const toml::table& t) {
    r.check_keys(t, "[[region]]", {"name", "rect", "points", "closed"});
    RegionSpec g;
    g.name = r.string(t, "name", "[[region]]", "");
    if (g.name.empty()) r.fail(&t, "missing key 'name' in [[region]]");
    g.shape = r.shape(t, "[[region]]", true);
    g.line = Reader::line_of(t);
    m.regions.push_back(std::move(g));
  });
  m.validate();
  return m;
}

}  // namespace

MapSpec parse_map(std::string_view toml_text, std::string_view source) {
  const Reader reader{std::string(source)};
  toml::table root;
  try {
    root = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    throw InvalidArgument(fmt::format("{}:{}: malformed TOML: {}", source, e.source().begin.line, printable(e.description())));
  }
  return read_map(root, reader);
}

MapSpec load_map(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(fmt::format("cannot read map file {}", path.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_map(text.str(), path.string());
}

std::filesystem::path world_path(std::string_view name) {
  const char* env = std::getenv("RCNAV_WORLDS_DIR");
  const std::filesystem::path dir = env && *env ? std::filesystem::path(env) : std::filesystem::path(RCNAV_SIMS_WORLDS_DIR);
  return dir / (std::string(name) + ".toml");
}

MapSpec load_world(std::string_view name) {
  const auto path = world_path(name);
  if (!std::filesystem::exists(path))
    throw InvalidArgument(fmt::format("world '{}': no map file {}", name, path.string()));
  return load_map(path);
}

}  // namespace rcnav::sims
