#include "rcnav/sims/controller.hpp"

#include <fmt/format.h>

#include "rcnav/kernels/error.hpp"

namespace rcnav::sims {

ControllerBatch::ControllerBatch(std::vector<std::unique_ptr<Controller>> controllers) : controllers_(std::move(controllers)) {
  for (const auto& c : controllers_)
    if (!c) throw InvalidArgument("ControllerBatch: a controller is null");
}

ControllerBatch::ControllerBatch(std::size_t batch, const std::function<std::unique_ptr<Controller>()>& make) {
  for (std::size_t r = 0; r < batch; ++r) {
    controllers_.push_back(make());
    if (!controllers_.back()) throw InvalidArgument("ControllerBatch: the factory returned a null controller");
  }
}

void ControllerBatch::reset(std::span<const std::uint64_t> seeds) {
  if (seeds.size() != controllers_.size())
    throw InvalidArgument(fmt::format("ControllerBatch: {} seeds for {} controllers", seeds.size(), controllers_.size()));
  for (std::size_t r = 0; r < seeds.size(); ++r) controllers_[r]->reset(seeds[r]);
}

void ControllerBatch::act(std::span<const Observation> obs, std::span<Action> actions) {
  if (obs.size() != controllers_.size() || actions.size() != controllers_.size())
    throw InvalidArgument(fmt::format("ControllerBatch: {} observations / {} actions for {} controllers", obs.size(),
                                      actions.size(), controllers_.size()));
  for (std::size_t r = 0; r < obs.size(); ++r) actions[r] = controllers_[r]->act(obs[r]);
}

}  // namespace rcnav::sims
