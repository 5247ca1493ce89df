#pragma once
// ch3.tmaze: the delayed-response T-maze (thesis Sec. 3.3). For each maze (A, B) and robot
// model (3, 7 sensor positions) a reservoir is trained on rule-driver runs and drives the
// robot in closed loop with the sign on the left or the right; the % of runs ending in the
// correct arm gives Tables 3.5 (1 % sensor noise) and 3.6 (5 %), and the end positions give
// Figs 3.14 / 3.15. docs/ch3.md describes choices and criteria.
#include "rcnav/experiments/registry.hpp"

namespace rcnav::experiments::ch3 {

class TmazeExperiment final : public CatalogueExperiment {
 public:
  TmazeExperiment() : CatalogueExperiment("ch3.tmaze") {}
  ExperimentResult run(const RunContext& context) const override;
};

}  // namespace rcnav::experiments::ch3
