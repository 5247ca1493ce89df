#include "network_controllers.hpp"

#include <fmt/format.h>

#include "rcnav/kernels/error.hpp"

namespace rcnav::experiments::ch3 {

sims::Action action_from_outputs(const double* y, Index outputs) noexcept {
  sims::Action a;
  a.turn_deg = y[0];
  if (outputs > 1) a.speed = y[1];
  return a;
}

namespace {
void check_inputs(const engine::Esn& esn, const InputLayout& layout) {
  if (esn.inputs() != layout.size())
    throw InvalidArgument(fmt::format("network has {} inputs, the sensor layout gives {}", esn.inputs(), layout.size()));
  if (esn.outputs() < 1 || esn.outputs() > 2)
    throw InvalidArgument(fmt::format("network has {} outputs; a robot controller needs 1 (turn) or 2 (turn, speed)",
                                      esn.outputs()));
}
}  // namespace

EsnController::EsnController(const engine::Esn& esn, InputLayout layout)
    : runner_((check_inputs(esn, layout), esn), 1), layout_(layout), u_(layout.size()), y_(VectorXd::Zero(esn.outputs())) {}

void EsnController::reset(std::uint64_t) {
  runner_.reset();
  y_.setZero();
}

sims::Action EsnController::act(const sims::Observation& obs) {
  fill_inputs(layout_, obs, u_.data());
  y_ = runner_.step(u_).col(0);
  return action_from_outputs(y_.data(), y_.size());
}

Eigen::Ref<const VectorXd> EsnController::state() const {
  return runner_.extended_state().col(0).head(runner_.model().size());
}

EsnBatchController::EsnBatchController(const engine::Esn& esn, InputLayout layout, Index batch)
    : runner_((check_inputs(esn, layout), esn), batch), layout_(layout), U_(layout.size(), batch) {}

void EsnBatchController::reset(std::span<const std::uint64_t>) { runner_.reset(); }

void EsnBatchController::act(std::span<const sims::Observation> obs, std::span<sims::Action> actions) {
  if (static_cast<Index>(obs.size()) != runner_.batch() || actions.size() != obs.size())
    throw InvalidArgument(fmt::format("batch controller for {} robots got {} observations", runner_.batch(), obs.size()));
  for (std::size_t r = 0; r < obs.size(); ++r) fill_inputs(layout_, obs[r], U_.col(static_cast<Index>(r)).data());
  const MatrixXd& Y = runner_.step(U_);
  for (std::size_t r = 0; r < obs.size(); ++r)
    actions[r] = action_from_outputs(Y.col(static_cast<Index>(r)).data(), Y.rows());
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
  return action_from_outputs(y_.data(), y_.size());
}

}  // namespace rcnav::experiments::ch3
