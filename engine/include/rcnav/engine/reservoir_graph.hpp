#pragma once
// A reservoir graph: a directed acyclic arrangement of reservoir modules (thesis chapter 5's
// hierarchical RC, HRC, is its first use: a slow localisation reservoir whose WTA room
// predictions drive a fast navigation reservoir).
//
// Each module is an Esn (no output feedback) with its own rate d_t and one or more readouts,
// each readout a group of outputs with its own g (e.g. two WTA groups: current room and
// previous room, each winner taken within its group). A module's input is a concatenation of
// slices: columns of the graph's external input, and other modules' readouts.
//
// Time and rates. Everything is given at the base (original) rate, one row per base step t.
// A module with rate d updates at the base steps t = 0, d, 2d, ... (so ceil(T / d) module
// steps over a T-row series, module step k at base step k d). The value of module M's
// outputs visible at base step t is its output of module step floor(t / d_M): the latest
// update at or before t (a hold; modules update in topological order, so an upstream update
// at t is already visible to a consumer updating at t). A module's sample at base step t is
// its sources at t (external row t, upstream outputs visible at t), and its input at module
// step k is, by ModuleSpec::sampling,
//   Last: the sample at t = k d                                   (= DownsampleMode::Decimate)
//   Mean: the mean of the samples at t = k d - d + 1 ... k d (clipped at t = 0: the first
//         module step sees sample 0 alone)
// Both are causal, so the online step (below) computes exactly what the offline harvest
// computes (tested bit for bit). Targets are brought to the module rate the same way.
//
// Model / state split (as MuJoCo's mjModel / mjData): a ReservoirGraph is the model (specs,
// reservoirs, readouts); once trained it is only read and can be shared by threads. Every
// rollout (or batch of B rollouts in lockstep) owns a GraphState.
//
// Offline use (training, as the thesis's two stages):
//   ReservoirGraph g = ReservoirGraph::generate(spec);
//   g.fit_module("loc", routes_1, room_targets_1);   // stage 1: from the external inputs
//   g.fit_module("nav", routes_2, wheel_targets_2);  // stage 2: loc's inputs to nav are loc's
//                                                    // PREDICTIONS on routes_2, not labels
// Online use (closed loop):
//   GraphState s(g);                                 // or GraphState(g, B) for B rollouts
//   for each simulator step: const auto& y = g.step(s, sensors_and_goal);  // y[m]: n_o x B
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rcnav/engine/esn.hpp"
#include "rcnav/engine/readout.hpp"
#include "rcnav/engine/reservoir_spec.hpp"
#include "rcnav/kernels/types.hpp"

namespace rcnav::engine {

// How a module with rate d > 1 reduces the d base-rate samples of one update to its input.
enum class InputSampling {
  Last,  // the sample at the update step (decimation)
  Mean,  // the mean over the samples since the previous update (a causal boxcar low-pass)
};

// One slice of a module's input.
struct InputSource {
  std::string module;   // empty: the graph's external input; else the source module's name
  std::string readout;  // module source: one readout by name; empty = all its readouts, in order
  Index first = 0;      // external source: columns [first, first + count)
  Index count = 0;

  static InputSource external(Index first, Index count) { return {"", "", first, count}; }
  static InputSource outputs(std::string module, std::string readout = "") {
    return {std::move(module), std::move(readout), 0, 0};
  }
  bool operator==(const InputSource&) const = default;
};

// One readout of a module: `outputs` consecutive outputs post-processed together by g.
struct ReadoutSpec {
  std::string name;
  Index outputs = 1;
  OutputFunction function = OutputFunction::Identity;  // WTA / thresholded WTA within the group
  double threshold = 0.0;                               // theta of (2.22)
  bool operator==(const ReadoutSpec&) const = default;
};

struct ModuleSpec {
  std::string name;
  // The reservoir and its training protocol (warmup, ridge, noise_variance, readout_* parts,
  // precision, seed). The graph converts rates itself, so reservoir.downsample must be 1; there
  // is no output feedback (feedback, readout_output false), and g is set per readout
  // (reservoir.output_function must stay identity).
  ReservoirSpec reservoir;
  int rate = 1;                                  // d_t >= 1 (base steps per module step)
  InputSampling sampling = InputSampling::Last;
  std::vector<InputSource> inputs;               // concatenated in this order
  std::vector<ReadoutSpec> readouts;             // outputs concatenated in this order
  Index expected_inputs = -1;                    // if >= 0: the inputs must add up to this
  bool operator==(const ModuleSpec&) const = default;
};

struct GraphSpec {
  Index external_inputs = 0;                     // columns of the external input
  std::vector<ModuleSpec> modules;               // any order; the graph sorts them

  // Throws InvalidArgument naming the module (and the input or readout) at fault: empty or
  // repeated names, bad rates, reservoir fields, unknown sources, external columns out of
  // range, sizes differing from expected_inputs, and input cycles ("a -> b -> a").
  void validate() const;
};

// Base rate -> module rate: the number of module steps over `rows` base steps, ceil(rows / d).
Index module_steps(Index rows, int rate);
// Module rate -> base rate by hold: row t of the result is y.row(t / rate), `length` rows
// (what a consumer, or the online step, sees at base step t).
MatrixXd hold_upsample(const Eigen::Ref<const MatrixXd>& y, int rate, Index length);

class GraphState;

class ReservoirGraph {
 public:
  ReservoirGraph() = default;

  // Validates the spec and draws every module's Esn::generate(reservoir, inputs, outputs),
  // so a module's weights equal a hand-made Esn with the same spec and sizes.
  static ReservoirGraph generate(GraphSpec spec);

  const GraphSpec& spec() const noexcept { return spec_; }
  Index modules() const noexcept { return static_cast<Index>(spec_.modules.size()); }
  Index external_inputs() const noexcept { return spec_.external_inputs; }
  // Index of a module by name; throws InvalidArgument naming it if there is none.
  Index index(std::string_view module) const;
  const ModuleSpec& module(Index m) const;
  // Modules in update order (topological; among independent modules, spec order).
  const std::vector<Index>& order() const noexcept { return order_; }
  const Esn& esn(Index m) const;
  Index input_size(Index m) const;
  Index output_size(Index m) const;
  // First output of a readout within its module's outputs.
  Index output_offset(Index m, std::string_view readout) const;

  bool trained(Index m) const;
  bool trained() const;  // every module
  // The module's readouts, in ReadoutSpec order (throws if untrained).
  const std::vector<Readout>& readouts(Index m) const;
  // Installs readouts (e.g. loaded from files); shapes and functions must fit the spec.
  void set_readouts(Index m, std::vector<Readout> readouts);

  // --- offline (series at the base rate: external[s] is T_s x external_inputs) ---

  // The module's inputs at its rate (module_steps(T, rate) x input_size), built from the
  // external series and the PREDICTIONS of its trained upstream modules.
  MatrixXd inputs(Index m, const MatrixXd& external) const;
  // The module's states (or z with options.extended) over the series, from x = 0; rows at the
  // module rate. options.inputs_downsampled is ignored (the graph converts rates).
  MatrixXd harvest(Index m, const MatrixXd& external, HarvestOptions options = {}) const;
  // The module's outputs at its rate (module_steps(T, rate) x output_size), each readout
  // post-processed by its g. The module and its upstream modules must be trained. States are
  // streamed: only inputs and outputs of the series are held.
  MatrixXd predict(Index m, const MatrixXd& external) const;
  // Every module's outputs at its own rate (all trained), index m = module m.
  std::vector<MatrixXd> predict(const MatrixXd& external) const;

  // Fits every readout of module m in one streaming pass (Gram sums of z over all sequences,
  // warm-up rows dropped per sequence, state noise of the module's spec, ridge solve), on
  // inputs built by inputs(m, external[s]): upstream modules must be trained first (stage 1),
  // and their predictions, not labels, feed this module (stage 2). targets[s]: T_s x
  // output_size(m) at the base rate, readouts' columns in order; brought to the module rate
  // as the inputs are. Replaces earlier readouts of m. Modules downstream of m keep theirs
  // (refit them if m changed).
  TrainReport fit_module(Index m, std::span<const MatrixXd> external,
                         std::span<const MatrixXd> targets, const TrainOptions& options = {});
  TrainReport fit_module(std::string_view module, std::span<const MatrixXd> external,
                         std::span<const MatrixXd> targets, const TrainOptions& options = {}) {
    return fit_module(index(module), external, targets, options);
  }

  // --- online ---

  // One base step of the rollouts in `state`: external is external_inputs x B (one column per
  // rollout; pass row.transpose() for one rollout). Every module whose rate divides the
  // step counter (steps taken before this one) updates, in order(): all B columns in one
  // reservoir step (one matrix product). Returns every module's latest outputs (n_o x B),
  // index m = module m; valid until the next step. Needs every module trained.
  const std::vector<MatrixXd>& step(GraphState& state, const Eigen::Ref<const MatrixXd>& external) const;

 private:
  void check_series(const MatrixXd& external, std::string_view what) const;
  // Outputs of m and of every module it depends on, computed once each into `outputs`.
  void predict_into(Index m, const MatrixXd& external, std::vector<MatrixXd>& outputs,
                    std::vector<bool>& done) const;
  MatrixXd inputs_from(Index m, const MatrixXd& external, const std::vector<MatrixXd>& outputs) const;

  // A resolved input slice: external columns (module = -1) or outputs of module `module`.
  struct Source {
    Index module = -1;
    Index first = 0, count = 0;
  };
  friend class GraphState;

  GraphSpec spec_;
  std::vector<Index> order_;
  std::vector<std::vector<Source>> sources_;  // per module, in input order
  std::vector<Esn> esns_;
  std::vector<std::vector<Readout>> readouts_;  // empty = untrained
};

// The mutable state of B rollouts of one graph: per module the reservoir states (n_r x B),
// the latest outputs, the running input sums of Mean sampling, and the step counter. The graph
// must outlive the state and keep its readouts while the state is used.
class GraphState {
 public:
  explicit GraphState(const ReservoirGraph& graph, Index batch = 1);
  ~GraphState();
  GraphState(GraphState&&) noexcept;
  GraphState& operator=(GraphState&&) noexcept;

  // Back to before the first step: x = 0, outputs 0, step counter 0, sums cleared.
  void reset();
  Index batch() const noexcept;
  Index steps() const noexcept;  // base steps taken
  const ReservoirGraph& graph() const noexcept;
  // Latest outputs of module m (n_o x B; zeros before its first update).
  const MatrixXd& outputs(Index m) const;
  // Reservoir states of module m (n_r x B), as of its latest update.
  MatrixXd reservoir_state(Index m) const;
  // Whether module m updated during the latest step.
  bool updated(Index m) const;

 private:
  friend class ReservoirGraph;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rcnav::engine
