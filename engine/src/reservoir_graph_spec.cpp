// GraphSpec validation (names, rates, reservoirs, sources, sizes, cycles), the topological
// update order and the rate conversions of the reservoir graph.
#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "graph_detail.hpp"
#include "rcnav/engine/reservoir_graph.hpp"
#include "rcnav/kernels/error.hpp"

namespace rcnav::engine {
namespace {

Index find_module(const GraphSpec& spec, std::string_view name) {
  for (std::size_t m = 0; m < spec.modules.size(); ++m)
    if (spec.modules[m].name == name) return static_cast<Index>(m);
  return -1;
}

void check_reservoir(const ModuleSpec& mod) {
  const ReservoirSpec& r = mod.reservoir;
  try {
    r.validate();
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(fmt::format("module '{}': reservoir.{}", mod.name, e.what()));
  }
  if (r.downsample != 1)
    throw InvalidArgument(fmt::format(
        "module '{}': reservoir.downsample: {} must be 1 (the graph converts rates: set the "
        "module's rate)", mod.name, r.downsample));
  if (r.feedback)
    throw InvalidArgument(fmt::format(
        "module '{}': reservoir.feedback: true is not supported in a graph", mod.name));
  if (r.readout_output)
    throw InvalidArgument(fmt::format(
        "module '{}': reservoir.readout_output: true is not supported in a graph", mod.name));
  if (r.output_function != OutputFunction::Identity)
    throw InvalidArgument(fmt::format(
        "module '{}': reservoir.output_function: {} must be identity (set g per readout)",
        mod.name, to_string(r.output_function)));
}

void check_readouts(const ModuleSpec& mod) {
  if (mod.readouts.empty())
    throw InvalidArgument(fmt::format("module '{}': readouts: none given", mod.name));
  std::set<std::string> names;
  for (std::size_t i = 0; i < mod.readouts.size(); ++i) {
    const ReadoutSpec& r = mod.readouts[i];
    if (r.name.empty())
      throw InvalidArgument(fmt::format("module '{}': readouts[{}]: name is empty", mod.name, i));
    if (!names.insert(r.name).second)
      throw InvalidArgument(
          fmt::format("module '{}': readout '{}': name used twice", mod.name, r.name));
    if (r.outputs < 1)
      throw InvalidArgument(fmt::format("module '{}': readout '{}': outputs {} must be >= 1",
                                        mod.name, r.name, r.outputs));
    if (!std::isfinite(r.threshold))
      throw InvalidArgument(fmt::format("module '{}': readout '{}': threshold {} must be finite",
                                        mod.name, r.name, r.threshold));
  }
}

Index readout_outputs(const ModuleSpec& mod, const std::string& readout) {
  Index n = 0;
  for (const ReadoutSpec& r : mod.readouts)
    if (readout.empty() || r.name == readout) n += r.outputs;
  return n;
}

// Width of one source; throws naming the module and input.
Index source_width(const GraphSpec& spec, const ModuleSpec& mod, std::size_t i) {
  const InputSource& src = mod.inputs[i];
  if (src.module.empty()) {
    if (!src.readout.empty())
      throw InvalidArgument(fmt::format(
          "module '{}': inputs[{}]: readout '{}' given without a source module", mod.name, i,
          src.readout));
    if (src.count < 1 || src.first < 0 || src.first + src.count > spec.external_inputs)
      throw InvalidArgument(fmt::format(
          "module '{}': inputs[{}]: external columns [{}, {}) outside the {} external inputs",
          mod.name, i, src.first, src.first + src.count, spec.external_inputs));
    return src.count;
  }
  const Index m = find_module(spec, src.module);
  if (m < 0)
    throw InvalidArgument(
        fmt::format("module '{}': inputs[{}]: unknown module '{}'", mod.name, i, src.module));
  if (src.first != 0 || src.count != 0)
    throw InvalidArgument(fmt::format(
        "module '{}': inputs[{}]: first/count select external columns only (source module '{}')",
        mod.name, i, src.module));
  const ModuleSpec& from = spec.modules[static_cast<std::size_t>(m)];
  const Index n = readout_outputs(from, src.readout);
  if (n == 0)
    throw InvalidArgument(fmt::format("module '{}': inputs[{}]: module '{}' has no readout '{}'",
                                      mod.name, i, src.module, src.readout));
  return n;
}

}  // namespace

void GraphSpec::validate() const {
  if (external_inputs < 0)
    throw InvalidArgument(fmt::format("external_inputs: {} must be >= 0", external_inputs));
  if (modules.empty()) throw InvalidArgument("modules: none given");
  std::set<std::string> names;
  for (std::size_t m = 0; m < modules.size(); ++m) {
    if (modules[m].name.empty())
      throw InvalidArgument(fmt::format("modules[{}]: name is empty", m));
    if (!names.insert(modules[m].name).second)
      throw InvalidArgument(fmt::format("module '{}': name used twice", modules[m].name));
  }
  std::vector<std::vector<Index>> deps(modules.size());
  for (std::size_t m = 0; m < modules.size(); ++m) {
    const ModuleSpec& mod = modules[m];
    if (mod.rate < 1)
      throw InvalidArgument(fmt::format("module '{}': rate: {} must be >= 1", mod.name, mod.rate));
    check_reservoir(mod);
    check_readouts(mod);
    if (mod.inputs.empty())
      throw InvalidArgument(fmt::format("module '{}': inputs: none given", mod.name));
    Index width = 0;
    for (std::size_t i = 0; i < mod.inputs.size(); ++i) {
      width += source_width(*this, mod, i);
      if (!mod.inputs[i].module.empty()) deps[m].push_back(find_module(*this, mod.inputs[i].module));
    }
    if (mod.expected_inputs >= 0 && width != mod.expected_inputs)
      throw InvalidArgument(fmt::format("module '{}': inputs add up to {} columns, expected_inputs = {}",
                                        mod.name, width, mod.expected_inputs));
  }
  (void)detail::topological_order(*this, deps);
}

namespace detail {

std::vector<Index> topological_order(const GraphSpec& spec,
                                     const std::vector<std::vector<Index>>& deps) {
  const auto M = static_cast<Index>(deps.size());
  std::vector<bool> placed(static_cast<std::size_t>(M), false);
  std::vector<Index> order;
  // Repeatedly the first module (in spec order) whose sources are all placed: a stable order.
  while (static_cast<Index>(order.size()) < M) {
    Index next = -1;
    for (Index m = 0; m < M && next < 0; ++m) {
      if (placed[static_cast<std::size_t>(m)]) continue;
      const auto& d = deps[static_cast<std::size_t>(m)];
      if (std::all_of(d.begin(), d.end(), [&](Index s) { return placed[static_cast<std::size_t>(s)]; }))
        next = m;
    }
    if (next >= 0) {
      placed[static_cast<std::size_t>(next)] = true;
      order.push_back(next);
      continue;
    }
    // Every unplaced module waits on another: follow first unplaced sources until one repeats.
    Index m = 0;
    while (placed[static_cast<std::size_t>(m)]) ++m;
    std::vector<Index> path;
    std::vector<Index> seen(static_cast<std::size_t>(M), -1);
    while (seen[static_cast<std::size_t>(m)] < 0) {
      seen[static_cast<std::size_t>(m)] = static_cast<Index>(path.size());
      path.push_back(m);
      for (Index s : deps[static_cast<std::size_t>(m)])
        if (!placed[static_cast<std::size_t>(s)]) {
          m = s;
          break;
        }
    }
    // path[seen[m]...] is the cycle; print it in data-flow order (source -> consumer).
    std::vector<Index> cycle(path.begin() + seen[static_cast<std::size_t>(m)], path.end());
    std::reverse(cycle.begin(), cycle.end());
    std::rotate(cycle.begin(), std::min_element(cycle.begin(), cycle.end()), cycle.end());
    std::string text;
    for (Index c : cycle) text += spec.modules[static_cast<std::size_t>(c)].name + " -> ";
    text += spec.modules[static_cast<std::size_t>(cycle.front())].name;
    throw InvalidArgument(fmt::format("module '{}': input cycle {}",
                                      spec.modules[static_cast<std::size_t>(cycle.front())].name, text));
  }
  return order;
}

}  // namespace detail

Index module_steps(Index rows, int rate) {
  if (rate < 1) throw InvalidArgument(fmt::format("rate: {} must be >= 1", rate));
  if (rows < 0) throw InvalidArgument(fmt::format("rows: {} must be >= 0", rows));
  return (rows + rate - 1) / rate;
}

MatrixXd hold_upsample(const Eigen::Ref<const MatrixXd>& y, int rate, Index length) {
  if (rate < 1) throw InvalidArgument(fmt::format("rate: {} must be >= 1", rate));
  if (length < 0 || module_steps(length, rate) > y.rows())
    throw InvalidArgument(fmt::format("length: {} base rows need {} module rows, y has {}",
                                      length, module_steps(std::max<Index>(0, length), rate), y.rows()));
  MatrixXd out(length, y.cols());
  for (Index t = 0; t < length; ++t) out.row(t) = y.row(t / rate);
  return out;
}

}  // namespace rcnav::engine
