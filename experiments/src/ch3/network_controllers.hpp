#pragma once
// Chapter 3's closed-loop networks on a SINAR robot: the ESN through the common adapter
// (common/esn_controller.hpp) with the chapter's sensor layout, and the memoryless baseline
// (a linear readout of the raw inputs, no reservoir).
//
// Outputs map to the motor command: output 0 = direction adjustment (degrees), output 1 =
// speed (d.u. per step) when the network has it. The robot applies its own limits.
#include "common/esn_controller.hpp"
#include "sensor_inputs.hpp"
#include "rcnav/engine/esn.hpp"
#include "rcnav/sims/controller.hpp"

namespace rcnav::experiments::ch3 {

// The codec of a chapter 3 network: inputs by `layout` (fill_inputs), outputs turn and speed.
ControllerCodec sinar_codec(const InputLayout& layout);

// An ESN driving one SINAR robot; throws InvalidArgument unless the network has layout.size()
// inputs and 1 (turn) or 2 (turn, speed) outputs.
EsnController sinar_esn_controller(const engine::Esn& esn, const InputLayout& layout);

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
