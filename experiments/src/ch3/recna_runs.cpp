#include "recna_runs.hpp"

#include "rcnav/sims/rollout.hpp"
#include "rcnav/sims/sinar/reactive.hpp"

namespace rcnav::experiments::ch3 {

sims::Script switch_script(const SwitchSchedule& schedule) {
  sims::Script s;
  s.set_behaviour(0, schedule.first_behaviour);
  for (std::int64_t t : schedule.switch_steps()) {
    s.set_behaviour(t, schedule.behaviour_at(t));
    s.hold(t, schedule.hold_steps);
  }
  return s;
}

sims::Recording teacher_stage(std::shared_ptr<const sims::WorldGeometry> world, const sims::sinar::RobotOptions& robot,
                              int behaviour, std::int64_t steps, std::uint64_t seed) {
  sims::sinar::SinarSim sim(std::move(world), robot, derive_seed(seed, {1}));
  sims::sinar::ReactiveController teacher(sim.sensors(),
                                          behaviour == 1 ? sims::sinar::ts_teacher() : sims::sinar::ee_teacher());
  teacher.reset(derive_seed(seed, {2}));
  sims::Script script;
  script.set_behaviour(0, behaviour);
  sims::RolloutOptions o;
  o.steps = steps;
  return sims::run_rollout(sim, teacher, o, script);
}

sims::Recording teacher_drive(std::shared_ptr<const sims::WorldGeometry> world, const sims::sinar::RobotOptions& robot,
                              const SwitchSchedule& schedule, std::uint64_t seed) {
  sims::sinar::SinarSim sim(std::move(world), robot, seed);
  sims::sinar::ReactiveController ee(sim.sensors(), sims::sinar::ee_teacher());
  sims::sinar::ReactiveController ts(sim.sensors(), sims::sinar::ts_teacher());
  ee.reset(derive_seed(seed, {2}));
  ts.reset(derive_seed(seed, {3}));
  // Both teachers see every observation (their filters stay warm); the selector picks whose
  // action is taken.
  sims::FunctionController both([&](const sims::Observation& obs) {
    const sims::Action a_ee = ee.act(obs), a_ts = ts.act(obs);
    return obs.behaviour > 0.5 ? a_ts : a_ee;
  });
  sims::RolloutOptions o;
  o.steps = schedule.steps;
  return sims::run_rollout(sim, both, o, switch_script(schedule));
}

sims::Recording test_drive(std::shared_ptr<const sims::WorldGeometry> world, const sims::sinar::RobotOptions& robot,
                           sims::Controller& controller, const SwitchSchedule& schedule, std::uint64_t seed) {
  sims::sinar::SinarSim sim(std::move(world), robot, seed);
  sims::RolloutOptions o;
  o.steps = schedule.steps;
  return sims::run_rollout(sim, controller, o, switch_script(schedule));
}

}  // namespace rcnav::experiments::ch3
