#pragma once
// How a SINAR observation becomes the input vector of a chapter 3 network: the distance
// readings, then the colour codes (when used), then the behaviour-selection bit (RECNA only).
// This is the column order of the training inputs and of the closed-loop inputs alike.
#include "rcnav/kernels/types.hpp"
#include "rcnav/sims/controller.hpp"

namespace rcnav::experiments::ch3 {

struct InputLayout {
  int sensors = 17;        // sensor positions
  bool colour = true;      // one colour code per position
  bool behaviour = false;  // the RECNA selector (0 = EE, 1 = TS)
  Index size() const noexcept { return sensors * (colour ? 2 : 1) + (behaviour ? 1 : 0); }
};

// Writes the inputs of `obs` into u (size() values).
void fill_inputs(const InputLayout& layout, const sims::Observation& obs, double* u);

}  // namespace rcnav::experiments::ch3
