#pragma once
// Parameters of ch3.recna read from its config (experiments/configs/ch3.recna.toml), checked.
#include <optional>
#include <string>
#include <vector>

#include "behaviour_criterion.hpp"
#include "rcnav/engine/reservoir_spec.hpp"
#include "rcnav/experiments/config.hpp"
#include "rcnav/sims/sinar/robot.hpp"

namespace rcnav::experiments::ch3 {

struct RecnaSettings {
  std::string train_world, gen_world;  // gen_world empty = no generalisation test
  sims::sinar::RobotOptions robot;
  std::int64_t steps_per_behaviour = 22500;
  engine::ReservoirSpec spec;          // size and seed set per run
  std::vector<Index> sizes;
  SwitchSchedule schedule;
  BehaviourCriterion criterion;
  int runs = 5;
  bool baseline = true;
  Index figure_size = 600;
  int state_units = 6, pca_stride = 10, turning_steps = 3000;

  // Throws InvalidArgument naming the key for a bad value.
  static RecnaSettings from(const Config& c);
};

// The thesis's value for reservoir size n from parallel arrays [thesis] sizes / `key`.
std::optional<double> thesis_value(const Config& c, const std::string& key, Index size);

}  // namespace rcnav::experiments::ch3
