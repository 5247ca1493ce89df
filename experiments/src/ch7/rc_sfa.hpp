#pragma once
// The RC-SFA(-ICA) pipeline of chapter 7 (Fig. 7.1, Sec. 7.3-7.4) on a recorded run, shared by
// ch7.sfa.S6 and ch7.sfa.S6dyn: distance sensors -> resample(1, d_t) -> leaky reservoir (2.9)
// -> SFA on the standardised [u; x] (7.5, 7.6) -> FastICA (7.14, sorted by kurtosis 7.15) ->
// outputs held back to the original rate -> Bayesian place-cell decoding (7.16-7.18).
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "rcnav/engine/place_cells.hpp"
#include "rcnav/engine/reservoir_spec.hpp"
#include "rcnav/kernels/fastica.hpp"
#include "rcnav/kernels/sfa.hpp"
#include "rcnav/kernels/types.hpp"

namespace rcnav::experiments::ch7 {

struct RcSfaSettings {
  engine::ReservoirSpec reservoir;     // Table 7.2 (leak form 2.9, no bias)
  kernels::SfaOptions sfa;             // n_SFA
  kernels::FastIcaOptions ica;         // n_ICA, nonlinearity, decorrelation
  engine::PlaceGridOptions grid;       // arena bounds and cell size
  double train_fraction = 5.0 / 6.0;   // of the downsampled samples (Sec. 7.4.1)
};

// Which block of the recording is the test set: fold `index` of engine::holdout_tail_blocks(samples,
// train_fraction, folds). SFA, ICA and the decoder train on all other samples after the warm-up
// (two segments when the block is inside the series: no SFA difference is taken across the
// gap). The default (folds = 0) is the thesis's split, the same as the last fold: the last
// (1 - train_fraction) of the samples.
struct TestFold {
  int index = 0;
  int folds = 0;
};

// Everything one random reservoir produces; positions and activations at the original rate.
struct RcSfaOutcome {
  Index test_first_row = 0;      // first original-rate row of the test set
  Index train_rows = 0;          // original-rate rows used to build the decoder
  MatrixXd sfa_test, ica_test;   // test rows x n_SFA / n_ICA (held to the original rate)
  MatrixXd decoded;              // test rows x 2 (ICA decoding)
  double ica_error = 0.0;        // mean Euclidean error on the test rows (d.u.)
  double test_unvisited = 0.0;   // fraction of test rows in decoder cells no training row visited
  double sfa_error = 0.0;        // the same, decoding from the SFA units
  // Chance baselines on the same test rows: the decoder with no activity (the prior's most
  // visited cell every step), the decoder on the test activity shuffled in time (each decoded
  // position a real place, unrelated to where the robot is), and the best-placed constant guess
  // without a decoder (the mean training position).
  double prior_only_error = 0.0;
  double shuffled_error = 0.0;
  double mean_position_error = 0.0;
  double ica_selectivity = 0.0;  // median place selectivity of the ICA units
  double sfa_selectivity = 0.0;  // ... of the SFA units
  double ica_sparsity = 0.0;     // median spatial sparsity of the ICA units (sfa_claims.hpp), training rows
  double sfa_sparsity = 0.0;     // ... of the SFA units
  VectorXd ica_selectivity_all;  // per ICA unit
  MatrixXd ica_fields;           // cells x n_ICA place fields (decoder's, training data)
  Index grid_x = 0, grid_y = 0;
  Index sfa_dropped = 0;         // near-singular directions dropped by SFA
  int ica_iterations = 0;
  bool ica_converged = false;
  // Wall time of the stages (reported, never compared): SFA fit and transform, FastICA fit and
  // transform, the decoders and scores; the harvest is timed by the caller.
  double seconds_sfa = 0.0, seconds_ica = 0.0, seconds_decode = 0.0;
};

// The reservoir-rate features [u; x] of one random reservoir (seed) on T x n_i inputs at the
// original rate: ceil(T / d_t) x (n_i + n_r). The states are streamed into the matrix (no
// second copy of the states is held).
MatrixXd rc_sfa_features(const RcSfaSettings& settings, const MatrixXd& inputs, std::uint64_t seed);
// The same reservoir run on several input sequences, each from x = 0; sequences of equal length
// are stepped together as one batch (one matrix product per step, engine::harvest_blocks), so
// e.g. one test segment under many noise draws costs about one GEMM-bound run.
std::vector<MatrixXd> rc_sfa_features(const RcSfaSettings& settings, std::span<const MatrixXd> inputs,
                                      std::uint64_t seed);

// The fitted layers of one reservoir and one fold, kept to score new (e.g. noisy) test data.
struct RcSfaModels {
  kernels::SfaModel sfa;
  kernels::FastIcaModel ica;
  engine::PlaceCellDecoder decoder;  // ICA decoder
};

// The pipeline from features (rc_sfa_features of the same settings and seed); T = original-rate
// rows (positions.rows()). `models`, when given, receives the fitted layers.
RcSfaOutcome run_rc_sfa_on(const RcSfaSettings& settings, const MatrixXd& features, const MatrixXd& positions,
                           std::uint64_t seed, TestFold fold = {}, std::optional<RcSfaModels>* models = nullptr);

// inputs: T x n_i sensor readings at the original rate; positions: T x 2 (x, y). By default the
// first train_fraction of the downsampled samples (after the reservoir's warm-up rows) train SFA,
// ICA and the decoder and the rest is the test set; `fold` picks another test block (test rows
// inside the warm-up are not scored). `seed` draws the reservoir and the ICA start, so the same
// seed gives the same reservoir in every fold. A fold index outside [0, folds) or a block leaving
// fewer than 2 training samples -> InvalidArgument.
RcSfaOutcome run_rc_sfa(const RcSfaSettings& settings, const MatrixXd& inputs, const MatrixXd& positions,
                        std::uint64_t seed, TestFold fold = {});

}  // namespace rcnav::experiments::ch7
