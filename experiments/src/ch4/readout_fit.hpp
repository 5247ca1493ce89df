#pragma once
// Readout training and scoring on one reservoir run over a whole dataset, as chapter 4 does
// it: the reservoir runs once over the series (from x = 0), the rows of extended states z
// (reservoir rate) are cut into k contiguous blocks, and a fold trains a ridge readout on the
// other blocks and tests on its own. Outputs of a downsampled network are upsampled
// (each original row taking the nearest reservoir-rate row, kernels::upsample_nearest) back
// to the original rate and scored there (thesis Sec. 4.3.2).
//
// Rows before spec.warmup (reservoir rate) are used neither for training nor for scoring.
#include <vector>

#include "rcnav/engine/esn.hpp"
#include "rcnav/engine/readout.hpp"
#include "rcnav/kernels/ridge.hpp"
#include "rcnav/kernels/types.hpp"

namespace rcnav::experiments::ch4 {

// Extended states of one run over `inputs` (original rate), with teacher forcing when the
// model needs it (`teacher`, original rate) and state noise when `training`.
struct StateSeries {
  MatrixXd z;          // reservoir-rate rows x n_z
  Index length = 0;    // rows at the original rate
  int dt = 1;
};
StateSeries harvest_series(const engine::Esn& esn, const MatrixXd& inputs, const MatrixXd& teacher = MatrixXd(),
                           bool training = false);

// Ridge readout (lambda = spec.ridge, bias column unpenalised) from Gram sums.
engine::Readout solve_readout_from(const engine::Esn& esn, const kernels::GramAccumulator& gram);

// Outputs g(Wout z) of every row, upsampled to the original rate (length rows).
MatrixXd outputs_at_original_rate(const engine::Esn& esn, const engine::Readout& readout, const StateSeries& s);

// Original-rate row range [begin, end) of reservoir rows [rb, re).
struct RowRange {
  Index begin = 0, end = 0;
  Index size() const noexcept { return end - begin; }
};
RowRange original_rows(const StateSeries& s, Index rb, Index re);

struct FoldScore {
  RowRange test;             // original-rate rows tested
  double train_cr = 0.0;     // percent, training rows (original rate)
  double test_cr = 0.0;      // percent
  VectorXd test_tp;          // percent per class, NaN where the fold has no positive row
};

struct ClassificationOutcome {
  std::vector<FoldScore> folds;
  double train_cr = 0.0, test_cr = 0.0;   // means over folds, percent
  VectorXd test_tp;                       // NaN-skipping means over folds, percent
  MatrixXd last_outputs;                  // g(y) at the original rate, test rows of the last fold
  engine::Readout last_readout;           // readout of the last fold
};

// `targets_rr`: training targets at the reservoir rate (e.g. Fisher-relabelled, resampled);
// `eval`: +-1 targets at the original rate. Folds `first_fold..folds-1` are evaluated (all of
// them for k-fold cross-validation; only the last one for a train-then-test split).
ClassificationOutcome classify_folds(const engine::Esn& esn, const StateSeries& s, const MatrixXd& targets_rr,
                                     const MatrixXd& eval, int folds, int first_fold);

// The outcome of the last fold alone, as classify_folds(..., first_fold = folds - 1) gives it:
// a cross-validated outcome also holds the train-then-test split's result.
ClassificationOutcome last_fold_only(ClassificationOutcome all);

}  // namespace rcnav::experiments::ch4
