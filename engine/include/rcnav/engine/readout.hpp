#pragma once
// Linear readouts y = g(Wout z) of (2.3)-(2.4), with z = (x, u, y_prev, 1), and their training
// by least squares (2.17) or ridge regression (2.19).
//
// Training streams: states are harvested in blocks of rows and added to a Gram accumulator
// (kernels::GramAccumulator) block by block, so a 500,000-step sequence never holds its
// states in memory. The bias column of z is never penalised.
#include <span>
#include <string>
#include <vector>

#include "rcnav/engine/reservoir_spec.hpp"
#include "rcnav/kernels/ridge.hpp"
#include "rcnav/kernels/types.hpp"

namespace rcnav::engine {

class Esn;

// Which parts of z the readout sees (ReservoirSpec::readout_*).
struct ReadoutParts {
  bool state = true;
  bool input = true;
  bool output = false;
  bool bias = true;
  bool operator==(const ReadoutParts&) const = default;
  static ReadoutParts from_spec(const ReservoirSpec& spec);
};

// Column layout of z: [x (n_r) | u (n_i) | y_prev (n_o) | 1], absent parts skipped.
struct ReadoutLayout {
  ReadoutParts parts;
  Index n_r = 0, n_i = 0, n_o = 0;

  Index features() const noexcept;       // length of z
  Index state_offset() const noexcept { return 0; }
  Index input_offset() const noexcept;   // valid when parts.input
  Index output_offset() const noexcept;  // valid when parts.output
  Index bias_offset() const noexcept;    // valid when parts.bias (always the last column)
  // What column i of z is: "state k", "input k", "output feedback k" or "bias" (k from 0).
  std::string column_name(Index i) const;
};

// A trained readout. weights is n_o x n_z (thesis orientation: y = Wout z).
struct Readout {
  MatrixXd weights;
  ReadoutLayout layout;
  OutputFunction function = OutputFunction::Identity;
  double threshold = 0.0;  // theta of (2.22)

  Index outputs() const noexcept { return weights.rows(); }
  Index features() const noexcept { return weights.cols(); }

  // Linear part: Y = Wout Z for columns of Z (n_z x B) -> n_o x B. Y must be sized.
  void linear(const Eigen::Ref<const MatrixXd>& Z, Eigen::Ref<MatrixXd> Y) const;
  // Rows of extended states (T x n_z) -> outputs T x n_o, post-processed with g.
  MatrixXd predict_rows(const Eigen::Ref<const MatrixXd>& Z_rows) const;
  // Applies g column-wise in place (Y is n_o x B, one column per time step or sequence).
  void postprocess_columns(Eigen::Ref<MatrixXd> Y) const;
};

struct TrainOptions {
  Index block_rows = 2048;       // rows harvested per Gram update (memory ~ block_rows * n_z)
  Index first_sequence = 0;      // index of inputs[0] in the state-noise seed path
  bool allow_singular = false;   // see kernels::RidgeOptions
};

struct TrainReport {
  Index samples = 0;             // rows used (after warm-up drop), at the reservoir rate
  VectorXd train_nmse;           // per output, of the linear outputs, from the Gram sums
  double lambda = 0.0;
  // How the ridge system was solved and its estimated condition number (kernels::RidgeReport).
  kernels::RidgeMethod solver = kernels::RidgeMethod::Cholesky;
  double condition = 0.0;
};

// Sums of one training pass: X'X, X'Y (Gram) and per-output sums of y (for error measures).
struct TrainingSums {
  kernels::GramAccumulator gram;
  VectorXd target_sum;           // per output
  void merge(const TrainingSums& other);
};

// Harvests every sequence with teacher forcing (when the model has feedback or readout_output)
// and state noise (spec.noise_variance), drops spec.warmup rows per sequence, and accumulates
// the Gram sums. inputs[s]: T_s x n_i at the original rate (downsampled here by d_t), or
// T_s x 0 without inputs; targets[s]: T_s x n_o, row t = desired output after input row t.
TrainingSums accumulate_training_sums(const Esn& esn, std::span<const MatrixXd> inputs,
                                      std::span<const MatrixXd> targets,
                                      const TrainOptions& options = {});

// Solves (2.19) from Gram sums alone, with the model's spec.ridge (or `lambda` when >= 0) and
// the bias column unpenalised. Every lambda > 0 is solved; throws NumericalError for a
// singular least-squares problem (lambda = 0), naming the column by what it is
// (ReadoutLayout::column_name), unless allow_singular.
// `solved` (may be null) receives how the system was solved and its condition estimate.
Readout solve_readout(const Esn& esn, const kernels::GramAccumulator& gram, double lambda = -1.0,
                      bool allow_singular = false, kernels::RidgeReport* solved = nullptr);

// The same from a training pass's sums, with the training error in `report`.
Readout solve_readout(const Esn& esn, const TrainingSums& sums, double lambda = -1.0,
                      bool allow_singular = false, TrainReport* report = nullptr);

// accumulate_training_sums + solve_readout. Does not modify esn: call esn.set_readout().
Readout train_readout(const Esn& esn, std::span<const MatrixXd> inputs,
                      std::span<const MatrixXd> targets, const TrainOptions& options = {},
                      TrainReport* report = nullptr);

// Convenience: trains and installs the readout. Returns the report.
TrainReport train(Esn& esn, std::span<const MatrixXd> inputs, std::span<const MatrixXd> targets,
                  const TrainOptions& options = {});
TrainReport train(Esn& esn, const MatrixXd& inputs, const MatrixXd& targets,
                  const TrainOptions& options = {});

}  // namespace rcnav::engine
