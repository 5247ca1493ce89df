#pragma once
// The Webots controller of the thesis (4.2.1.2, B.2.2): "a simple algorithm which follows
// points from a predefined trajectory", at 3, 1.25 or 0.63 cm/s (E1, E2).
//
// rcnav's steering law (the thesis gives none): with e the bearing of the next waypoint
// relative to the heading, the robot turns in place while |e| > turn_in_place_deg, else
// drives at v = speed * cos(e) while turning at omega = turn_gain * e (both bounded by
// max_turn_rate); a waypoint within `reach` cm counts as reached, and the next one is drawn
// uniformly among the options of PathGraph (worlds.hpp). The speed toward a waypoint is the
// waypoint's own speed if the graph sets one, else `speed`. It reads the pose of the
// Observation (ground truth): it is a teacher, not a learner.
#include <cstdint>

#include "rcnav/kernels/random.hpp"
#include "rcnav/sims/controller.hpp"
#include "rcnav/sims/epuck/model.hpp"
#include "rcnav/sims/epuck/worlds.hpp"

namespace rcnav::sims::epuck {

struct WaypointOptions {
  double speed = 3.0;              // cm/s (3, 1.25 or 0.63 in the thesis)
  double reach = 1.5;              // cm
  double turn_gain = 2.0;          // rad/s per rad of bearing error
  double max_turn_rate = 1.5;      // rad/s
  double turn_in_place_deg = 60.0;
  void validate() const;
};

class WaypointFollower final : public Controller {
 public:
  WaypointFollower(const EpuckModel& model, PathGraph paths, WaypointOptions options = {});
  // The first target is the waypoint nearest to the robot at the first act().
  void reset(std::uint64_t seed) override;
  Action act(const Observation& obs) override;

  int target_label() const noexcept;    // 0 before the first act()
  int previous_label() const noexcept;  // the waypoint reached last, 0 if none
  std::int64_t reached() const noexcept { return reached_; }

 private:
  int choose_next(int at, int from);

  EpuckModel model_;
  PathGraph paths_;
  WaypointOptions options_;
  Rng rng_{0};
  int target_ = -1, previous_ = -1;
  std::int64_t reached_ = 0;
};

}  // namespace rcnav::sims::epuck
