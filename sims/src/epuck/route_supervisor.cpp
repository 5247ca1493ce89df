#include "rcnav/sims/epuck/route_supervisor.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <numbers>

#include "rcnav/kernels/error.hpp"

namespace rcnav::sims::epuck {
namespace {

const RoomSpec* find_room(const MapSpec& map, int label) {
  for (const auto& r : map.rooms)
    if (r.label == label) return &r;
  return nullptr;
}

Vec2 centre(const RoomSpec& r) {
  const Box b = r.shape.bounds();
  return 0.5 * (b.lo + b.hi);
}

// Angle from `a` clockwise to `b`, in (0, 2 pi].
double clockwise(double a, double b) {
  double d = std::fmod(a - b, 2.0 * std::numbers::pi);
  if (d <= 0) d += 2.0 * std::numbers::pi;
  return d;
}

}  // namespace

std::vector<int> plan_route(const NavSpec& nav, int from, int to) {
  if (from == to) return {from};
  for (const auto& r : nav.routes)
    if (r.front() == from && r.back() == to) return r;
  // Breadth-first search; neighbours visited in increasing room order, so the route found is
  // the lexicographically smallest among the shortest ones.
  std::vector<int> rooms;
  for (const auto& d : nav.doors) rooms.push_back(std::max(d.room_a, d.room_b));
  const int n = rooms.empty() ? 0 : *std::max_element(rooms.begin(), rooms.end()) + 1;
  if (from < 0 || to < 0 || from >= n || to >= n) return {};
  std::vector<int> parent(static_cast<std::size_t>(n), -1);
  std::deque<int> queue{from};
  parent[static_cast<std::size_t>(from)] = from;
  while (!queue.empty()) {
    const int r = queue.front();
    queue.pop_front();
    for (int s = 0; s < n; ++s)
      if (parent[static_cast<std::size_t>(s)] < 0 && nav.door(r, s)) {
        parent[static_cast<std::size_t>(s)] = r;
        queue.push_back(s);
      }
  }
  if (parent[static_cast<std::size_t>(to)] < 0) return {};
  std::vector<int> path{to};
  while (path.back() != from) path.push_back(parent[static_cast<std::size_t>(path.back())]);
  std::reverse(path.begin(), path.end());
  return path;
}

Attractor attractor_for(const MapSpec& map, const NavSpec& nav, int room, Vec2 entry, int next) {
  const RoomSpec* r = find_room(map, room);
  const DoorSpec* target = nav.door(room, next);
  if (!r || !target) throw InvalidArgument(fmt::format("attractor_for: no door from room {} to room {}", room, next));
  const Vec2 c = centre(*r);
  const auto angle = [&](Vec2 p) { return std::atan2(p.y - c.y, p.x - c.x); };
  const double a0 = angle(entry), at = angle(target->at);
  // The first door met going clockwise (Left attractor) and counter-clockwise (Right),
  // ignoring a door at the entry point itself.
  double best_cw = 1e300, best_ccw = 1e300;
  const DoorSpec *first_cw = nullptr, *first_ccw = nullptr;
  for (const auto& d : nav.doors) {
    if (d.room_a != room && d.room_b != room) continue;
    if (norm(d.at - entry) < 1e-6) continue;
    const double a = angle(d.at);
    const double cw = clockwise(a0, a), ccw = clockwise(a, a0);
    if (cw < best_cw) best_cw = cw, first_cw = &d;
    if (ccw < best_ccw) best_ccw = ccw, first_ccw = &d;
  }
  if (first_cw == target) return Attractor::Left;
  if (first_ccw == target) return Attractor::Right;
  return clockwise(a0, at) <= clockwise(at, a0) ? Attractor::Left : Attractor::Right;
}

RouteSupervisor::RouteSupervisor(const EpuckModel& model, std::shared_ptr<const WorldGeometry> geometry, NavSpec nav,
                                 RouteOptions options, const AttractorGains& gains)
    : model_(model),
      geometry_(std::move(geometry)),
      nav_(std::move(nav)),
      options_(std::move(options)),
      left_(left_attractor(model_, gains)),
      right_(right_attractor(model_, gains)) {
  if (!geometry_) throw InvalidArgument("RouteSupervisor: the world geometry is null");
  if (nav_.doors.empty()) throw InvalidArgument(fmt::format("RouteSupervisor: world '{}' lists no [[door]]", geometry_->spec().name));
  if (options_.next_goal_on_arrival && nav_.goal_rooms.size() < 2)
    throw InvalidArgument("RouteSupervisor: next_goal_on_arrival needs at least 2 goal_rooms in the world");
}

void RouteSupervisor::reset(std::uint64_t seed) {
  rng_ = Rng(seed);
  goal_ = options_.goal;
  current_ = previous_ = 0;
  last_behaviour_ = 0.0;
  plan_.clear();
  attractor_ = Attractor::Left;
  arrivals_ = 0;
  started_ = false;
}

void RouteSupervisor::replan(Vec2 entry) {
  plan_ = current_ > 0 && goal_ > 0 ? plan_route(nav_, current_, goal_) : std::vector<int>{};
  if (plan_.size() >= 2) {
    const DoorSpec* in = previous_ > 0 ? nav_.door(current_, previous_) : nullptr;
    attractor_ = attractor_for(geometry_->spec(), nav_, current_, in ? in->at : entry, plan_[1]);
  }
}

Action RouteSupervisor::act(const Observation& obs) {
  const Vec2 p = obs.pose.position();
  bool changed = !started_;
  if (obs.behaviour >= 1.0 && obs.behaviour != last_behaviour_) {
    goal_ = static_cast<int>(std::lround(obs.behaviour));
    changed = true;
  }
  last_behaviour_ = obs.behaviour;
  const int room = geometry_->room_at(p);
  if (room > 0 && room != current_) {
    if (current_ > 0) previous_ = current_;
    current_ = room;
    changed = true;
  }
  if (current_ > 0 && current_ == goal_ && changed) {
    ++arrivals_;
    if (options_.next_goal_on_arrival) {
      std::vector<int> others;
      for (int g : nav_.goal_rooms)
        if (g != current_) others.push_back(g);
      goal_ = others[rng_.below(others.size())];
      if (options_.goal_sink) options_.goal_sink(goal_);
    }
  }
  if (changed) replan(p);
  started_ = true;
  const Braitenberg& b = attractor_ == Attractor::Left ? left_ : right_;
  return wheels_to_action(model_, limit_wheels(model_, braitenberg_wheels(b, obs.distance)));
}

}  // namespace rcnav::sims::epuck
