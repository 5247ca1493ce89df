#pragma once
// Training matrices from SINAR recordings (rows = time steps), in the column order of
// sensor_inputs.hpp, and small statistics of runs.
#include <vector>

#include "sensor_inputs.hpp"
#include "rcnav/kernels/types.hpp"
#include "rcnav/sims/recording.hpp"
#include "common/protocol.hpp"  // Statistic, make_statistic

namespace rcnav::experiments::ch3 {

// T x layout.size(): distance, colour, behaviour columns of the recording.
MatrixXd recording_inputs(const sims::Recording& rec, const InputLayout& layout);
// T x outputs: the commanded turn (degrees) and, for outputs == 2, speed (d.u. per step).
MatrixXd recording_targets(const sims::Recording& rec, Index outputs);


// Mean absolute difference of consecutive values: how jittery a control signal is.
double mean_abs_step(const std::vector<double>& signal);

}  // namespace rcnav::experiments::ch3
