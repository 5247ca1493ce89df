#pragma once
// A trained ESN as a closed-loop robot controller: the adapter between the engine (which
// knows reservoirs) and the simulators (which know observations and actions). Used by the
// chapter 3 navigators and by every later chapter that drives a robot with a network.
//
// The network model is const and may be shared by many controllers (threads, robots); each
// controller owns its reservoir state (an engine::EsnRunner).
#include <cstdint>
#include <functional>
#include <span>

#include "rcnav/engine/esn.hpp"
#include "rcnav/sims/controller.hpp"

namespace rcnav::experiments {

// How an observation becomes the network's input vector u, and the outputs y a motor command.
struct ControllerCodec {
  Index inputs = 0;  // length of u
  std::function<void(const sims::Observation& obs, double* u)> encode;
  // Outputs -> action; the default (empty) is turn_speed_action.
  std::function<sims::Action(const double* y, Index outputs)> decode;
};

// Output 0 = direction adjustment (degrees), output 1 = speed (d.u. per step) when present.
sims::Action turn_speed_action(const double* y, Index outputs) noexcept;

// One robot. Throws InvalidArgument when the network's input count differs from the codec's.
class EsnController final : public sims::Controller {
 public:
  EsnController(const engine::Esn& esn, ControllerCodec codec);
  void reset(std::uint64_t seed) override;  // reservoir back to x = 0
  sims::Action act(const sims::Observation& obs) override;
  // Reservoir state after the last step (n_r values).
  Eigen::Ref<const VectorXd> state() const;
  double last_output(Index i) const { return y_(i); }

 private:
  engine::EsnRunner runner_;
  ControllerCodec codec_;
  VectorXd u_, y_;
};

// R robots in lockstep: one batched reservoir step (a GEMM/SpMM) per control step.
class EsnBatchController final : public sims::BatchController {
 public:
  EsnBatchController(const engine::Esn& esn, ControllerCodec codec, Index batch);
  void reset(std::span<const std::uint64_t> seeds) override;
  void act(std::span<const sims::Observation> obs, std::span<sims::Action> actions) override;

 private:
  engine::EsnRunner runner_;
  ControllerCodec codec_;
  MatrixXd U_;
};

}  // namespace rcnav::experiments
