#include "rcnav/sims/epuck/export.hpp"

#include "rcnav/kernels/npy.hpp"
#include "rcnav/sims/epuck/drive.hpp"

namespace rcnav::sims::epuck {

std::vector<double> wheel_columns(const Recording& rec, const EpuckModel& model, bool commanded) {
  const std::vector<double>& a = commanded ? rec.action() : rec.applied();
  std::vector<double> out(2 * rec.size());
  for (std::size_t t = 0; t < rec.size(); ++t) {
    const WheelSpeeds w = action_to_wheels(model, {a[2 * t], a[2 * t + 1]});
    out[2 * t] = w.left;
    out[2 * t + 1] = w.right;
  }
  return out;
}

std::vector<int> previous_rooms(const std::vector<int>& room) {
  std::vector<int> out(room.size(), 0);
  int current = 0, previous = 0;
  for (std::size_t t = 0; t < room.size(); ++t) {
    if (room[t] > 0 && room[t] != current) {
      if (current > 0) previous = current;
      current = room[t];
    }
    out[t] = previous;
  }
  return out;
}

void save_epuck_npy(const Recording& rec, const EpuckModel& model, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const std::size_t T = rec.size();
  npy::save(dir / "wheels.npy", npy::Array{{T, 2}, wheel_columns(rec, model, true)});
  npy::save(dir / "wheels_applied.npy", npy::Array{{T, 2}, wheel_columns(rec, model, false)});
  const auto prev = previous_rooms(rec.room());
  npy::save(dir / "previous_room.npy", npy::Array{{T}, std::vector<double>(prev.begin(), prev.end())});
}

}  // namespace rcnav::sims::epuck
