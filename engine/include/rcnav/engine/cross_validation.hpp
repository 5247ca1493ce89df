#pragma once
// k-fold cross-validation over contiguous blocks of one time series (thesis chapter 4: 7- and
// 8-fold), as the thesis does it: the reservoir is run ONCE over the whole series (from
// x = 0, teacher-forced if the model has feedback), the rows of states are split into k
// contiguous blocks, and fold k trains a readout on the other k - 1 blocks and tests it on
// block k. Test rows therefore see states that carry memory of the preceding blocks.
//
// Memory: the states of the whole series (T / d_t rows of z) are kept, plus one Gram matrix
// per block. With state noise (spec.noise_variance > 0) the series is harvested twice: with
// noise for the Gram sums, without noise for evaluation.
#include <limits>
#include <vector>

#include "rcnav/engine/esn.hpp"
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

enum class TaskKind {
  Regression,      // scores: NMSE per output and mean (2.25)
  Classification,  // scores: CR (2.26) and TP_i (2.27) of g(y) against +-1 targets
};

// Scores of one readout on a set of rows. Fields of the other task kind stay NaN / empty.
struct Scores {
  Index samples = 0;
  double nmse = std::numeric_limits<double>::quiet_NaN();  // mean over outputs
  VectorXd nmse_per_output;
  double classification_rate = std::numeric_limits<double>::quiet_NaN();
  VectorXd true_positive_rate;  // per class; NaN where a class has no positive rows
};

struct CrossValidationOptions {
  int folds = 8;
  TaskKind task = TaskKind::Classification;
  // With d_t > 1: upsample the outputs (nearest reservoir row) and score against the evaluation
  // targets at the original rate (thesis Section 4.3.2); false = score at the reservoir rate
  // against downsampled evaluation targets.
  bool score_at_original_rate = true;
  double lambda = -1.0;  // < 0: the model's spec.ridge
};

struct FoldResult {
  Block test;              // reservoir-rate rows held out
  Scores train, test_scores;
};

struct CrossValidationResult {
  std::vector<FoldResult> folds;
  Scores mean_train, mean_test;  // means over folds of every score (NaN-skipping per class)
};

// inputs: T x n_i; train_targets: T x n_o, the regression targets of the readout (e.g.
// Fisher-relabelled, relabelled once over the whole series); eval_targets: T x n_o, what
// outputs are scored against (+-1 for classification; empty = train_targets). The model's
// spec gives d_t, warm-up (rows dropped at the series start, from training and scoring),
// ridge, noise and the output function; the model's own readout, if any, is ignored.
CrossValidationResult cross_validate(const Esn& esn, const MatrixXd& inputs,
                                     const MatrixXd& train_targets,
                                     const MatrixXd& eval_targets = MatrixXd(),
                                     const CrossValidationOptions& options = {});

// Scores post-processed outputs against targets for a task kind (used by cross_validate).
Scores score(TaskKind task, const Eigen::Ref<const MatrixXd>& outputs,
             const Eigen::Ref<const MatrixXd>& targets);

}  // namespace rcnav::engine
