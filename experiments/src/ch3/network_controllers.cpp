#include "network_controllers.hpp"

#include <fmt/format.h>

#include "rcnav/kernels/error.hpp"

namespace rcnav::experiments::ch3 {

ControllerCodec sinar_codec(const InputLayout& layout) {
  ControllerCodec codec;
  codec.inputs = layout.size();
  codec.encode = [layout](const sims::Observation& obs, double* u) { fill_inputs(layout, obs, u); };
  return codec;
}

EsnController sinar_esn_controller(const engine::Esn& esn, const InputLayout& layout) {
  if (esn.outputs() < 1 || esn.outputs() > 2)
    throw InvalidArgument(fmt::format("network has {} outputs; a robot controller needs 1 (turn) or 2 (turn, speed)",
                                      esn.outputs()));
  return EsnController(esn, sinar_codec(layout));
}

LinearController::LinearController(MatrixXd weights, InputLayout layout)
    : W_(std::move(weights)), layout_(layout), z_(layout.size() + 1), y_(W_.rows()) {
  if (W_.cols() != layout.size() + 1 || W_.rows() < 1 || W_.rows() > 2)
    throw InvalidArgument(fmt::format("linear controller weights are {} x {}, expected 1 or 2 x {}", W_.rows(),
                                      W_.cols(), layout.size() + 1));
  z_(layout.size()) = 1.0;
}

sims::Action LinearController::act(const sims::Observation& obs) {
  fill_inputs(layout_, obs, z_.data());
  y_.noalias() = W_ * z_;
  return turn_speed_action(y_.data(), y_.size());
}

}  // namespace rcnav::experiments::ch3
