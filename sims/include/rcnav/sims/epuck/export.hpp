#pragma once
// e-puck columns that a Recording (recording.hpp) does not hold directly, derived from it:
// wheel speeds in steps/s (what the thesis's e-puck datasets and the HRC navigation module
// use, from the recorded Actions with drive.hpp's exact inverse) and the previously visited
// room (chapter 5's localisation targets).
#include <filesystem>
#include <vector>

#include "rcnav/sims/epuck/model.hpp"
#include "rcnav/sims/recording.hpp"

namespace rcnav::sims::epuck {

// T x 2 row-major (left, right) wheel speeds of the recorded commands (`commanded` false:
// of the applied speeds, after limits and slip).
std::vector<double> wheel_columns(const Recording& rec, const EpuckModel& model, bool commanded = true);

// For each step, the last room the robot was in before the current one (0 until it has left
// its first room); steps outside every room (label 0) keep the current room unchanged.
std::vector<int> previous_rooms(const std::vector<int>& room);

// Writes wheels.npy (commanded, T x 2), wheels_applied.npy (T x 2) and previous_room.npy (T)
// into `dir` (created if missing), next to Recording::save_npy's files.
void save_epuck_npy(const Recording& rec, const EpuckModel& model, const std::filesystem::path& dir);

}  // namespace rcnav::sims::epuck
