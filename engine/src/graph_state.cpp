// The online side of the reservoir graph: GraphState (B rollouts in lockstep) and
// ReservoirGraph::step, which updates each module at its own rate.
#include <fmt/format.h>

#include "graph_detail.hpp"
#include "rcnav/engine/reservoir_graph.hpp"
#include "rcnav/kernels/error.hpp"
#include "stepper.hpp"

namespace rcnav::engine {

struct GraphState::Impl {
  struct Module {
    detail::ModelStepper stepper;
    MatrixXd sample;  // n_i x B: the sources at this base step
    MatrixXd sum;     // n_i x B: Mean sampling's sum of samples since the last update
    MatrixXd u;       // n_i x B: the input of the latest update
    MatrixXd z;       // n_z x B
    Index count = 0;  // samples in sum
    bool updated = false;
  };

  const ReservoirGraph* graph = nullptr;
  Index batch = 1;
  Index steps = 0;
  std::vector<Module> modules;
  std::vector<MatrixXd> outputs;  // per module, n_o x B
};

GraphState::GraphState(const ReservoirGraph& graph, Index batch) : impl_(std::make_unique<Impl>()) {
  if (batch < 1) throw InvalidArgument(fmt::format("batch: {} must be >= 1", batch));
  if (graph.modules() == 0) throw InvalidArgument("graph: no modules (not generated)");
  Impl& s = *impl_;
  s.graph = &graph;
  s.batch = batch;
  s.modules.resize(static_cast<std::size_t>(graph.modules()));
  for (Index m = 0; m < graph.modules(); ++m) {
    const Esn& e = graph.esn(m);
    Impl::Module& mod = s.modules[static_cast<std::size_t>(m)];
    mod.stepper = detail::ModelStepper(e, 0, batch);
    mod.sample = MatrixXd::Zero(e.inputs(), batch);
    mod.sum = MatrixXd::Zero(e.inputs(), batch);
    mod.u = MatrixXd::Zero(e.inputs(), batch);
    mod.z = MatrixXd::Zero(e.layout().features(), batch);
  }
  s.outputs.resize(s.modules.size());
  reset();
}

GraphState::~GraphState() = default;
GraphState::GraphState(GraphState&&) noexcept = default;
GraphState& GraphState::operator=(GraphState&&) noexcept = default;

void GraphState::reset() {
  Impl& s = *impl_;
  s.steps = 0;
  for (std::size_t m = 0; m < s.modules.size(); ++m) {
    Impl::Module& mod = s.modules[m];
    mod.stepper.visit([](auto& st) { st.x.setZero(); });
    mod.sum.setZero();
    mod.count = 0;
    mod.updated = false;
    s.outputs[m] = MatrixXd::Zero(s.graph->output_size(static_cast<Index>(m)), s.batch);
  }
}

Index GraphState::batch() const noexcept { return impl_->batch; }
Index GraphState::steps() const noexcept { return impl_->steps; }
const ReservoirGraph& GraphState::graph() const noexcept { return *impl_->graph; }

const MatrixXd& GraphState::outputs(Index m) const {
  (void)impl_->graph->module(m);
  return impl_->outputs[static_cast<std::size_t>(m)];
}

MatrixXd GraphState::reservoir_state(Index m) const {
  (void)impl_->graph->module(m);
  return impl_->modules[static_cast<std::size_t>(m)].stepper.visit(
      [](const auto& st) -> MatrixXd { return st.x.template cast<double>(); });
}

bool GraphState::updated(Index m) const {
  (void)impl_->graph->module(m);
  return impl_->modules[static_cast<std::size_t>(m)].updated;
}

const std::vector<MatrixXd>& ReservoirGraph::step(GraphState& state,
                                                  const Eigen::Ref<const MatrixXd>& external) const {
  GraphState::Impl& s = *state.impl_;
  if (s.graph != this) throw InvalidArgument("state: made for another graph");
  for (Index m : order_)
    if (!trained(m))
      throw InvalidArgument(fmt::format("module '{}': not trained (online steps need every readout)",
                                        module(m).name));
  if (external.rows() != external_inputs() || external.cols() != s.batch)
    throw InvalidArgument(fmt::format("external: shape {} x {}, need {} x {}", external.rows(),
                                      external.cols(), external_inputs(), s.batch));
  if (!external.allFinite()) throw InvalidArgument("external: contains NaN or Inf");

  const Index t = s.steps;
  for (Index m : order_) {
    const ModuleSpec& spec = spec_.modules[static_cast<std::size_t>(m)];
    GraphState::Impl::Module& mod = s.modules[static_cast<std::size_t>(m)];
    const bool update = t % spec.rate == 0;
    mod.updated = false;
    if (!update && spec.sampling == InputSampling::Last) continue;

    // The sources at base step t (upstream modules earlier in order_ already updated at t).
    Index col = 0;
    for (const Source& src : sources_[static_cast<std::size_t>(m)]) {
      if (src.module < 0)
        mod.sample.middleRows(col, src.count) = external.middleRows(src.first, src.count);
      else
        mod.sample.middleRows(col, src.count) =
            s.outputs[static_cast<std::size_t>(src.module)].middleRows(src.first, src.count);
      col += src.count;
    }
    if (spec.sampling == InputSampling::Mean) {
      mod.sum += mod.sample;
      ++mod.count;
    }
    if (!update) continue;

    // The same reduction as the offline harvest (detail::reduce_to_module_rate).
    const detail::Window w = detail::module_window(t / spec.rate, spec.rate, spec.sampling);
    if (w.first == w.last)
      mod.u = mod.sample;
    else
      mod.u = mod.sum / static_cast<double>(mod.count);
    mod.sum.setZero();
    mod.count = 0;

    const Esn& e = esns_[static_cast<std::size_t>(m)];
    const ReadoutLayout layout = e.layout();
    const Index n_r = e.size(), n_i = e.inputs();
    mod.stepper.visit([&](auto& st) {
      using T = typename std::decay_t<decltype(st.x)>::Scalar;
      st.u = mod.u.template cast<T>();
      st.step();
      if (layout.parts.state) mod.z.topRows(n_r) = st.x.template cast<double>();
    });
    if (layout.parts.input && n_i > 0) mod.z.middleRows(layout.input_offset(), n_i) = mod.u;
    if (layout.parts.bias) mod.z.row(layout.bias_offset()).setOnes();

    MatrixXd& y = s.outputs[static_cast<std::size_t>(m)];
    const std::vector<Readout>& rs = readouts_[static_cast<std::size_t>(m)];
    for (Index b = 0; b < s.batch; ++b) {
      Index offset = 0;
      for (const Readout& r : rs) {
        detail::evaluate_readout(r, mod.z.col(b).data(), y.col(b).data() + offset);
        offset += r.outputs();
      }
    }
    mod.updated = true;
  }
  ++s.steps;
  return s.outputs;
}

}  // namespace rcnav::engine
