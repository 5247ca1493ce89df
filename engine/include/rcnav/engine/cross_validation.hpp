#pragma once
// k-fold cross-validation over contiguous blocks of one time series (thesis chapter 4: 7- and
// 8-fold), as the thesis does it: the reservoir is run ONCE over the whole series (from
// x = 0, teacher-forced if the model has feedback), the rows after the warm-up are split into
// k contiguous blocks, and fold k trains a readout on the other k - 1 blocks and tests it on
// block k. Test rows therefore see states that carry memory of the preceding blocks.
//
// Two entry points: cross_validate() harvests the series itself; cross_validate_series()
// takes states harvested once (harvest_series) and can be called many times on them (other
// targets, other folds) without running the reservoir again.
//
// Memory: the states of the whole series (T / d_t rows of z) are kept, plus one Gram matrix
// per block. With state noise (spec.noise_variance > 0) cross_validate harvests twice: with
// noise for the Gram sums, without noise for evaluation.
#include <limits>
#include <vector>

#include "rcnav/engine/esn.hpp"
#include "rcnav/engine/readout.hpp"
#include "rcnav/kernels/types.hpp"

namespace rcnav::engine {

// Contiguous blocks [begin, end) covering rows 0..rows-1; the first (rows mod k) blocks hold
// one row more than the others. Needs 1 <= k <= rows (k = 1: one block, no held-out data).
struct Block {
  Index begin = 0, end = 0;
  Index size() const noexcept { return end - begin; }
  bool operator==(const Block&) const = default;
};
std::vector<Block> contiguous_blocks(Index rows, int k);

// Blocks for cross-validating a train-then-test split (thesis chapter 7): the last block is the
// held-out tail [floor(train_fraction * rows), rows), and the first k - 1 split the rows before
// it as [n k' / (k - 1), n (k' + 1) / (k - 1)) (the later blocks one row longer when uneven),
// so the held-out split is always one of the folds. Needs k >= 2 and room for k - 1 blocks
// before the tail and a non-empty tail, else InvalidArgument.
std::vector<Block> holdout_tail_blocks(Index rows, double train_fraction, int k);

enum class TaskKind {
  Regression,      // scores: NMSE per output and mean (2.25)
  Classification,  // scores: CR (2.26) and TP_i (2.27) of g(y) against +-1 targets
};

// Scores of one readout on a set of rows. Fields of the other task kind stay NaN / empty.
struct Scores {
  Index samples = 0;
  Index correct = 0;  // classification: rows whose every output equals its target
  double nmse = std::numeric_limits<double>::quiet_NaN();  // mean over outputs
  VectorXd nmse_per_output;
  double classification_rate = std::numeric_limits<double>::quiet_NaN();  // correct / samples
  VectorXd true_positive_rate;  // per class; NaN where a class has no positive rows
};

struct CrossValidationOptions {
  int folds = 8;       // >= 2 contiguous blocks of the rows after the warm-up
  // Folds scored: first_fold .. folds - 1. 0 = k-fold cross-validation; folds - 1 = the
  // train-then-test split (train on the first blocks, test on the last one).
  int first_fold = 0;
  TaskKind task = TaskKind::Classification;
  // With d_t > 1: upsample the outputs (nearest reservoir row) and score against the evaluation
  // targets at the original rate (thesis Section 4.3.2); false = score at the reservoir rate
  // against downsampled evaluation targets.
  bool score_at_original_rate = true;
  double lambda = -1.0;  // < 0: the model's spec.ridge
};

struct FoldResult {
  Block test;              // reservoir-rate rows held out
  Block scored;            // the test rows as scored (original rate when scoring there)
  Scores train, test_scores;
};

struct CrossValidationResult {
  std::vector<FoldResult> folds;  // folds first_fold .. folds - 1
  Scores mean_train, mean_test;   // means over folds of every score (NaN-skipping per class)
  // The last fold's readout and its post-processed outputs g(y) on that fold's scored rows
  // (e.g. for figures of the held-out block).
  Readout last_readout;
  MatrixXd last_test_outputs;
};

// Extended states z of one run over a whole series, kept for cross-validation.
struct HarvestedSeries {
  MatrixXd z;          // reservoir-rate rows x n_z
  Index length = 0;    // rows at the original rate
};
// One run over `inputs` (original rate) from x = 0, teacher-forced when the model needs it
// (`teacher`, original rate), with state noise when `training`.
HarvestedSeries harvest_series(const Esn& esn, const MatrixXd& inputs, const MatrixXd& teacher = MatrixXd(),
                               bool training = false);

// inputs: T x n_i; train_targets: T x n_o, the regression targets of the readout (e.g.
// Fisher-relabelled, relabelled once over the whole series); eval_targets: T x n_o, what
// outputs are scored against (+-1 for classification; empty = train_targets). The model's
// spec gives d_t, warm-up (rows dropped at the series start, from training and scoring),
// ridge, noise and the output function; the model's own readout, if any, is ignored.
CrossValidationResult cross_validate(const Esn& esn, const MatrixXd& inputs,
                                     const MatrixXd& train_targets,
                                     const MatrixXd& eval_targets = MatrixXd(),
                                     const CrossValidationOptions& options = {});

// The same on states harvested once: `train_states` give the Gram sums, `eval_states` (null =
// the same) the scored outputs; `train_targets_rr` are the readout targets at the reservoir
// rate (one row per state row), `eval_targets` the original-rate targets scored against.
CrossValidationResult cross_validate_series(const Esn& esn, const HarvestedSeries& train_states,
                                            const MatrixXd& train_targets_rr, const MatrixXd& eval_targets,
                                            const CrossValidationOptions& options = {},
                                            const HarvestedSeries* eval_states = nullptr);

// Scores post-processed outputs against targets for a task kind (used by cross_validate).
Scores score(TaskKind task, const Eigen::Ref<const MatrixXd>& outputs,
             const Eigen::Ref<const MatrixXd>& targets);

}  // namespace rcnav::engine
