#include "recna_settings.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "common/protocol.hpp"
#include "common/sinar_recording.hpp"
#include "rcnav/kernels/error.hpp"

namespace rcnav::experiments::ch3 {

RecnaSettings RecnaSettings::from(const Config& c) {
  RecnaSettings s;
  s.train_world = c.string("world.train");
  s.gen_world = c.string("world.generalisation");

  s.robot = robot_options_from_config(c, sims::sinar::sinar1());

  s.steps_per_behaviour = c.integer_in("data.steps_per_behaviour", 200, 100000000);

  // Table 3.2: every [reservoir] key but `sizes` is a ReservoirSpec field.
  s.spec = reservoir_from_config(c, "reservoir", {"sizes"});
  (void)c.integer_in("reservoir.warmup", 0, s.steps_per_behaviour / 2);  // half a teacher stage at most
  s.spec.feedback = false;
  for (auto n : c.integers("reservoir.sizes")) {
    if (n < 1 || n > 20000) throw InvalidArgument(fmt::format("reservoir.sizes: {} must be in [1, 20000]", n));
    s.sizes.push_back(n);
  }
  if (s.sizes.empty()) throw InvalidArgument("reservoir.sizes: needs at least one size");
  std::sort(s.sizes.begin(), s.sizes.end());
  if (std::adjacent_find(s.sizes.begin(), s.sizes.end()) != s.sizes.end())
    throw InvalidArgument("reservoir.sizes: sizes must be distinct");
  s.spec.size = s.sizes.front();
  s.spec.validate();

  s.schedule.steps = c.integer("test.steps");
  s.schedule.switch_every = c.integer("test.switch_every");
  s.schedule.hold_steps = static_cast<int>(c.integer("test.hold_steps"));
  s.schedule.first_behaviour = static_cast<int>(c.integer("test.first_behaviour"));
  s.schedule.validate();
  if (s.schedule.switch_steps().empty())
    throw InvalidArgument(fmt::format("test.switch_every: {} leaves no switch in {} test steps", s.schedule.switch_every,
                                      s.schedule.steps));

  s.criterion.ts_min_captures = static_cast<int>(c.integer("criterion.ts_min_captures"));
  s.criterion.ee_max_captures = static_cast<int>(c.integer("criterion.ee_max_captures"));
  s.criterion.max_collisions = static_cast<int>(c.integer("criterion.max_collisions"));
  s.criterion.validate();

  s.runs = static_cast<int>(c.integer_in("protocol.runs", 1, 1000));
  s.baseline = c.boolean("protocol.baseline");

  s.figure_size = c.integer("figures.size");
  if (std::find(s.sizes.begin(), s.sizes.end(), s.figure_size) == s.sizes.end())
    throw InvalidArgument(fmt::format("figures.size: {} is not one of reservoir.sizes", s.figure_size));
  s.state_units = static_cast<int>(c.integer_in("figures.state_units", 0, 64));
  s.pca_stride = static_cast<int>(c.integer_in("figures.pca_stride", 1, 1000000));
  s.turning_steps = static_cast<int>(c.integer_in("figures.turning_steps", 0, 100000000));
  return s;
}

std::optional<double> thesis_value(const Config& c, const std::string& key, Index size) {
  if (!c.has("thesis.sizes") || !c.has("thesis." + key)) return std::nullopt;
  const auto sizes = c.integers("thesis.sizes");
  const auto values = c.numbers("thesis." + key);
  for (std::size_t i = 0; i < sizes.size() && i < values.size(); ++i)
    if (sizes[i] == size) return values[i];
  return std::nullopt;
}

}  // namespace rcnav::experiments::ch3
