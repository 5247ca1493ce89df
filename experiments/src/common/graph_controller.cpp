#include "common/graph_controller.hpp"

#include <fmt/format.h>

#include "rcnav/kernels/error.hpp"

namespace rcnav::experiments {
namespace {
const engine::ReservoirGraph& checked(const engine::ReservoirGraph& graph, const GraphCodec& codec) {
  if (!codec.encode || !codec.decode) throw InvalidArgument("graph codec: no observation encoder or output decoder");
  if (graph.external_inputs() != codec.inputs)
    throw InvalidArgument(fmt::format("graph has {} external inputs, the graph codec gives {}", graph.external_inputs(),
                                      codec.inputs));
  if (!graph.trained()) throw InvalidArgument("graph controller: every module of the graph must be trained");
  return graph;
}
}  // namespace

GraphBatchController::GraphBatchController(const engine::ReservoirGraph& graph, GraphCodec codec, Index batch)
    : graph_(&checked(graph, codec)),
      codec_(std::move(codec)),
      module_(graph.index(codec_.module)),
      state_(graph, batch),
      U_(codec_.inputs, batch) {}

void GraphBatchController::reset(std::span<const std::uint64_t>) { state_.reset(); }

void GraphBatchController::act(std::span<const sims::Observation> obs, std::span<sims::Action> actions) {
  if (static_cast<Index>(obs.size()) != state_.batch() || actions.size() != obs.size())
    throw InvalidArgument(fmt::format("graph controller for {} robots got {} observations", state_.batch(), obs.size()));
  for (std::size_t r = 0; r < obs.size(); ++r) codec_.encode(obs[r], U_.col(static_cast<Index>(r)).data());
  const MatrixXd& Y = graph_->step(state_, U_)[static_cast<std::size_t>(module_)];
  for (std::size_t r = 0; r < obs.size(); ++r)
    actions[r] = codec_.decode(Y.col(static_cast<Index>(r)).data(), Y.rows());
}

}  // namespace rcnav::experiments
