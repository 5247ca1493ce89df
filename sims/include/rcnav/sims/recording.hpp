#pragma once
// Everything that happened in a run, one row per step, exportable as .npy (and CSV for
// small runs). Row t holds what the robot sensed at step t, the pose it sensed it at, the
// command it chose from it, and what the move of step t caused (collision, capture).
//
// Files written by save_npy(dir) (T = steps, n = sensors; float64, C order):
//   distance.npy  T x n   normalised distance readings (noisy, as the controller saw them)
//   colour.npy    T x n   colour codes (only when the robot has colour sensors)
//   pose.npy      T x 3   x, y (map units), heading (radians, (-pi, pi])
//   action.npy    T x 2   commanded turn (degrees) and speed (map units per step)
//   applied.npy   T x 2   the same after limits and actuator noise (what moved the robot)
//   location.npy, room.npy, event.npy    T   labels (0 = none)
//   collision.npy T   1 if the move collided     capture.npy T   captured target index + 1, or 0
//   behaviour.npy T   behaviour-selection input  held.npy    T   1 if the robot was held still
#include <cstdint>
#include <filesystem>
#include <vector>

#include "rcnav/sims/controller.hpp"
#include "rcnav/sims/events.hpp"
#include "rcnav/sims/robot_sim.hpp"

namespace rcnav::sims {

class Recording {
 public:
  Recording() = default;
  Recording(int n_distance, int n_colour);

  void reserve(std::size_t steps);
  void append(const Observation& obs, const Action& commanded, const Action& applied, const Labels& labels,
              const StepOutcome& outcome);
  // Appends all rows of `other` (same sensor counts), e.g. to concatenate the EE and TS stages.
  void append(const Recording& other);

  std::size_t size() const noexcept { return location_.size(); }
  int n_distance() const noexcept { return n_distance_; }
  int n_colour() const noexcept { return n_colour_; }

  // Row-major columns.
  const std::vector<double>& distance() const noexcept { return distance_; }
  const std::vector<double>& colour() const noexcept { return colour_; }
  const std::vector<double>& pose() const noexcept { return pose_; }
  const std::vector<double>& action() const noexcept { return action_; }
  const std::vector<double>& applied() const noexcept { return applied_; }
  const std::vector<int>& location() const noexcept { return location_; }
  const std::vector<int>& room() const noexcept { return room_; }
  const std::vector<int>& event() const noexcept { return event_; }
  const std::vector<std::uint8_t>& collision() const noexcept { return collision_; }
  const std::vector<int>& capture() const noexcept { return capture_; }
  const std::vector<double>& behaviour() const noexcept { return behaviour_; }
  const std::vector<std::uint8_t>& held() const noexcept { return held_; }

  Pose pose_at(std::size_t t) const noexcept { return {pose_[3 * t], pose_[3 * t + 1], pose_[3 * t + 2]}; }
  std::int64_t collisions() const noexcept;
  std::int64_t captures() const noexcept;

  // Writes the .npy files listed above into `dir` (created if missing), atomically each.
  void save_npy(const std::filesystem::path& dir) const;
  // One CSV table with a header row (step, x, y, heading, d0.., c0.., turn, speed, ...).
  void save_csv(const std::filesystem::path& file) const;

 private:
  int n_distance_ = 0, n_colour_ = 0;
  std::vector<double> distance_, colour_, pose_, action_, applied_, behaviour_;
  std::vector<int> location_, room_, event_, capture_;
  std::vector<std::uint8_t> collision_, held_;
};

}  // namespace rcnav::sims
