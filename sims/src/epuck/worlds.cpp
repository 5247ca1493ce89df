// sims/worlds/epuck/<name>.nav.toml -> NavSpec, checked against the world's map.
#include "rcnav/sims/epuck/worlds.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "rcnav/kernels/error.hpp"

namespace rcnav::sims::epuck {
namespace {

class NavReader {
 public:
  NavReader(std::string source, const MapSpec& map) : source_(std::move(source)), map_(map) {}

  [[noreturn]] void fail(const toml::node* where, const std::string& what) const {
    const int line = where ? static_cast<int>(where->source().begin.line) : 0;
    throw InvalidArgument(fmt::format("{}:{}: {}", source_, line, what));
  }
  void check_keys(const toml::table& t, std::string_view where, std::initializer_list<std::string_view> allowed) const {
    for (auto&& [key, value] : t) {
      bool ok = false;
      for (auto a : allowed) ok = ok || key.str() == a;
      if (!ok) {
        std::string list;
        for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(&value, fmt::format("unknown key '{}' in {} (expected one of: {})", key.str(), where, list));
      }
    }
  }
  double number(const toml::node& n, std::string_view what) const {
    if (!n.is_number()) fail(&n, fmt::format("{} must be a number", what));
    return *n.value<double>();
  }
  int integer(const toml::node& n, std::string_view what) const {
    if (!n.is_integer()) fail(&n, fmt::format("{} must be an integer", what));
    return static_cast<int>(*n.value<std::int64_t>());
  }
  const toml::array& array(const toml::node& n, std::string_view what) const {
    const toml::array* a = n.as_array();
    if (!a) fail(&n, fmt::format("{} must be an array", what));
    return *a;
  }
  // [[a, b], ...] of integer pairs.
  std::vector<std::pair<int, int>> pairs(const toml::node& n, std::string_view what) const {
    std::vector<std::pair<int, int>> out;
    for (const toml::node& e : array(n, what)) {
      const toml::array& p = array(e, what);
      if (p.size() != 2) fail(&e, fmt::format("every entry of {} must be a pair [a, b]", what));
      out.push_back({integer(*p.get(0), what), integer(*p.get(1), what)});
    }
    return out;
  }
  Vec2 point(const toml::table& t, std::string_view key, std::string_view where) const {
    const toml::node* n = t.get(key);
    if (!n) fail(&t, fmt::format("missing key '{}' in {}", key, where));
    const toml::array& a = array(*n, fmt::format("key '{}' in {}", key, where));
    if (a.size() != 2) fail(n, fmt::format("key '{}' in {} must be [x, y]", key, where));
    return {number(*a.get(0), key), number(*a.get(1), key)};
  }
  int location(const toml::node& where, int label) const {
    for (const auto& l : map_.locations)
      if (l.label == label) return label;
    fail(&where, fmt::format("label {} is not a [[location]] of map '{}'", label, map_.name));
  }
  int room(const toml::node& where, int label) const {
    for (const auto& r : map_.rooms)
      if (r.label == label) return label;
    fail(&where, fmt::format("room {} is not a [[room]] of map '{}'", label, map_.name));
  }

 private:
  std::string source_;
  const MapSpec& map_;
};

PathGraph read_paths(const toml::table& t, const NavReader& r, const MapSpec& map) {
  r.check_keys(t, "[paths]", {"edges", "oneway", "reverse", "speed"});
  PathGraph g;
  std::map<int, int> index;
  const auto node = [&](const toml::node& where, int label) {
    r.location(where, label);
    auto [it, fresh] = index.emplace(label, static_cast<int>(g.nodes.size()));
    if (fresh) {
      PathNode n;
      n.label = label;
      for (const auto& l : map.locations)
        if (l.label == label) n.at = l.at;
      g.nodes.push_back(n);
    }
    return it->second;
  };
  const auto link = [&](const toml::node& where, int a, int b) {
    if (a == b) r.fail(&where, fmt::format("path from label {} to itself", a));
    auto& next = g.nodes[static_cast<std::size_t>(a)].next;
    if (std::find(next.begin(), next.end(), b) == next.end()) next.push_back(b);
  };
  for (const char* key : {"edges", "oneway"}) {
    const toml::node* n = t.get(key);
    if (!n) continue;
    for (auto [a, b] : r.pairs(*n, fmt::format("[paths] {}", key))) {
      const int ia = node(*n, a), ib = node(*n, b);
      link(*n, ia, ib);
      if (std::string_view(key) == "edges") link(*n, ib, ia);
    }
  }
  if (g.nodes.empty()) r.fail(&t, "[paths] needs 'edges' or 'oneway'");
  if (const toml::node* n = t.get("reverse"))
    for (const toml::node& e : r.array(*n, "[paths] reverse")) {
      const int label = r.integer(e, "[paths] reverse");
      const int i = g.index(label);
      if (i < 0) r.fail(&e, fmt::format("[paths] reverse: label {} is on no path", label));
      g.nodes[static_cast<std::size_t>(i)].reverse = true;
    }
  if (const toml::node* n = t.get("speed"))
    for (const toml::node& e : r.array(*n, "[paths] speed")) {
      const toml::array& p = r.array(e, "[paths] speed");
      if (p.size() != 2) r.fail(&e, "every entry of [paths] speed must be [label, cm/s]");
      const int label = r.integer(*p.get(0), "[paths] speed label");
      const double v = r.number(*p.get(1), "[paths] speed");
      const int i = g.index(label);
      if (i < 0) r.fail(&e, fmt::format("[paths] speed: label {} is on no path", label));
      if (!(v > 0)) r.fail(&e, fmt::format("[paths] speed of label {} must be > 0 cm/s, got {}", label, v));
      g.nodes[static_cast<std::size_t>(i)].speed = v;
    }
  for (const auto& n : g.nodes)
    if (n.next.empty()) r.fail(&t, fmt::format("[paths]: label {} has no way out (a oneway path ends there)", n.label));
  return g;
}

NavSpec read_nav(const toml::table& root, const NavReader& r, const MapSpec& map) {
  r.check_keys(root, "the navigation file", {"paths", "door", "start", "route", "goal_rooms"});
  NavSpec nav;
  if (const toml::node* p = root.get("paths")) {
    const toml::table* t = p->as_table();
    if (!t) r.fail(p, "'paths' must be a table [paths]");
    nav.paths = read_paths(*t, r, map);
  }
  const auto tables = [&](std::string_view key, auto&& f) {
    const toml::node* n = root.get(key);
    if (!n) return;
    for (const toml::node& e : r.array(*n, fmt::format("'{}'", key))) {
      const toml::table* t = e.as_table();
      if (!t) r.fail(&e, fmt::format("every '{}' entry must be a table [[{}]]", key, key));
      f(*t);
    }
  };
  tables("door", [&](const toml::table& t) {
    r.check_keys(t, "[[door]]", {"rooms", "at"});
    const toml::node* rooms = t.get("rooms");
    if (!rooms) r.fail(&t, "missing key 'rooms' in [[door]]");
    const toml::array& a = r.array(*rooms, "key 'rooms' in [[door]]");
    if (a.size() != 2) r.fail(rooms, "key 'rooms' in [[door]] must be [a, b]");
    DoorSpec d;
    d.room_a = r.room(*rooms, r.integer(*a.get(0), "[[door]] rooms"));
    d.room_b = r.room(*rooms, r.integer(*a.get(1), "[[door]] rooms"));
    if (d.room_a == d.room_b) r.fail(rooms, fmt::format("[[door]] joins room {} to itself", d.room_a));
    if (nav.door(d.room_a, d.room_b)) r.fail(rooms, fmt::format("[[door]] {}-{} is listed twice", d.room_a, d.room_b));
    d.at = r.point(t, "at", "[[door]]");
    d.line = static_cast<int>(t.source().begin.line);
    nav.doors.push_back(d);
  });
  tables("start", [&](const toml::table& t) {
    r.check_keys(t, "[[start]]", {"room", "at", "heading_deg"});
    StartSpec s;
    const toml::node* room = t.get("room");
    if (!room) r.fail(&t, "missing key 'room' in [[start]]");
    s.room = r.room(*room, r.integer(*room, "[[start]] room"));
    const Vec2 p = r.point(t, "at", "[[start]]");
    const toml::node* h = t.get("heading_deg");
    s.pose = {p.x, p.y, h ? deg2rad(r.number(*h, "[[start]] heading_deg")) : 0.0};
    for (const auto& rs : map.rooms)
      if (rs.label == s.room && !rs.shape.contains(p))
        r.fail(&t, fmt::format("[[start]] at [{}, {}] lies outside room {}", p.x, p.y, s.room));
    if (nav.start(s.room)) r.fail(&t, fmt::format("[[start]] for room {} is listed twice", s.room));
    s.line = static_cast<int>(t.source().begin.line);
    nav.starts.push_back(s);
  });
  tables("route", [&](const toml::table& t) {
    r.check_keys(t, "[[route]]", {"rooms"});
    const toml::node* rooms = t.get("rooms");
    if (!rooms) r.fail(&t, "missing key 'rooms' in [[route]]");
    std::vector<int> seq;
    for (const toml::node& e : r.array(*rooms, "key 'rooms' in [[route]]")) seq.push_back(r.room(e, r.integer(e, "[[route]] rooms")));
    if (seq.size() < 2) r.fail(rooms, "a [[route]] needs at least 2 rooms");
    for (std::size_t i = 0; i + 1 < seq.size(); ++i)
      if (!nav.door(seq[i], seq[i + 1]))
        r.fail(rooms, fmt::format("[[route]]: no [[door]] joins rooms {} and {} (list the doors first)", seq[i], seq[i + 1]));
    nav.routes.push_back(std::move(seq));
  });
  if (const toml::node* g = root.get("goal_rooms"))
    for (const toml::node& e : r.array(*g, "goal_rooms")) nav.goal_rooms.push_back(r.room(e, r.integer(e, "goal_rooms")));
  return nav;
}

}  // namespace

int PathGraph::index(int label) const noexcept {
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].label == label) return static_cast<int>(i);
  return -1;
}

int PathGraph::nearest(Vec2 p) const noexcept {
  int best = -1;
  double best_d = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const double d = norm2(nodes[i].at - p);
    if (best < 0 || d < best_d) {
      best = static_cast<int>(i);
      best_d = d;
    }
  }
  return best;
}

const DoorSpec* NavSpec::door(int a, int b) const noexcept {
  for (const auto& d : doors)
    if ((d.room_a == a && d.room_b == b) || (d.room_a == b && d.room_b == a)) return &d;
  return nullptr;
}

const StartSpec* NavSpec::start(int room) const noexcept {
  for (const auto& s : starts)
    if (s.room == room) return &s;
  return nullptr;
}

NavSpec parse_nav(std::string_view text, const MapSpec& map, std::string_view source) {
  const NavReader reader(std::string(source), map);
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw InvalidArgument(fmt::format("{}:{}: malformed TOML: {}", source, e.source().begin.line, e.description()));
  }
  return read_nav(root, reader, map);
}

NavSpec load_nav(const std::filesystem::path& path, const MapSpec& map) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(fmt::format("cannot read navigation file {}", path.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_nav(text.str(), map, path.string());
}

EpuckWorld load_epuck_world(std::string_view name) {
  EpuckWorld w;
  MapSpec map = load_world(name);
  const auto nav_path = world_path(name).parent_path() / "epuck" / (std::string(name) + ".nav.toml");
  if (std::filesystem::exists(nav_path)) w.nav = load_nav(nav_path, map);
  w.geometry = std::make_shared<const WorldGeometry>(std::move(map));
  return w;
}

}  // namespace rcnav::sims::epuck
