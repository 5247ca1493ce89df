#pragma once
// Echo state networks: generation from a ReservoirSpec, harvesting of states, free runs and a
// step-by-step closed-loop API.
//
// Model / state split (as in MuJoCo's mjModel / mjData): an Esn is the model (weights, spec,
// trained readout). Once trained it is only read, so one Esn can be shared by many threads;
// every run owns an EsnRunner holding the mutable state, buffers and workspaces.
//
// Time alignment (rows = time). For input row t the network computes
//   x_t  = f(W x_{t-1} + Win u_t + Wfb y_{t-1} + b)        x_{-1} = 0, y_{-1} = 0   (2.1)
//   z_t  = (x_t, u_t, y_{t-1}, 1)                                                  (2.4)
//   y_t  = g(Wout z_t)                                                             (2.3)
// with the leaky forms (2.9)/(2.10)/(2.14)/(2.15) applied by kernels::reservoir_step.
// So row t of a target sequence is the desired output after input row t, and y_{t-1} (fed
// back) is the teacher's row t-1 while harvesting for training (teacher forcing) and the
// network's own output (or a forced value) in free run.
//
// Downsampling: with spec.downsample = d_t > 1, every sequence given at the original rate is
// first brought to the reservoir rate (resample(x, 1, d_t) or decimation). Outputs are at the
// reservoir rate; upsample() brings them back, each original row taking the nearest
// reservoir-rate row (reservoir row k stands at original time k * d_t in both modes).
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "rcnav/engine/readout.hpp"
#include "rcnav/engine/reservoir_spec.hpp"
#include "rcnav/kernels/reservoir_step.hpp"
#include "rcnav/kernels/types.hpp"

namespace rcnav::engine {

// Seed-path purposes: W is drawn from Rng(derive_seed(spec.seed, {seed_purpose::W})), etc.
namespace seed_purpose {
inline constexpr std::uint64_t W = 1;
inline constexpr std::uint64_t Win = 2;
inline constexpr std::uint64_t Wfb = 3;
inline constexpr std::uint64_t Bias = 4;
inline constexpr std::uint64_t StateNoise = 5;
}  // namespace seed_purpose

// Seed of the state noise (2.20): training sequence s draws from
// Rng(derive_seed(noise_seed(spec), {s})), n_r normals per step in unit order, exactly as
// kernels::harvest with HarvestNoise{sqrt(noise_variance), noise_seed(spec), s}.
std::uint64_t noise_seed(const ReservoirSpec& spec) noexcept;

// Weights given from elsewhere (e.g. loaded from .npy / .mtx files).
struct ExternalWeights {
  kernels::ReservoirMatrix<double> W;    // n_r x n_r, required
  kernels::ReservoirMatrix<double> Win;  // n_r x n_i; empty = no inputs
  kernels::ReservoirMatrix<double> Wfb;  // n_r x n_o; empty = no feedback to the reservoir
  VectorXd bias;                         // n_r; empty = no bias
  VectorXd leak;                         // 1 or n_r rates; empty = from the spec
};

class Esn {
 public:
  Esn() = default;

  // Draws W (exactly round(c_r n_r^2) nonzeros at uniformly random places, then rescaled to
  // spec.spectral_radius), Win, Wfb and bias from their own seed paths. Same spec and sizes
  // -> bit-identical model. Validates the spec.
  static Esn generate(const ReservoirSpec& spec, Index n_inputs, Index n_outputs);

  // Wraps given weights. spec.size, spec.bias and spec.feedback are set from the weights; the
  // generation fields of spec (fractions, scalings, radius, distribution) are then unused.
  static Esn from_weights(ReservoirSpec spec, ExternalWeights weights, Index n_outputs);

  const ReservoirSpec& spec() const noexcept { return spec_; }
  Index size() const noexcept { return n_r_; }
  Index inputs() const noexcept { return n_i_; }
  Index outputs() const noexcept { return n_o_; }
  bool has_feedback() const noexcept { return !op_->Wfb.empty(); }
  // Whether harvesting for training needs a teacher (feedback or y_prev in z).
  bool needs_teacher() const noexcept { return has_feedback() || spec_.readout_output; }

  // The reservoir operator in double (always present; used for I/O) and in float (present
  // when spec.precision == Float). Both are immutable and shared by copies of the Esn.
  const kernels::ReservoirOperator<double>& op() const noexcept { return *op_; }
  const kernels::ReservoirOperator<float>& op_float() const;  // throws if not Float

  ReadoutLayout layout() const noexcept;  // z layout from the spec and sizes
  bool trained() const noexcept { return readout_ != nullptr; }
  const Readout& readout() const;         // throws InvalidArgument if not trained
  // Installs a readout; throws InvalidArgument if its shape does not fit this model.
  void set_readout(Readout readout);

 private:
  ReservoirSpec spec_;
  Index n_r_ = 0, n_i_ = 0, n_o_ = 0;
  std::shared_ptr<const kernels::ReservoirOperator<double>> op_;
  std::shared_ptr<const kernels::ReservoirOperator<float>> op_f_;
  std::shared_ptr<const Readout> readout_;
};

// --- rate conversion ---

// x (T x n) at the original rate -> ceil(T / d_t) rows at the reservoir rate, per the spec.
MatrixXd downsample(const ReservoirSpec& spec, const Eigen::Ref<const MatrixXd>& x);
// y at the reservoir rate -> `length` rows at the original rate: row t takes reservoir row
// round(t / d_t) (kernels::upsample_nearest; a plain hold would lag by (d_t - 1) / 2 rows).
MatrixXd upsample(const ReservoirSpec& spec, const Eigen::Ref<const MatrixXd>& y, Index length);

// --- harvesting ---

struct HarvestOptions {
  bool training = false;      // add state noise (spec.noise_variance), as for readout training
  bool extended = false;      // return z (T x n_z) instead of x (T x n_r)
  bool drop_warmup = false;   // drop the first spec.warmup rows
  Index first_sequence = 0;   // index of inputs[0] in the state-noise seed path
  bool inputs_downsampled = false;  // inputs/teacher already at the reservoir rate
};

// Runs each sequence from x = 0 (teacher-forced when `teacher` is given; required when
// esn.needs_teacher()). inputs[s] is T_s x n_i; teacher[s] T_s x n_o. Returns the states,
// one matrix per sequence, rows aligned with the (downsampled) input rows. Sequences of equal
// length are run together as one batch (up to 32 columns); results equal separate runs up to
// rounding (a batched matrix product sums in another order than a matrix-vector product).
std::vector<MatrixXd> harvest(const Esn& esn, std::span<const MatrixXd> inputs,
                              std::span<const MatrixXd> teacher = {},
                              const HarvestOptions& options = {});
MatrixXd harvest(const Esn& esn, const MatrixXd& inputs, const MatrixXd& teacher = MatrixXd(),
                 const HarvestOptions& options = {});

// Streaming form: calls sink(sequence, first_row, z_block) with blocks of rows of z (rows x
// n_z, reservoir rate, warm-up rows included; x only unless options.extended). Each sequence's
// blocks come in order; blocks of sequences batched together alternate. At most block_rows
// rows per sequence are held (fewer for wide batches). The block is valid during the call.
using StateSink = std::function<void(Index sequence, Index first_row,
                                     const Eigen::Ref<const MatrixXd>& z_block)>;
void harvest_blocks(const Esn& esn, std::span<const MatrixXd> inputs,
                    std::span<const MatrixXd> teacher, const HarvestOptions& options,
                    Index block_rows, const StateSink& sink);

// --- closed loop ---

// Which outputs are written (forced) after a step, and their values (n_o x B; only rows with
// mask[i] true are read). Forced values are fed back at the next step instead of the
// network's own output: all forced = teacher forcing; none = free run; a subset = the GRC's
// mixed mode (chapter 6).
struct OutputForcing {
  std::vector<bool> mask;
  MatrixXd values;
};

// The mutable state of B runs of one model. Cheap to create; owns its buffers and reuses them
// from step to step (only Eigen's readout product for B > 1 may take scratch memory).
class EsnRunner {
 public:
  explicit EsnRunner(const Esn& model, Index batch = 1);
  ~EsnRunner();
  EsnRunner(EsnRunner&&) noexcept;
  EsnRunner& operator=(EsnRunner&&) noexcept;

  Index batch() const noexcept;
  const Esn& model() const noexcept;

  // x = 0 and fed-back y = 0 (the state before the first input row).
  void reset();
  // Starts from given states (n_r x B) and fed-back outputs (n_o x B; empty = zeros).
  void set_state(const Eigen::Ref<const MatrixXd>& x, const MatrixXd& y_prev = MatrixXd());
  MatrixXd state() const;                // n_r x B
  const MatrixXd& feedback() const noexcept;  // n_o x B: values fed back at the next step
  // Adds the training state noise (2.20) of the model's spec.noise_variance to every later
  // step, column b drawn from sequence index streams[b] exactly as harvesting with
  // training = true draws sequence streams[b] (so a fully forced runner reproduces harvested
  // training states). A zero noise_variance leaves the steps noise-free.
  void enable_state_noise(const std::vector<Index>& streams);

  // One step for input u (n_i x B; 0 x B without inputs): updates x, returns the network's
  // outputs g(Wout z) (n_o x B, before forcing). Needs a trained model.
  const MatrixXd& step(const Eigen::Ref<const MatrixXd>& u);
  // As step(u), then overwrites the forced outputs in what is fed back. The model may be
  // untrained only if every output is forced (pure teacher forcing); outputs are then zero.
  const MatrixXd& step(const Eigen::Ref<const MatrixXd>& u, const OutputForcing& forcing);
  // z of the last step (n_z x B).
  const MatrixXd& extended_state() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct RunOptions {
  // Start states (n_r x B for the B sequences, in order) and fed-back outputs (n_o x B);
  // empty = zeros.
  MatrixXd start_state;
  MatrixXd start_feedback;
  // Forced outputs: mask (n_o) and per sequence the forced values (T_s x n_o, same rate as
  // the inputs); empty mask = free run.
  std::vector<bool> forced;
  std::span<const MatrixXd> forced_values = {};
  Index steps = -1;             // run length without inputs (n_i = 0); else from the inputs
  bool inputs_downsampled = false;  // inputs and forced values already at the reservoir rate
  bool upsample = false;        // bring outputs back to the original rate (nearest reservoir row)
};

// Free run of a trained model over each sequence (outputs fed back, one step at a time, all
// sequences of equal length batched). Returns outputs g(Wout z) per sequence.
std::vector<MatrixXd> run(const Esn& esn, std::span<const MatrixXd> inputs,
                          const RunOptions& options = {});
MatrixXd predict(const Esn& esn, const MatrixXd& inputs, const RunOptions& options = {});

}  // namespace rcnav::engine
