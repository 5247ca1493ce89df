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

// The part of [begin, end) at or after `first` (rows before it are warm-up).
Block clip(Block b, Index first) {
  b.begin = std::clamp(b.begin, first, std::max(first, b.end));
  b.end = std::max(b.begin, b.end);
  return b;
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

Scores score(TaskKind task, const Eigen::Ref<const MatrixXd>& outputs,
             const Eigen::Ref<const MatrixXd>& targets) {
  Scores s;
  s.samples = targets.rows();
  if (s.samples == 0) return s;
  if (task == TaskKind::Regression) {
    s.nmse_per_output = nmse(outputs, targets);
    s.nmse = s.nmse_per_output.mean();
  } else {
    s.classification_rate = classification_rate(outputs, targets);
    s.true_positive_rate = true_positive_rates(outputs, targets);
  }
  return s;
}

CrossValidationResult cross_validate(const Esn& esn, const MatrixXd& inputs,
                                     const MatrixXd& train_targets, const MatrixXd& eval_targets,
                                     const CrossValidationOptions& options) {
  const ReservoirSpec& spec = esn.spec();
  const Index T = inputs.rows(), n_o = esn.outputs();
  if (options.folds < 2)
    throw InvalidArgument(fmt::format("folds: {} must be >= 2", options.folds));
  if (train_targets.rows() != T || train_targets.cols() != n_o)
    throw InvalidArgument(fmt::format("train_targets: shape {} x {}, need {} x {}",
                                      train_targets.rows(), train_targets.cols(), T, n_o));
  const MatrixXd& eval = eval_targets.size() ? eval_targets : train_targets;
  if (eval.rows() != T || eval.cols() != n_o)
    throw InvalidArgument(fmt::format("eval_targets: shape {} x {}, need {} x {}", eval.rows(),
                                      eval.cols(), T, n_o));

  // One harvest of the whole series at the reservoir rate (teacher-forced if needed).
  const MatrixXd U = downsample(spec, inputs);
  const MatrixXd Y = downsample(spec, train_targets);
  const Index rows = U.rows();
  HarvestOptions h;
  h.extended = true;
  h.inputs_downsampled = true;
  const MatrixXd teacher = esn.needs_teacher() ? Y : MatrixXd();
  h.training = true;
  const MatrixXd Z_train = harvest(esn, U, teacher, h);
  MatrixXd Z_noise_free;
  if (spec.noise_variance > 0.0) {
    h.training = false;
    Z_noise_free = harvest(esn, U, teacher, h);
  }
  const MatrixXd& Z_eval = spec.noise_variance > 0.0 ? Z_noise_free : Z_train;

  const std::vector<Block> blocks = contiguous_blocks(rows, options.folds);
  const Index warmup = std::min(spec.warmup, rows);
  const ReadoutLayout layout = esn.layout();
  std::vector<TrainingSums> block_sums;
  for (const Block& b : blocks) {
    TrainingSums s{kernels::GramAccumulator(layout.features(), n_o), VectorXd::Zero(n_o)};
    const Block r = clip(b, warmup);
    if (r.size() > 0) {
      s.gram.add(Z_train.middleRows(r.begin, r.size()), Y.middleRows(r.begin, r.size()));
      s.target_sum = Y.middleRows(r.begin, r.size()).colwise().sum().transpose();
    }
    block_sums.push_back(std::move(s));
  }

  // Scoring rows: reservoir rate, or the original rows each reservoir row stands for.
  const bool original = options.score_at_original_rate && spec.downsample > 1;
  const Index d = original ? spec.downsample : 1;
  const MatrixXd eval_rate = original ? MatrixXd() : downsample(spec, eval);
  const MatrixXd& E = original ? eval : eval_rate;
  const Index score_rows = E.rows();
  // Reservoir rows [a, b) stand for the original rows upsample() gives them.
  const Index rows_rr = Z_eval.rows();
  auto boundary = [&](Index k) {
    return original ? kernels::nearest_row_begin(k, static_cast<int>(d), rows_rr, score_rows) : std::min(k, score_rows);
  };
  auto to_score_rows = [&](Block b) { return Block{boundary(b.begin), boundary(b.end)}; };
  const Index score_warmup = boundary(std::min<Index>(warmup, rows_rr));

  CrossValidationResult result;
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    TrainingSums sums{kernels::GramAccumulator(layout.features(), n_o), VectorXd::Zero(n_o)};
    for (std::size_t j = 0; j < blocks.size(); ++j)
      if (j != k) sums.merge(block_sums[j]);
    const Readout readout = solve_readout(esn, sums, options.lambda);
    MatrixXd P = readout.predict_rows(Z_eval);
    if (original) P = upsample(spec, P, score_rows);

    const Block test = clip(to_score_rows(blocks[k]), score_warmup);
    std::vector<Block> train;
    for (std::size_t j = 0; j < blocks.size(); ++j)
      if (j != k) train.push_back(clip(to_score_rows(blocks[j]), score_warmup));
    FoldResult fold;
    fold.test = blocks[k];
    fold.train = score(options.task, gather(P, train), gather(E, train));
    fold.test_scores = score(options.task, P.middleRows(test.begin, test.size()),
                             E.middleRows(test.begin, test.size()));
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

}  // namespace rcnav::engine
