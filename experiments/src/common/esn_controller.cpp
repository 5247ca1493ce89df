#include "common/esn_controller.hpp"

#include <fmt/format.h>

#include "rcnav/kernels/error.hpp"

namespace rcnav::experiments {

sims::Action turn_speed_action(const double* y, Index outputs) noexcept {
  sims::Action a;
  a.turn_deg = y[0];
  if (outputs > 1) a.speed = y[1];
  return a;
}

namespace {
const engine::Esn& checked(const engine::Esn& esn, const ControllerCodec& codec) {
  if (!codec.encode) throw InvalidArgument("controller codec: no observation encoder");
  if (esn.inputs() != codec.inputs)
    throw InvalidArgument(fmt::format("network has {} inputs, the controller codec gives {}", esn.inputs(), codec.inputs));
  if (esn.outputs() < 1) throw InvalidArgument("network has no outputs; a controller needs at least 1");
  return esn;
}
sims::Action decode(const ControllerCodec& codec, const double* y, Index outputs) {
  return codec.decode ? codec.decode(y, outputs) : turn_speed_action(y, outputs);
}
}  // namespace

EsnController::EsnController(const engine::Esn& esn, ControllerCodec codec)
    : runner_(checked(esn, codec), 1), codec_(std::move(codec)), u_(codec_.inputs), y_(VectorXd::Zero(esn.outputs())) {}

void EsnController::reset(std::uint64_t) {
  runner_.reset();
  y_.setZero();
}

sims::Action EsnController::act(const sims::Observation& obs) {
  codec_.encode(obs, u_.data());
  y_ = runner_.step(u_).col(0);
  return decode(codec_, y_.data(), y_.size());
}

Eigen::Ref<const VectorXd> EsnController::state() const {
  return runner_.extended_state().col(0).head(runner_.model().size());
}

EsnBatchController::EsnBatchController(const engine::Esn& esn, ControllerCodec codec, Index batch)
    : runner_(checked(esn, codec), batch), codec_(std::move(codec)), U_(codec_.inputs, batch) {}

void EsnBatchController::reset(std::span<const std::uint64_t>) { runner_.reset(); }

void EsnBatchController::act(std::span<const sims::Observation> obs, std::span<sims::Action> actions) {
  if (static_cast<Index>(obs.size()) != runner_.batch() || actions.size() != obs.size())
    throw InvalidArgument(fmt::format("batch controller for {} robots got {} observations", runner_.batch(), obs.size()));
  for (std::size_t r = 0; r < obs.size(); ++r) codec_.encode(obs[r], U_.col(static_cast<Index>(r)).data());
  const MatrixXd& Y = runner_.step(U_);
  for (std::size_t r = 0; r < obs.size(); ++r)
    actions[r] = decode(codec_, Y.col(static_cast<Index>(r)).data(), Y.rows());
}

}  // namespace rcnav::experiments
