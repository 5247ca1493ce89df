#pragma once
// Closed-loop training of a readout with output feedback (rcnav's addition to the thesis).
//
// The thesis trains feedback networks by teacher forcing only (2.5): the reservoir sees the
// true previous output, so the readout never sees the states its own errors produce, and a
// free run can drift far from the data (ch4.pose.S4: test NMSE 5-7 against 0.03 one step
// ahead). Closed-loop training adds those states: each pass drives the network over the
// training inputs feeding back its own predictions, adds the resulting extended states with
// the true targets to the training sums, and solves the readout again. The sums keep every
// pass (an aggregate, as in DAgger), so each solve fits the teacher-forced states and all
// closed-loop states seen so far.
//
// It stabilises rather than perfects: where teacher forcing already gives a stable loop it
// can make the free run worse (tests/engine/test_runner.cpp's bouncing task with clean
// inputs, 32 passes: 0.023 -> 0.17), so compare both, as ch4.pose.S4 reports them. A model
// without inputs (a pure generator) can collapse to a fixed point near the data's mean: the
// ch6.path.S4 dream stopped moving after 8 passes (docs/ch6.md).
#include "rcnav/engine/esn.hpp"
#include "rcnav/engine/readout.hpp"

namespace rcnav::engine {

struct ClosedLoopOptions {
  int passes = 32;              // closed-loop passes (ch4.pose.S4 free-run NMSE: 0 -> 5.3, 32 -> 0.09)
  bool allow_singular = false;  // see kernels::RidgeOptions
  // With state_noise, pass p adds the spec's training state noise drawn from sequence stream
  // noise_stream + p (EsnRunner::enable_state_noise), apart from the teacher-forced harvest's
  // streams 0, 1, ... Off by default: in ch4.pose.S4 (noise variance 0.001) the noisy passes
  // gave test NMSE 0.19 +- 0.07 against 0.09 +- 0.03 without (8 reservoirs, 32 passes).
  bool state_noise = false;
  Index noise_stream = 1'000'000;
  // InvalidArgument naming the field unless 1 <= passes <= 10,000 and noise_stream >= 0.
  void validate() const;
};

// esn: trained (its readout drives the first pass) and with output feedback. inputs: T x n_i
// and targets: T x n_o, both at the reservoir rate (already downsampled), row t = input at
// step t and the output desired after it. Each pass starts from the zero state, teacher-forces
// the first spec.warmup rows (a situated start; those rows are not added) and runs free after.
// sums: the teacher-forced sums of the same model (accumulate_training_sums), extended in
// place. Installs the final readout in esn and returns its report. NumericalError if a pass
// diverges to non-finite states.
TrainReport train_closed_loop(Esn& esn, TrainingSums& sums, const Eigen::Ref<const MatrixXd>& inputs,
                              const Eigen::Ref<const MatrixXd>& targets, const ClosedLoopOptions& options = {});

}  // namespace rcnav::engine
