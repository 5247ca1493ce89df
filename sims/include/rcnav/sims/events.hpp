#pragma once
// Labels of the robot's situation at each step: nearest location, room, and active event.
//
// Events (thesis 4.3.1): "when the robot passes through a predefined location with a specific
// heading, an event should be detected for a short time interval". An event fires at the
// step its region is entered (the robot was outside it at the previous step) with a heading
// in its range, and stays active for `duration` steps; when several are active the most
// recently fired one is reported.
#include <cstdint>
#include <vector>

#include "rcnav/sims/map.hpp"
#include "rcnav/sims/world.hpp"

namespace rcnav::sims {

struct Labels {
  int location = 0;  // nearest [[location]] label (0 if the map has none)
  int room = 0;      // [[room]] containing the robot (0 if none)
  int event = 0;     // active [[event]] label (0 if none)
};

class EventTracker {
 public:
  explicit EventTracker(const MapSpec& spec);
  // Forgets the history (the next update cannot count as entering a region it starts in).
  void reset();
  // Label of the active event for the robot at `pose` at this step (call once per step).
  int update(const Pose& pose);

 private:
  struct State {
    bool inside = false;
    int remaining = 0;
    std::int64_t fired_at = -1;
  };
  const MapSpec* spec_;
  std::vector<State> state_;
  std::int64_t step_ = 0;
  bool first_ = true;
};

// Whether heading h (radians) lies in [lo, hi], wrapping through pi when lo > hi.
bool heading_in_range(double h, double lo, double hi) noexcept;

}  // namespace rcnav::sims
