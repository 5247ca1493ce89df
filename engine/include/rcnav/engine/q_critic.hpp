#pragma once
// A reservoir Q-critic (Appendix A, Fig. A.2): an echo state network whose linear readout,
// with input-to-output connections, approximates the state-action value Q(s~, a) of a
// partially observable task.
//
//   u[t]      = (sensors[t], a, cues[t])                       n_i = sensors + 1 + cues
//   x_a[t+1]  = (1 - alpha) x[t] + alpha tanh(Wrr x[t] + Wir u[t] + Wbr)     (2.9)
//   Q(t, a)   = w' (x_a[t+1], u[t], 1)                         (A.6), readout (2.6)
//
// (A.6) prints x_a without the leak and the bias; Table A.1 has both and the text says (2.9),
// so the critic uses the leaky form with the bias (docs/appA.md).
//
// Greedy choice by frozen-state look-ahead (A.6, Fig. A.3): every candidate action starts from
// the same x[t]; the candidates are one batched reservoir step (one column each), scored by the
// readout; the real state then advances to the chosen candidate's column, which is exactly what
// a single step with that action computes (kernels::reservoir_step: column b of a batch equals
// a one-column step).
//
// Model / state split as for Esn / EsnRunner: a QCritic (weights) is shared read-only between
// the look-ahead states of one run; set_weights() changes the readout between refits.
// The critic always runs in double.
#include <vector>

#include "rcnav/engine/esn.hpp"
#include "rcnav/engine/readout.hpp"
#include "rcnav/engine/reservoir_spec.hpp"
#include "rcnav/kernels/reservoir_step.hpp"
#include "rcnav/kernels/types.hpp"

namespace rcnav::engine {

// Table A.1: n_r = 400, c_r^r = 0.1, rho = 0.9, c_i^r = 0.5, v_i^r = 0.14, bias c_b^r = 1 with
// v_b^r = 0.2, leak alpha = 0.1 in the form (2.9), input-to-output connections, no feedback,
// d_t = 1. Not in the table (docs/appA.md): ridge lambda = 1e-6 (the engine default), no
// warm-up drop (each episode starts from x = 0), no state noise.
ReservoirSpec table_a1_spec();

// How much memory the critic has (Fig. A.6 compares the first with a memoryless critic).
enum class CriticMemory {
  Reservoir,     // the reservoir of the spec
  NoRecurrence,  // Wrr = 0 (the thesis's "setting the reservoir weights to zero"); the leaky
                 // integration still remembers: x decays by (1 - alpha) per step
  Feedforward,   // Wrr = 0 and alpha = 1: no memory at all ("a feedforward network without
                 // memory", Appendix A abstract)
};

struct QCriticOptions {
  ReservoirSpec reservoir = table_a1_spec();
  CriticMemory memory = CriticMemory::Reservoir;
  // Values fed as the action input, one per discrete action (the three motor primitives:
  // left, forward, right). Actions are named by their index into this list.
  std::vector<double> actions = {-1.0, 0.0, 1.0};

  // Throws InvalidArgument naming the field: an invalid reservoir spec, feedback or a
  // readout of y (the critic has neither), a readout without the state, fewer than two
  // actions, a non-finite action value. Float precision is accepted and ignored (double).
  void validate() const;
};

class QCritic {
 public:
  // Generates the reservoir (Esn::generate with the spec's seed; with Wrr = 0 for the
  // memoryless kinds, the same Wir and bias as the reservoir kind of the same seed).
  // sensors >= 0, cues >= 0. The readout starts at zero (every Q = 0).
  QCritic(const QCriticOptions& options, Index sensors, Index cues);

  const QCriticOptions& options() const noexcept { return options_; }
  const Esn& esn() const noexcept { return esn_; }
  Index sensors() const noexcept { return sensors_; }
  Index cues() const noexcept { return cues_; }
  Index action_count() const noexcept { return static_cast<Index>(options_.actions.size()); }
  Index inputs() const noexcept { return sensors_ + 1 + cues_; }
  Index state_size() const noexcept { return esn_.size(); }
  // z = (x, u, 1) from the spec's readout parts; the bias column is never penalised.
  ReadoutLayout layout() const noexcept { return esn_.layout(); }
  Index features() const noexcept { return layout().features(); }

  // Readout w (features()); Q = w' z.
  const VectorXd& weights() const noexcept { return weights_; }
  // InvalidArgument for a wrong length or a non-finite weight.
  void set_weights(VectorXd weights);

  // u = (sensors, actions[action], cues) into `u` (inputs() values). Shapes and the action
  // index are checked (InvalidArgument).
  void write_input(const Eigen::Ref<const VectorXd>& sensors, Index action,
                   const Eigen::Ref<const VectorXd>& cues, Eigen::Ref<VectorXd> u) const;

 private:
  QCriticOptions options_;
  Index sensors_ = 0, cues_ = 0;
  Esn esn_;
  VectorXd weights_;
};

// The mutable state of one run of a critic: x[t] and the look-ahead buffers. Cheap to create;
// reuses its buffers every step.
class CriticState {
 public:
  explicit CriticState(const QCritic& critic);

  const QCritic& critic() const noexcept { return *critic_; }
  void reset();                                          // x = 0
  void set_state(const Eigen::Ref<const VectorXd>& x);   // n_r values
  const VectorXd& state() const noexcept { return x_; }  // x[t]

  // (A.6): x_a[t+1] for every action from the frozen x[t], as one batched step, and their
  // scores Q(t, a) (action_count() values, in action order). Does not change x[t].
  const VectorXd& look_ahead(const Eigen::Ref<const VectorXd>& sensors,
                             const Eigen::Ref<const VectorXd>& cues);
  // From the last look-ahead: x_a[t+1] (n_r x actions) and z_a (features x actions).
  const MatrixXd& candidates() const noexcept { return x_next_; }
  const MatrixXd& candidate_features() const noexcept { return z_; }
  const VectorXd& scores() const noexcept { return q_; }

  // x[t+1] = x_a[t+1] of `action` from the last look-ahead (InvalidArgument if there was none
  // since the last advance or reset, or for a bad index).
  void advance(Index action);
  // z of the last advance, (x[t+1], u[t], 1): the row a training sample stores.
  const VectorXd& features() const noexcept { return z_last_; }

 private:
  const QCritic* critic_;
  VectorXd x_, z_last_, q_;
  MatrixXd x_rep_, u_, y_, x_next_, z_;
  kernels::StepWorkspace<double> ws_;
  bool looked_ = false;
};

}  // namespace rcnav::engine
