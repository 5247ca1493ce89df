#pragma once
// The supervisor of the thesis's chapter 5 (5.3.2): for a start and a goal room it drives the
// robot room by room with one of two primitive behaviours, the Left and Right Braitenberg
// attractors (braitenberg.hpp), and labels the current and previously visited room (E4, E5).
//
// rcnav's rule (the thesis gives none): the room sequence is the world's preferred [[route]]
// from the current room to the goal if one is listed, else a shortest one over the doors
// (ties broken by the smallest room numbers). In each room the supervisor picks the
// attractor that leaves by the door to the next room: the Left attractor follows walls on
// its left and so circulates clockwise, leaving by the first door clockwise from where it
// entered (the entry door, or the robot's position in the start room, seen from the room's
// centre); the Right attractor, counter-clockwise. It replans whenever the robot enters a
// room (so a wrong door still leads to the goal) or the goal changes.
//
// The goal is the behaviour input of the Observation (rounded to a room number) when it is
// >= 1, else options.goal; Script::set_behaviour changes it during a run (the goal changes of
// Fig. 5.8(c)). With next_goal_on_arrival, reaching the goal draws a new goal among the
// world's goal_rooms and reports it to goal_sink (e.g. [&](int g) { sim.set_behaviour(g); },
// so that recordings carry it). The room labels come from the pose of the Observation
// (ground truth): it is a teacher.
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "rcnav/kernels/random.hpp"
#include "rcnav/sims/controller.hpp"
#include "rcnav/sims/epuck/braitenberg.hpp"
#include "rcnav/sims/epuck/worlds.hpp"

namespace rcnav::sims::epuck {

enum class Attractor { Left, Right };

struct RouteOptions {
  int goal = 0;                       // used while the behaviour input is < 1
  bool next_goal_on_arrival = false;  // draw a new goal when the goal room is reached
  std::function<void(int)> goal_sink;
};

// The room sequence from `from` to `to` (both included; {from} when equal); empty when the
// doors do not connect them.
std::vector<int> plan_route(const NavSpec& nav, int from, int to);

// The attractor that, entering `room` at point `entry` (or starting there), leaves it by the
// door to `next`, by the clockwise order of the room's doors around its centre.
Attractor attractor_for(const MapSpec& map, const NavSpec& nav, int room, Vec2 entry, int next);

class RouteSupervisor final : public Controller {
 public:
  RouteSupervisor(const EpuckModel& model, std::shared_ptr<const WorldGeometry> geometry, NavSpec nav,
                  RouteOptions options = {}, const AttractorGains& gains = {});
  void reset(std::uint64_t seed) override;
  Action act(const Observation& obs) override;

  int goal() const noexcept { return goal_; }
  int current_room() const noexcept { return current_; }
  int previous_room() const noexcept { return previous_; }  // 0 until the first room change
  const std::vector<int>& plan() const noexcept { return plan_; }
  Attractor attractor() const noexcept { return attractor_; }
  std::int64_t arrivals() const noexcept { return arrivals_; }

 private:
  void replan(Vec2 entry);

  EpuckModel model_;
  std::shared_ptr<const WorldGeometry> geometry_;
  NavSpec nav_;
  RouteOptions options_;
  Braitenberg left_, right_;
  Rng rng_{0};
  int goal_ = 0, current_ = 0, previous_ = 0;
  double last_behaviour_ = 0.0;
  std::vector<int> plan_;
  Attractor attractor_ = Attractor::Left;
  std::int64_t arrivals_ = 0;
  bool started_ = false;
};

}  // namespace rcnav::sims::epuck
