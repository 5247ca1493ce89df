#include "rcnav/sims/sinar/explorer.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "rcnav/kernels/error.hpp"
#include "rcnav/sims/sensors.hpp"
#include "rcnav/sims/world.hpp"

namespace rcnav::sims::sinar {

namespace {
void require(bool ok, const char* field, double value) {
  if (!ok) throw InvalidArgument(std::string("controller.") + field + ": bad value " + std::to_string(value));
}
}  // namespace

void ExplorerOptions::validate() const {
  require(safe_distance > 0 && std::isfinite(safe_distance), "safe_distance", safe_distance);
  require(avoid_gain_deg >= 0 && std::isfinite(avoid_gain_deg), "avoid_gain_deg", avoid_gain_deg);
  require(target_gain >= 0 && target_gain <= 1, "target_gain", target_gain);
  require(wander_std_deg >= 0 && std::isfinite(wander_std_deg), "wander_std_deg", wander_std_deg);
  require(wander_corr >= 0 && wander_corr < 1, "wander_corr", wander_corr);
  require(max_turn_deg > 0 && max_turn_deg <= 180, "max_turn_deg", max_turn_deg);
}

ExplorerController::ExplorerController(const sims::RobotSim& robot, ExplorerOptions options)
    : robot_(&robot), o_(options) {
  o_.validate();
}

void ExplorerController::reset(std::uint64_t seed) {
  rng_ = Rng(seed);
  wander_ = 0.0;
  last_turn_ = 0.0;
}

sims::Action ExplorerController::act(const sims::Observation& obs) {
  const auto& fan = robot_->sensors();
  const auto& world = robot_->world();
  double left = 0.0, right = 0.0, front = 0.0, pmax = 0.0;
  double bearing_sum = 0.0;
  int yellow = 0;
  for (int i = 0; i < fan.size(); ++i) {
    const double a = fan.sensors()[static_cast<std::size_t>(i)].angle;
    const sims::RayHit h = fan.hit(world, obs.pose, i);
    if (h.kind == sims::HitKind::Target) {
      bearing_sum += a;
      ++yellow;
      continue;  // targets attract, they never repel
    }
    const double d = std::min(h.distance, fan.range());
    const double p = std::max(0.0, 1.0 - d / o_.safe_distance);
    pmax = std::max(pmax, p);
    const double w = std::cos(a);
    if (std::abs(a) < 0.2) front += p;
    if (a < -1e-9) right += p * w;
    if (a > 1e-9) left += p * w;
  }
  const double to_rad = 3.14159265358979323846 / 180.0;
  double turn = o_.avoid_gain_deg * (right - left);
  // An obstacle straight ahead: keep turning the way the free side (or the last turn) says.
  if (front > 0.0) {
    const double side = (right - left) != 0.0 ? (right > left ? 1.0 : -1.0) : (last_turn_ >= 0.0 ? 1.0 : -1.0);
    turn += side * o_.avoid_gain_deg * front;
  }
  if (o_.seek_targets && yellow > 0)
    turn += (1.0 - pmax) * o_.target_gain * (bearing_sum / yellow) / to_rad;
  wander_ = o_.wander_corr * wander_ +
            std::sqrt(1.0 - o_.wander_corr * o_.wander_corr) * o_.wander_std_deg * rng_.normal();
  turn += wander_;
  turn = std::clamp(turn, -o_.max_turn_deg, o_.max_turn_deg);
  last_turn_ = turn;
  return {turn, 0.0};
}

}  // namespace rcnav::sims::sinar
