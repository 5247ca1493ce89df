#pragma once
// A trained reservoir graph (engine::ReservoirGraph, e.g. chapter 5's HRC) as a closed-loop
// controller of R robots in lockstep: each control step encodes every robot's observation as
// one column of the graph's external input, takes one GraphState step (every module due at
// this step updates all R columns in one reservoir step) and decodes the outputs of one module
// into each robot's action. Between a module's updates its outputs are held, so a module at
// rate d repeats its command for d steps.
#include <cstdint>
#include <functional>
#include <span>
#include <string>

#include "rcnav/engine/reservoir_graph.hpp"
#include "rcnav/sims/controller.hpp"

namespace rcnav::experiments {

struct GraphCodec {
  Index inputs = 0;  // = graph.external_inputs()
  std::function<void(const sims::Observation& obs, double* u)> encode;
  std::string module;  // whose outputs drive the robot
  std::function<sims::Action(const double* y, Index outputs)> decode;
};

class GraphBatchController final : public sims::BatchController {
 public:
  // The graph must be trained and outlive the controller. Throws InvalidArgument when the
  // codec's input count differs from the graph's, or the module is unknown.
  GraphBatchController(const engine::ReservoirGraph& graph, GraphCodec codec, Index batch);
  void reset(std::span<const std::uint64_t> seeds) override;  // every module back to x = 0
  void act(std::span<const sims::Observation> obs, std::span<sims::Action> actions) override;
  const engine::GraphState& state() const noexcept { return state_; }

 private:
  const engine::ReservoirGraph* graph_;
  GraphCodec codec_;
  Index module_;
  engine::GraphState state_;
  MatrixXd U_;
};

}  // namespace rcnav::experiments
