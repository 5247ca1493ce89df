// k-fold cross-validation over contiguous blocks of one harvested time series.
#include "rcnav/engine/cross_validation.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "rcnav/engine/metrics.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/resample.hpp"

namespace rcnav::engine {
namespace {

// Rows [begin, end) of m for each range, stacked.
MatrixXd gather(const Eigen::Ref<const MatrixXd>& m, const std::vector<Block>& ranges) {
  Index rows = 0;
  for (const Block& r : ranges) rows += r.size();
  MatrixXd out(rows, m.cols());
  Index at = 0;
  for (const Block& r : ranges) {
    out.middleRows(at, r.size()) = m.middleRows(r.begin, r.size());
    at += r.size();
  }
  return out;
}

// Mean over folds ignoring NaN (a fold where a class never occurs).
double nan_mean(const std::vector<double>& v) {
  double sum = 0.0;
  int n = 0;
  for (double x : v)
    if (std::isfinite(x)) {
      sum += x;
      ++n;
    }
  return n ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

VectorXd nan_mean(const std::vector<VectorXd>& v) {
  if (v.empty()) return {};
  VectorXd out(v.front().size());
  for (Index i = 0; i < out.size(); ++i) {
    std::vector<double> column;
    for (const VectorXd& x : v)
      if (x.size() == out.size()) column.push_back(x(i));
    out(i) = nan_mean(column);
  }
  return out;
}

Scores mean_scores(const std::vector<const Scores*>& all) {
  Scores m;
  std::vector<double> nm, cr;
  std::vector<VectorXd> nmo, tp;
  for (const Scores* s : all) {
    m.samples += s->samples;
    m.correct += s->correct;
    nm.push_back(s->nmse);
    cr.push_back(s->classification_rate);
    if (s->nmse_per_output.size()) nmo.push_back(s->nmse_per_output);
    if (s->true_positive_rate.size()) tp.push_back(s->true_positive_rate);
  }
  m.nmse = nan_mean(nm);
  m.classification_rate = nan_mean(cr);
  m.nmse_per_output = nan_mean(nmo);
  m.true_positive_rate = nan_mean(tp);
  return m;
}

}  // namespace

std::vector<Block> contiguous_blocks(Index rows, int k) {
  if (k < 1 || k > rows)
    throw InvalidArgument(fmt::format("folds: {} must be in [1, {}] (rows)", k, rows));
  std::vector<Block> blocks;
  const Index base = rows / k, extra = rows % k;
  Index begin = 0;
  for (int b = 0; b < k; ++b) {
    const Index size = base + (b < extra ? 1 : 0);
    blocks.push_back({begin, begin + size});
    begin += size;
  }
  return blocks;
}

std::vector<Block> holdout_tail_blocks(Index rows, double train_fraction, int k) {
  if (k < 2) throw InvalidArgument(fmt::format("holdout_tail_blocks: folds = {} must be >= 2", k));
  const auto n_train = static_cast<Index>(train_fraction * static_cast<double>(rows));
  if (n_train < k - 1 || n_train >= rows)
    throw InvalidArgument(fmt::format("holdout_tail_blocks: {} samples cannot make {} blocks", rows, k));
  std::vector<Block> blocks;
  for (int b = 0; b + 1 < k; ++b) blocks.push_back({n_train * b / (k - 1), n_train * (b + 1) / (k - 1)});
  blocks.push_back({n_train, rows});
  return blocks;
}

Scores score(TaskKind task, const Eigen::Ref<const MatrixXd>& outputs,
             const Eigen::Ref<const MatrixXd>& targets) {
  Scores s;
  s.samples = targets.rows();
  if (s.samples == 0) return s;
  if (task == TaskKind::Regression) {
    s.nmse_per_output = nmse(outputs, targets);
    s.nmse = s.nmse_per_output.mean();
  } else {
    s.classification_rate = classification_rate(outputs, targets);  // checks the shapes
    for (Index t = 0; t < s.samples; ++t) s.correct += (outputs.row(t).array() == targets.row(t).array()).all();
    s.true_positive_rate = true_positive_rates(outputs, targets);
  }
  return s;
}

HarvestedSeries harvest_series(const Esn& esn, const MatrixXd& inputs, const MatrixXd& teacher, bool training) {
  HarvestOptions o;
  o.extended = true;
  o.training = training;
  HarvestedSeries s;
  s.z = harvest(esn, inputs, teacher, o);
  s.length = inputs.rows();
  return s;
}

CrossValidationResult cross_validate_series(const Esn& esn, const HarvestedSeries& train_states,
                                            const MatrixXd& train_targets_rr, const MatrixXd& eval_targets,
                                            const CrossValidationOptions& options,
                                            const HarvestedSeries* eval_states) {
  const ReservoirSpec& spec = esn.spec();
  const HarvestedSeries& scored = eval_states != nullptr ? *eval_states : train_states;
  const MatrixXd& Z = train_states.z;
  const Index rows = Z.rows();
  if (scored.z.rows() != rows || scored.z.cols() != Z.cols() || scored.length != train_states.length)
    throw InvalidArgument(fmt::format("eval states: {} x {} of length {}, the training states are {} x {} of length {}",
                                      scored.z.rows(), scored.z.cols(), scored.length, rows, Z.cols(),
                                      train_states.length));
  if (train_targets_rr.rows() != rows)
    throw InvalidArgument(fmt::format("train targets: {} reservoir-rate rows, the states have {}",
                                      train_targets_rr.rows(), rows));
  const Index warmup = std::min(spec.warmup, rows);
  if (options.folds < 2 || rows - warmup < options.folds)
    throw InvalidArgument(fmt::format("folds: {} folds need 2 or more and at most the {} rows after the warm-up",
                                      options.folds, rows - warmup));
  if (options.first_fold < 0 || options.first_fold >= options.folds)
    throw InvalidArgument(fmt::format("first fold: {} is outside [0, {})", options.first_fold, options.folds));

  // Blocks of the rows after the warm-up, at the reservoir rate.
  std::vector<Block> blocks = contiguous_blocks(rows - warmup, options.folds);
  for (Block& b : blocks) b.begin += warmup, b.end += warmup;
  std::vector<kernels::GramAccumulator> block_gram;
  block_gram.reserve(blocks.size());
  for (const Block& b : blocks) {
    kernels::GramAccumulator g(Z.cols(), train_targets_rr.cols());
    g.add(Z.middleRows(b.begin, b.size()), train_targets_rr.middleRows(b.begin, b.size()));
    block_gram.push_back(std::move(g));
  }

  // Scoring rows: reservoir rate, or the original rows each reservoir row stands for.
  const bool original = options.score_at_original_rate && spec.downsample > 1;
  const MatrixXd eval_rate = original ? MatrixXd() : downsample(spec, eval_targets);
  const MatrixXd& E = original ? eval_targets : eval_rate;
  if (original ? E.rows() != scored.length : E.rows() != rows)
    throw InvalidArgument(fmt::format("eval targets: {} rows, need {}", eval_targets.rows(), scored.length));
  const Index score_rows = E.rows();
  auto boundary = [&](Index k) {
    return original ? kernels::nearest_row_begin(k, spec.downsample, rows, score_rows) : std::min(k, score_rows);
  };
  auto to_score_rows = [&](Block b) { return Block{boundary(b.begin), boundary(b.end)}; };

  CrossValidationResult result;
  for (int k = options.first_fold; k < options.folds; ++k) {
    kernels::GramAccumulator sums;  // empty: the identity of merge
    for (int j = 0; j < options.folds; ++j)
      if (j != k) sums.merge(block_gram[static_cast<std::size_t>(j)]);
    Readout readout = solve_readout(esn, sums, options.lambda);
    MatrixXd P = readout.predict_rows(scored.z);
    if (original) P = upsample(spec, P, score_rows);

    FoldResult fold;
    fold.test = blocks[static_cast<std::size_t>(k)];
    fold.scored = to_score_rows(fold.test);
    std::vector<Block> train;
    for (int j = 0; j < options.folds; ++j)
      if (j != k) train.push_back(to_score_rows(blocks[static_cast<std::size_t>(j)]));
    fold.train = score(options.task, gather(P, train), gather(E, train));
    fold.test_scores = score(options.task, P.middleRows(fold.scored.begin, fold.scored.size()),
                             E.middleRows(fold.scored.begin, fold.scored.size()));
    if (k == options.folds - 1) {
      result.last_test_outputs = P.middleRows(fold.scored.begin, fold.scored.size());
      result.last_readout = std::move(readout);
    }
    result.folds.push_back(std::move(fold));
  }
  std::vector<const Scores*> trains, tests;
  for (const FoldResult& f : result.folds) {
    trains.push_back(&f.train);
    tests.push_back(&f.test_scores);
  }
  result.mean_train = mean_scores(trains);
  result.mean_test = mean_scores(tests);
  return result;
}

CrossValidationResult cross_validate(const Esn& esn, const MatrixXd& inputs,
                                     const MatrixXd& train_targets, const MatrixXd& eval_targets,
                                     const CrossValidationOptions& options) {
  const ReservoirSpec& spec = esn.spec();
  const Index T = inputs.rows(), n_o = esn.outputs();
  if (train_targets.rows() != T || train_targets.cols() != n_o)
    throw InvalidArgument(fmt::format("train_targets: shape {} x {}, need {} x {}",
                                      train_targets.rows(), train_targets.cols(), T, n_o));
  const MatrixXd& eval = eval_targets.size() ? eval_targets : train_targets;
  if (eval.rows() != T || eval.cols() != n_o)
    throw InvalidArgument(fmt::format("eval_targets: shape {} x {}, need {} x {}", eval.rows(),
                                      eval.cols(), T, n_o));
  // One harvest of the whole series (teacher-forced if needed), with state noise for the sums
  // and, when there is noise, once more without it for scoring.
  const MatrixXd teacher = esn.needs_teacher() ? train_targets : MatrixXd();
  const HarvestedSeries noisy = harvest_series(esn, inputs, teacher, true);
  const MatrixXd Y = downsample(spec, train_targets);
  if (spec.noise_variance > 0.0) {
    const HarvestedSeries clean = harvest_series(esn, inputs, teacher, false);
    return cross_validate_series(esn, noisy, Y, eval, options, &clean);
  }
  return cross_validate_series(esn, noisy, Y, eval, options);
}

}  // namespace rcnav::engine
