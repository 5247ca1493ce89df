#pragma once
// Controllers that let a trained network drive a SINAR robot in closed loop (chapter 3):
// the ESN (one robot, or R robots with one batched reservoir step), and the memoryless
// baseline (a linear readout of the raw inputs, no reservoir).
//
// Outputs map to the motor command: output 0 = direction adjustment (degrees), output 1 =
// speed (d.u. per step) when the network has it. The robot applies its own limits.
#include <span>

#include "sensor_inputs.hpp"
#include "rcnav/engine/esn.hpp"
#include "rcnav/sims/controller.hpp"

namespace rcnav::experiments::ch3 {

// Command from network outputs y (1 or 2 values).
sims::Action action_from_outputs(const double* y, Index outputs) noexcept;

class EsnController final : public sims::Controller {
 public:
  EsnController(const engine::Esn& esn, InputLayout layout);
  void reset(std::uint64_t seed) override;  // reservoir back to x = 0
  sims::Action act(const sims::Observation& obs) override;
  // Reservoir state after the last step (n_r values).
  Eigen::Ref<const VectorXd> state() const;
  double last_output(Index i) const { return y_(i); }

 private:
  engine::EsnRunner runner_;
  InputLayout layout_;
  VectorXd u_, y_;
};

class EsnBatchController final : public sims::BatchController {
 public:
  EsnBatchController(const engine::Esn& esn, InputLayout layout, Index batch);
  void reset(std::span<const std::uint64_t> seeds) override;
  void act(std::span<const sims::Observation> obs, std::span<sims::Action> actions) override;

 private:
  engine::EsnRunner runner_;
  InputLayout layout_;
  MatrixXd U_;
};

// y = W [u; 1] with W n_o x (n_i + 1): the memoryless baseline.
class LinearController final : public sims::Controller {
 public:
  LinearController(MatrixXd weights, InputLayout layout);
  sims::Action act(const sims::Observation& obs) override;

 private:
  MatrixXd W_;
  InputLayout layout_;
  VectorXd z_, y_;
};

}  // namespace rcnav::experiments::ch3
