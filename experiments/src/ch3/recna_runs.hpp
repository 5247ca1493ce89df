#pragma once
// The runs of the RECNA experiment: teacher data in the training world, and closed-loop tests
// with behaviour switches, for any controller (ESN, memoryless baseline).
#include <cstdint>
#include <memory>

#include "behaviour_criterion.hpp"
#include "rcnav/sims/controller.hpp"
#include "rcnav/sims/recording.hpp"
#include "rcnav/sims/script.hpp"
#include "rcnav/sims/sinar/robot.hpp"
#include "rcnav/sims/world.hpp"

namespace rcnav::experiments::ch3 {

// Selector changes and holds of a test run (the selector is set at step 0 too).
sims::Script switch_script(const SwitchSchedule& schedule);

// One teacher stage: the EE (behaviour 0) or TS (1) teacher drives for `steps` steps from the
// map's start, the selector input fixed at `behaviour`.
sims::Recording teacher_stage(std::shared_ptr<const sims::WorldGeometry> world, const sims::sinar::RobotOptions& robot,
                              int behaviour, std::int64_t steps, std::uint64_t seed);

// The teachers as a switching controller, for reference: the EE or TS teacher acts as the
// selector input says, under the same schedule as a network test (same seed = same world).
sims::Recording teacher_drive(std::shared_ptr<const sims::WorldGeometry> world, const sims::sinar::RobotOptions& robot,
                              const SwitchSchedule& schedule, std::uint64_t seed);

// A closed-loop test: `controller` (already reset) drives from the map's start.
sims::Recording test_drive(std::shared_ptr<const sims::WorldGeometry> world, const sims::sinar::RobotOptions& robot,
                           sims::Controller& controller, const SwitchSchedule& schedule, std::uint64_t seed);

}  // namespace rcnav::experiments::ch3
