#include "rcnav/sims/recording.hpp"

#include <fmt/format.h>

#include <string>

#include "rcnav/kernels/atomic_file.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/npy.hpp"

namespace rcnav::sims {

Recording::Recording(int n_distance, int n_colour) : n_distance_(n_distance), n_colour_(n_colour) {
  if (n_distance < 0 || n_colour < 0)
    throw InvalidArgument(fmt::format("Recording: sensor counts must be >= 0, got {} and {}", n_distance, n_colour));
}

void Recording::reserve(std::size_t steps) {
  distance_.reserve(steps * n_distance_);
  colour_.reserve(steps * n_colour_);
  pose_.reserve(3 * steps);
  action_.reserve(2 * steps);
  applied_.reserve(2 * steps);
  behaviour_.reserve(steps);
  location_.reserve(steps);
  room_.reserve(steps);
  event_.reserve(steps);
  capture_.reserve(steps);
  collision_.reserve(steps);
  held_.reserve(steps);
}

void Recording::append(const Observation& obs, const Action& commanded, const Action& applied, const Labels& labels,
                       const StepOutcome& outcome) {
  if (static_cast<int>(obs.distance.size()) != n_distance_ || static_cast<int>(obs.colour.size()) < n_colour_)
    throw InvalidArgument(fmt::format("Recording: observation has {} distance / {} colour readings, recording expects {} / {}",
                                      obs.distance.size(), obs.colour.size(), n_distance_, n_colour_));
  distance_.insert(distance_.end(), obs.distance.begin(), obs.distance.end());
  colour_.insert(colour_.end(), obs.colour.begin(), obs.colour.begin() + n_colour_);
  pose_.insert(pose_.end(), {obs.pose.x, obs.pose.y, wrap_angle(obs.pose.heading)});
  action_.insert(action_.end(), {commanded.turn_deg, commanded.speed});
  applied_.insert(applied_.end(), {applied.turn_deg, applied.speed});
  behaviour_.push_back(obs.behaviour);
  location_.push_back(labels.location);
  room_.push_back(labels.room);
  event_.push_back(labels.event);
  capture_.push_back(outcome.captured + 1);
  collision_.push_back(outcome.collided ? 1 : 0);
  held_.push_back(obs.held ? 1 : 0);
}

void Recording::append(const Recording& o) {
  if (o.n_distance_ != n_distance_ || o.n_colour_ != n_colour_)
    throw InvalidArgument(fmt::format("Recording: cannot append a recording with {} / {} sensors to one with {} / {}",
                                      o.n_distance_, o.n_colour_, n_distance_, n_colour_));
  const auto cat = [](auto& a, const auto& b) { a.insert(a.end(), b.begin(), b.end()); };
  cat(distance_, o.distance_);
  cat(colour_, o.colour_);
  cat(pose_, o.pose_);
  cat(action_, o.action_);
  cat(applied_, o.applied_);
  cat(behaviour_, o.behaviour_);
  cat(location_, o.location_);
  cat(room_, o.room_);
  cat(event_, o.event_);
  cat(capture_, o.capture_);
  cat(collision_, o.collision_);
  cat(held_, o.held_);
}

std::int64_t Recording::collisions() const noexcept {
  std::int64_t n = 0;
  for (auto c : collision_) n += c;
  return n;
}

std::int64_t Recording::captures() const noexcept {
  std::int64_t n = 0;
  for (auto c : capture_) n += c > 0;
  return n;
}

namespace {

template <class T>
npy::Array as_array(const std::vector<T>& v, std::size_t rows, std::size_t cols) {
  npy::Array a;
  a.shape = cols == 0 ? std::vector<std::size_t>{rows} : std::vector<std::size_t>{rows, cols};
  a.data.assign(v.begin(), v.end());
  return a;
}

}  // namespace

void Recording::save_npy(const std::filesystem::path& dir) const {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError(fmt::format("cannot create folder {}: {}", dir.string(), ec.message()));
  const std::size_t T = size();
  npy::save(dir / "distance.npy", as_array(distance_, T, n_distance_));
  if (n_colour_ > 0) npy::save(dir / "colour.npy", as_array(colour_, T, n_colour_));
  npy::save(dir / "pose.npy", as_array(pose_, T, 3));
  npy::save(dir / "action.npy", as_array(action_, T, 2));
  npy::save(dir / "applied.npy", as_array(applied_, T, 2));
  npy::save(dir / "location.npy", as_array(location_, T, 0));
  npy::save(dir / "room.npy", as_array(room_, T, 0));
  npy::save(dir / "event.npy", as_array(event_, T, 0));
  npy::save(dir / "collision.npy", as_array(collision_, T, 0));
  npy::save(dir / "capture.npy", as_array(capture_, T, 0));
  npy::save(dir / "behaviour.npy", as_array(behaviour_, T, 0));
  npy::save(dir / "held.npy", as_array(held_, T, 0));
}

void Recording::save_csv(const std::filesystem::path& file) const {
  std::string out = "step,x,y,heading";
  for (int i = 0; i < n_distance_; ++i) out += fmt::format(",d{}", i);
  for (int i = 0; i < n_colour_; ++i) out += fmt::format(",c{}", i);
  out += ",turn_deg,speed,applied_turn_deg,applied_speed,location,room,event,collision,capture,behaviour,held\n";
  for (std::size_t t = 0; t < size(); ++t) {
    out += fmt::format("{},{:.17g},{:.17g},{:.17g}", t, pose_[3 * t], pose_[3 * t + 1], pose_[3 * t + 2]);
    for (int i = 0; i < n_distance_; ++i) out += fmt::format(",{:.17g}", distance_[t * n_distance_ + i]);
    for (int i = 0; i < n_colour_; ++i) out += fmt::format(",{:.17g}", colour_[t * n_colour_ + i]);
    out += fmt::format(",{:.17g},{:.17g},{:.17g},{:.17g},{},{},{},{},{},{:.17g},{}\n", action_[2 * t], action_[2 * t + 1],
                       applied_[2 * t], applied_[2 * t + 1], location_[t], room_[t], event_[t], collision_[t], capture_[t],
                       behaviour_[t], held_[t]);
  }
  write_file_atomically(file, out);
}

}  // namespace rcnav::sims
