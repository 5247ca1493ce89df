#pragma once
// ch3.recna: RECNA (thesis Sec. 3.2): one reservoir trained on the EE and TS teachers of S1,
// with a behaviour-selection input, then driving the robot in closed loop with a behaviour
// switch every 5,000 steps. Table 3.3 per reservoir size, the memoryless baseline, the S2
// generalisation test, and Figs 3.4-3.9. docs/ch3.md describes choices and criteria.
#include "rcnav/experiments/registry.hpp"

namespace rcnav::experiments::ch3 {

class RecnaExperiment final : public CatalogueExperiment {
 public:
  RecnaExperiment() : CatalogueExperiment("ch3.recna") {}
  ExperimentResult run(const RunContext& context) const override;
};

}  // namespace rcnav::experiments::ch3
