// ReservoirGraph: generation, readouts, and the offline side (module inputs from upstream
// predictions, streamed predictions, two-stage fitting).
#include "rcnav/engine/reservoir_graph.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "graph_detail.hpp"
#include "rcnav/kernels/error.hpp"

namespace rcnav::engine {
namespace {

Index readout_offset(const ModuleSpec& mod, std::string_view readout) {
  Index offset = 0;
  for (const ReadoutSpec& r : mod.readouts) {
    if (r.name == readout) return offset;
    offset += r.outputs;
  }
  return -1;
}

Index total_outputs(const ModuleSpec& mod) {
  Index n = 0;
  for (const ReadoutSpec& r : mod.readouts) n += r.outputs;
  return n;
}

}  // namespace

ReservoirGraph ReservoirGraph::generate(GraphSpec spec) {
  spec.validate();
  ReservoirGraph g;
  g.spec_ = std::move(spec);
  const auto M = static_cast<std::size_t>(g.modules());
  g.sources_.resize(M);
  std::vector<std::vector<Index>> deps(M);
  for (std::size_t m = 0; m < M; ++m) {
    const ModuleSpec& mod = g.spec_.modules[m];
    for (const InputSource& src : mod.inputs) {
      if (src.module.empty()) {
        g.sources_[m].push_back({-1, src.first, src.count});
        continue;
      }
      const Index from = g.index(src.module);
      const ModuleSpec& up = g.spec_.modules[static_cast<std::size_t>(from)];
      deps[m].push_back(from);
      if (src.readout.empty()) {
        g.sources_[m].push_back({from, 0, total_outputs(up)});
      } else {
        const auto& r = *std::find_if(up.readouts.begin(), up.readouts.end(),
                                      [&](const ReadoutSpec& x) { return x.name == src.readout; });
        g.sources_[m].push_back({from, readout_offset(up, src.readout), r.outputs});
      }
    }
  }
  g.order_ = detail::topological_order(g.spec_, deps);
  for (std::size_t m = 0; m < M; ++m) {
    Index n_i = 0;
    for (const Source& s : g.sources_[m]) n_i += s.count;
    g.esns_.push_back(Esn::generate(g.spec_.modules[m].reservoir, n_i, total_outputs(g.spec_.modules[m])));
  }
  g.readouts_.resize(M);
  return g;
}

Index ReservoirGraph::index(std::string_view module) const {
  for (std::size_t m = 0; m < spec_.modules.size(); ++m)
    if (spec_.modules[m].name == module) return static_cast<Index>(m);
  throw InvalidArgument(fmt::format("module: no module named '{}'", module));
}

const ModuleSpec& ReservoirGraph::module(Index m) const {
  if (m < 0 || m >= modules())
    throw InvalidArgument(fmt::format("module: index {} outside [0, {})", m, modules()));
  return spec_.modules[static_cast<std::size_t>(m)];
}

const Esn& ReservoirGraph::esn(Index m) const {
  (void)module(m);
  return esns_[static_cast<std::size_t>(m)];
}

Index ReservoirGraph::input_size(Index m) const { return esn(m).inputs(); }
Index ReservoirGraph::output_size(Index m) const { return esn(m).outputs(); }

Index ReservoirGraph::output_offset(Index m, std::string_view readout) const {
  const Index offset = readout_offset(module(m), readout);
  if (offset < 0)
    throw InvalidArgument(
        fmt::format("module '{}': no readout named '{}'", module(m).name, readout));
  return offset;
}

bool ReservoirGraph::trained(Index m) const {
  (void)module(m);
  return !readouts_[static_cast<std::size_t>(m)].empty();
}

bool ReservoirGraph::trained() const {
  for (Index m = 0; m < modules(); ++m)
    if (!trained(m)) return false;
  return modules() > 0;
}

const std::vector<Readout>& ReservoirGraph::readouts(Index m) const {
  if (!trained(m))
    throw InvalidArgument(fmt::format("module '{}': not trained", module(m).name));
  return readouts_[static_cast<std::size_t>(m)];
}

void ReservoirGraph::set_readouts(Index m, std::vector<Readout> readouts) {
  const ModuleSpec& mod = module(m);
  const ReadoutLayout layout = esn(m).layout();
  if (readouts.size() != mod.readouts.size())
    throw InvalidArgument(fmt::format("module '{}': {} readouts given, the spec has {}", mod.name,
                                      readouts.size(), mod.readouts.size()));
  for (std::size_t i = 0; i < readouts.size(); ++i) {
    const ReadoutSpec& want = mod.readouts[i];
    const Readout& r = readouts[i];
    if (r.outputs() != want.outputs || r.features() != layout.features() ||
        !(r.layout.parts == layout.parts) || r.layout.n_r != layout.n_r || r.layout.n_i != layout.n_i)
      throw InvalidArgument(fmt::format(
          "module '{}': readout '{}': weights {} x {} (layout of {} features), need {} x {}",
          mod.name, want.name, r.outputs(), r.features(), r.layout.features(), want.outputs,
          layout.features()));
    if (r.function != want.function || r.threshold != want.threshold)
      throw InvalidArgument(fmt::format(
          "module '{}': readout '{}': output function {} (threshold {}), the spec says {} ({})",
          mod.name, want.name, to_string(r.function), r.threshold, to_string(want.function),
          want.threshold));
    if (!r.weights.allFinite())
      throw InvalidArgument(
          fmt::format("module '{}': readout '{}': weights contain NaN or Inf", mod.name, want.name));
  }
  readouts_[static_cast<std::size_t>(m)] = std::move(readouts);
}

// --- offline ---

void ReservoirGraph::check_series(const MatrixXd& external, std::string_view what) const {
  if (external.cols() != external_inputs())
    throw InvalidArgument(fmt::format("{}: {} columns, the graph has {} external inputs", what,
                                      external.cols(), external_inputs()));
  if (!external.allFinite()) throw InvalidArgument(fmt::format("{}: contains NaN or Inf", what));
}

MatrixXd ReservoirGraph::inputs_from(Index m, const MatrixXd& external,
                                     const std::vector<MatrixXd>& outputs) const {
  const ModuleSpec& mod = module(m);
  const auto& sources = sources_[static_cast<std::size_t>(m)];
  MatrixXd U;
  detail::reduce_to_module_rate(
      external.rows(), mod.rate, mod.sampling, input_size(m), U, [&](Index t, VectorXd& sample) {
        Index col = 0;
        for (const Source& s : sources) {
          if (s.module < 0) {
            sample.segment(col, s.count) = external.row(t).segment(s.first, s.count).transpose();
          } else {
            const int up_rate = spec_.modules[static_cast<std::size_t>(s.module)].rate;
            sample.segment(col, s.count) = outputs[static_cast<std::size_t>(s.module)]
                                               .row(t / up_rate)
                                               .segment(s.first, s.count)
                                               .transpose();
          }
          col += s.count;
        }
      });
  return U;
}

void ReservoirGraph::predict_into(Index m, const MatrixXd& external, std::vector<MatrixXd>& outputs,
                                  std::vector<bool>& done) const {
  if (done[static_cast<std::size_t>(m)]) return;
  const std::vector<Readout>& rs = readouts(m);
  for (const Source& s : sources_[static_cast<std::size_t>(m)])
    if (s.module >= 0) predict_into(s.module, external, outputs, done);
  const MatrixXd U = inputs_from(m, external, outputs);
  const Esn& e = esn(m);
  MatrixXd& Y = outputs[static_cast<std::size_t>(m)];
  Y.resize(U.rows(), output_size(m));
  HarvestOptions h;
  h.extended = true;
  h.inputs_downsampled = true;
  VectorXd z(e.layout().features()), y(output_size(m));
  constexpr Index kBlockRows = 2048;
  harvest_blocks(e, std::span<const MatrixXd>(&U, 1), {}, h, kBlockRows,
                 [&](Index, Index first_row, const Eigen::Ref<const MatrixXd>& block) {
                   for (Index r = 0; r < block.rows(); ++r) {
                     z = block.row(r).transpose();
                     Index offset = 0;
                     for (const Readout& ro : rs) {
                       detail::evaluate_readout(ro, z.data(), y.data() + offset);
                       offset += ro.outputs();
                     }
                     Y.row(first_row + r) = y.transpose();
                   }
                 });
  done[static_cast<std::size_t>(m)] = true;
}

MatrixXd ReservoirGraph::inputs(Index m, const MatrixXd& external) const {
  (void)module(m);
  check_series(external, "external");
  std::vector<MatrixXd> outputs(static_cast<std::size_t>(modules()));
  std::vector<bool> done(static_cast<std::size_t>(modules()), false);
  for (const Source& s : sources_[static_cast<std::size_t>(m)]) {
    if (s.module < 0) continue;
    if (!trained(s.module))
      throw InvalidArgument(fmt::format("module '{}': input module '{}' is not trained (fit it first)",
                                        module(m).name, module(s.module).name));
    predict_into(s.module, external, outputs, done);
  }
  return inputs_from(m, external, outputs);
}

MatrixXd ReservoirGraph::harvest(Index m, const MatrixXd& external, HarvestOptions options) const {
  const MatrixXd U = inputs(m, external);
  options.inputs_downsampled = true;
  return engine::harvest(esn(m), U, MatrixXd(), options);
}

MatrixXd ReservoirGraph::predict(Index m, const MatrixXd& external) const {
  (void)module(m);
  check_series(external, "external");
  std::vector<MatrixXd> outputs(static_cast<std::size_t>(modules()));
  std::vector<bool> done(static_cast<std::size_t>(modules()), false);
  predict_into(m, external, outputs, done);
  return std::move(outputs[static_cast<std::size_t>(m)]);
}

std::vector<MatrixXd> ReservoirGraph::predict(const MatrixXd& external) const {
  check_series(external, "external");
  std::vector<MatrixXd> outputs(static_cast<std::size_t>(modules()));
  std::vector<bool> done(static_cast<std::size_t>(modules()), false);
  for (Index m : order_) predict_into(m, external, outputs, done);
  return outputs;
}

TrainReport ReservoirGraph::fit_module(Index m, std::span<const MatrixXd> external,
                                       std::span<const MatrixXd> targets,
                                       const TrainOptions& options) {
  const ModuleSpec& mod = module(m);
  if (external.empty())
    throw InvalidArgument(fmt::format("module '{}': external: no training sequences", mod.name));
  if (targets.size() != external.size())
    throw InvalidArgument(fmt::format("module '{}': targets: {} sequences for {} input sequences",
                                      mod.name, targets.size(), external.size()));
  for (std::size_t s = 0; s < external.size(); ++s) {
    check_series(external[s], fmt::format("module '{}': external[{}]", mod.name, s));
    if (targets[s].rows() != external[s].rows() || targets[s].cols() != output_size(m))
      throw InvalidArgument(fmt::format("module '{}': targets[{}]: shape {} x {}, need {} x {}",
                                        mod.name, s, targets[s].rows(), targets[s].cols(),
                                        external[s].rows(), output_size(m)));
    if (!targets[s].allFinite())
      throw InvalidArgument(fmt::format("module '{}': targets[{}]: contains NaN or Inf", mod.name, s));
  }
  std::vector<MatrixXd> U(external.size()), Y(external.size());
  for (std::size_t s = 0; s < external.size(); ++s) {
    U[s] = inputs(m, external[s]);
    const MatrixXd& T = targets[s];
    detail::reduce_to_module_rate(T.rows(), mod.rate, mod.sampling, T.cols(), Y[s],
                                  [&](Index t, VectorXd& row) { row = T.row(t).transpose(); });
  }
  const Esn& e = esn(m);
  const TrainingSums sums = accumulate_training_sums(e, U, Y, options);
  TrainReport report;
  const Readout all = solve_readout(e, sums, -1.0, options.allow_singular, &report);
  std::vector<Readout> split;
  Index offset = 0;
  for (const ReadoutSpec& r : mod.readouts) {
    Readout part;
    part.weights = all.weights.middleRows(offset, r.outputs);
    part.layout = all.layout;
    part.function = r.function;
    part.threshold = r.threshold;
    split.push_back(std::move(part));
    offset += r.outputs;
  }
  set_readouts(m, std::move(split));
  return report;
}

}  // namespace rcnav::engine
