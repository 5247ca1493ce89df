#pragma once
// Generative Reservoir Computing (GRC, thesis chapter 6, Figs 6.2, 6.3 and 6.9): a thin layer
// over Esn in which the fed-back outputs are "generative nodes" (sensors, pose, colour ...).
//
// A generative node is an output of an Esn with output feedback. After step t the value fed
// back to the reservoir at step t+1 is, per node and per step, either
//   forced: the environment's value (teacher forcing; the node acts as an input), or
//   free:   the network's own prediction y_t (the node self-predicts, "free run").
// All forced = training (Fig. 6.3(a)); any subset forced = mixed mode (Fig. 6.3(b): pose
// forced and sensors free = inverse model / map generation); none forced = full free run,
// "dreaming" (Fig. 6.3(c)). A run can start from the state reached at the end of a driven
// run (a "situated" start, Fig. 6.9).
//
// Time alignment is the Esn's (esn.hpp): for step t
//   x_t = f(W x_{t-1} + Win u_t + Wfb v_{t-1} + b),   y_t = g(Wout (x_t, u_t, v_{t-1}, 1))
// where v_{t-1} is what was fed back after step t-1 (v_{-1} = start feedback, default 0).
// A teacher / forced-value sequence F has row t = the value written into the nodes after step
// t. So with F = S (the node signals) every node predicts the signal's row t from rows < t
// (one-step-ahead prediction; with no external inputs this is the path generator of 6.4);
// with F row t = S row t+1 the signal of step t enters the reservoir at step t, as an input
// would (the fault-tolerant estimator of 6.5 uses this for its sensor nodes).
//
// Every sequence here is at the reservoir rate (callers downsample first, e.g. by decimation
// as chapter 6 maps do). The trained model is const and shared; each run owns its state.
#include <functional>
#include <span>
#include <vector>

#include "rcnav/engine/esn.hpp"
#include "rcnav/engine/readout.hpp"
#include "rcnav/engine/reservoir_spec.hpp"
#include "rcnav/kernels/types.hpp"

namespace rcnav::engine {

// Forced/free flags of the nodes of B parallel runs at one step: mask(i, b) = node i of run b
// is forced.
using NodeMask = Eigen::Array<bool, Eigen::Dynamic, Eigen::Dynamic>;

// Which generative nodes are forced at each step: constant, switching at a step, one mask per
// step (T x n_o), one per run, or any callback.
class ForcingSchedule {
 public:
  // Fills mask (n_o x B, already sized) for `step`.
  using Callback = std::function<void(Index step, NodeMask& mask)>;

  ForcingSchedule();  // nothing forced (= all_free())
  static ForcingSchedule all_free();    // Fig. 6.3(c)
  static ForcingSchedule all_forced();  // Fig. 6.3(a), teacher forcing
  // The same subset forced at every step and in every run (Fig. 6.3(b)); n_o entries.
  static ForcingSchedule constant(std::vector<bool> forced);
  // `before` at steps < step, `after` from `step` on (e.g. all forced, then free: the
  // situated free run of Fig. 6.9). Both have n_o entries.
  static ForcingSchedule switch_at(Index step, std::vector<bool> before, std::vector<bool> after);
  // Row t = the mask of step t (T x n_o, shared by all runs); a run longer than T rows throws.
  static ForcingSchedule per_step(NodeMask steps_by_nodes);
  // Column b = the constant mask of run b (n_o x B), e.g. a different set of broken sensors
  // per run.
  static ForcingSchedule per_run(NodeMask nodes_by_runs);
  static ForcingSchedule from_callback(Callback fill);

  // Mask of `step` for `nodes` x `runs`; InvalidArgument when the schedule's sizes differ.
  void fill(Index step, Index nodes, Index runs, NodeMask& mask) const;

 private:
  explicit ForcingSchedule(Callback fill) : fill_(std::move(fill)) {}
  Callback fill_;
};

// --- model ---

// A generative model: Esn::generate with `nodes` fed-back outputs and `inputs` external
// inputs (always driven, e.g. the pose of the inverse model). spec.feedback must be true.
Esn make_generative(const ReservoirSpec& spec, Index inputs, Index nodes);

// A GRC whose nodes are the inputs of `rc` followed by its outputs: no external inputs,
// Wfb = [Win | Wfb] of rc, the same W, bias and leak (the generation fields of `spec` are
// unused; its readout and training fields apply). With its input nodes forced to the input
// values (F row t = u row t+1) its reservoir follows rc's step for step: the GRC of 6.5 is
// the plain RC estimator whose sensors became self-predicting nodes.
Esn inputs_as_nodes(const Esn& rc, ReservoirSpec spec);

// --- training (Fig. 6.3(a)) ---

struct GrcTrainOptions {
  Index block_rows = 2048;     // harvested rows per Gram update
  Index first_sequence = 0;    // index of teacher[0] in the state-noise seed path
  bool allow_singular = false;
};

// Harvests every sequence from x = 0 with every node teacher-forced (teacher[s] row t fed
// back after step t) and state noise of variance spec.noise_variance (2.20), drops
// spec.warmup rows per sequence, trains the ridge readout (spec.ridge, bias unpenalised) to
// output teacher row t at step t, and installs it. inputs[s]: T_s x n_i (T_s x 0 without
// inputs; an empty span means no inputs); teacher[s]: T_s x n_o. Reservoir rate.
TrainReport train_generative(Esn& model, std::span<const MatrixXd> inputs, std::span<const MatrixXd> teacher,
                             const GrcTrainOptions& options = {});
TrainReport train_generative(Esn& model, const MatrixXd& inputs, const MatrixXd& teacher,
                             const GrcTrainOptions& options = {});

// --- generative runs (Figs 6.3(b), 6.3(c), 6.9) ---

struct GenerateOptions {
  MatrixXd start_state;     // n_r x B; empty = zeros
  MatrixXd start_feedback;  // n_o x B: values fed back at the first step; empty = zeros
  Index steps = -1;         // run length when neither inputs nor forced values give it
  bool keep_states = false; // also return x_t of every step
};

struct GenerativeRun {
  std::vector<MatrixXd> outputs;   // per run, T x n_o: the predictions y_t (before forcing)
  std::vector<MatrixXd> fed_back;  // per run, T x n_o: v_t, fed back after step t
  std::vector<MatrixXd> states;    // per run, T x n_r (keep_states only)
  MatrixXd end_state;              // n_r x B after the last step
  MatrixXd end_feedback;           // n_o x B fed back next: a situated start for a next run
};

// B runs of equal length T of a trained generative model, batched (one matrix product per
// step). B = max(inputs.size(), forced.size(), start_state.cols(), 1). inputs[b]: T x n_i (may
// be empty without inputs); forced[b]: T x n_o, row t = the environment's value written into
// the forced nodes after step t (may be empty if the schedule never forces a node; only
// forced entries are read). Results do not depend on B beyond rounding.
GenerativeRun generate(const Esn& model, std::span<const MatrixXd> inputs, std::span<const MatrixXd> forced,
                       const ForcingSchedule& schedule, const GenerateOptions& options = {});
GenerativeRun generate(const Esn& model, const MatrixXd& inputs, const MatrixXd& forced,
                       const ForcingSchedule& schedule, const GenerateOptions& options = {});

// The state and feedback reached after driving the model over one sequence with every node
// forced (the robot navigating in the real environment before it "stops and dreams",
// Fig. 6.9): start_state / start_feedback of the following free run. No state noise.
struct SituatedState {
  VectorXd x;         // n_r
  VectorXd feedback;  // n_o: the last forced values, fed back at the next step
};
SituatedState drive(const Esn& model, const MatrixXd& inputs, const MatrixXd& forced,
                    const GenerateOptions& options = {});

}  // namespace rcnav::engine
