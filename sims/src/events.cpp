#include "rcnav/sims/events.hpp"

namespace rcnav::sims {

bool heading_in_range(double h, double lo, double hi) noexcept {
  h = wrap_angle(h);
  return lo <= hi ? (h >= lo && h <= hi) : (h >= lo || h <= hi);
}

EventTracker::EventTracker(const MapSpec& spec) : spec_(&spec), state_(spec.events.size()) {}

void EventTracker::reset() {
  state_.assign(spec_->events.size(), State{});
  step_ = 0;
  first_ = true;
}

int EventTracker::update(const Pose& pose) {
  int label = 0;
  std::int64_t latest = -1;
  const Vec2 p = pose.position();
  for (std::size_t i = 0; i < state_.size(); ++i) {
    const EventSpec& e = spec_->events[i];
    State& s = state_[i];
    if (s.remaining > 0) --s.remaining;
    const bool inside = e.shape.contains(p);
    if (inside && !s.inside && !first_ && heading_in_range(pose.heading, e.heading_lo, e.heading_hi)) {
      s.remaining = e.duration;
      s.fired_at = step_;
    }
    s.inside = inside;
    if (s.remaining > 0 && s.fired_at > latest) {
      latest = s.fired_at;
      label = e.label;
    }
  }
  first_ = false;
  ++step_;
  return label;
}

}  // namespace rcnav::sims
