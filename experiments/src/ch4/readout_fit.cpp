#include "ch4/readout_fit.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "rcnav/engine/metrics.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/resample.hpp"

namespace rcnav::experiments::ch4 {

StateSeries harvest_series(const engine::Esn& esn, const MatrixXd& inputs, const MatrixXd& teacher, bool training) {
  engine::HarvestOptions o;
  o.extended = true;
  o.training = training;
  StateSeries s;
  s.z = engine::harvest(esn, inputs, teacher, o);
  s.length = inputs.rows();
  s.dt = esn.spec().downsample;
  return s;
}

engine::Readout solve_readout_from(const engine::Esn& esn, const kernels::GramAccumulator& gram) {
  const engine::ReadoutLayout layout = esn.layout();
  kernels::RidgeOptions ro;
  ro.lambda = esn.spec().ridge;
  if (layout.parts.bias) ro.unpenalized = {layout.bias_offset()};
  engine::Readout r;
  r.weights = kernels::ridge_solve(gram, ro).transpose();
  r.layout = layout;
  r.function = esn.spec().output_function;
  r.threshold = esn.spec().threshold;
  return r;
}

MatrixXd outputs_at_original_rate(const engine::Esn& esn, const engine::Readout& readout, const StateSeries& s) {
  (void)esn;
  return kernels::upsample_nearest(readout.predict_rows(s.z), s.dt, s.length);
}

RowRange original_rows(const StateSeries& s, Index rb, Index re) {
  const Index rows = s.z.rows();
  return {kernels::nearest_row_begin(rb, s.dt, rows, s.length), kernels::nearest_row_begin(re, s.dt, rows, s.length)};
}

namespace {

// Contiguous blocks of [0, rows): the first (rows mod k) hold one row more.
std::vector<RowRange> blocks_of(Index rows, int k) {
  std::vector<RowRange> b;
  const Index base = rows / k, extra = rows % k;
  Index at = 0;
  for (int i = 0; i < k; ++i) {
    const Index n = base + (i < extra ? 1 : 0);
    b.push_back({at, at + n});
    at += n;
  }
  return b;
}

double percent_cr(const MatrixXd& out, const MatrixXd& eval, RowRange r) {
  if (r.size() <= 0) return NAN;
  return 100.0 * engine::classification_rate(out.middleRows(r.begin, r.size()), eval.middleRows(r.begin, r.size()));
}

}  // namespace

ClassificationOutcome classify_folds(const engine::Esn& esn, const StateSeries& s, const MatrixXd& targets_rr,
                                     const MatrixXd& eval, int folds, int first_fold) {
  const Index rows = s.z.rows();
  const Index warm = std::min<Index>(esn.spec().warmup, rows);
  if (targets_rr.rows() != rows) throw InvalidArgument("targets: reservoir-rate rows differ from the states");
  if (eval.rows() != s.length) throw InvalidArgument("eval targets: rows differ from the input length");
  if (folds < 1 || rows - warm < folds)
    throw InvalidArgument("protocol.folds: " + std::to_string(folds) + " folds need at least as many rows after the warm-up (" +
                          std::to_string(rows - warm) + ")");
  if (first_fold < 0 || first_fold >= folds) throw InvalidArgument("first fold outside [0, folds)");
  const auto blocks = blocks_of(rows - warm, folds);
  std::vector<kernels::GramAccumulator> grams;
  grams.reserve(blocks.size());
  for (const auto& b : blocks) {
    kernels::GramAccumulator g(s.z.cols(), targets_rr.cols());
    g.add(s.z.middleRows(warm + b.begin, b.size()), targets_rr.middleRows(warm + b.begin, b.size()));
    grams.push_back(std::move(g));
  }
  ClassificationOutcome out;
  std::vector<std::vector<double>> tp(static_cast<std::size_t>(eval.cols()));
  double train_sum = 0.0, test_sum = 0.0;
  for (int k = first_fold; k < folds; ++k) {
    kernels::GramAccumulator g;
    for (int j = 0; j < folds; ++j)
      if (j != k) g.merge(grams[static_cast<std::size_t>(j)]);
    if (folds == 1) g = grams[0];
    engine::Readout readout = solve_readout_from(esn, g);
    const MatrixXd y = outputs_at_original_rate(esn, readout, s);
    const auto& b = blocks[static_cast<std::size_t>(k)];
    FoldScore f;
    f.test = original_rows(s, warm + b.begin, warm + b.end);
    f.test_cr = percent_cr(y, eval, f.test);
    // Training rows: everything after the warm-up except the test block.
    const RowRange all = original_rows(s, warm, rows);
    Index correct = 0, total = 0;
    for (Index t = all.begin; t < all.end; ++t) {
      if (folds > 1 && t >= f.test.begin && t < f.test.end) continue;
      ++total;
      if ((y.row(t).array() == eval.row(t).array()).all()) ++correct;
    }
    f.train_cr = total > 0 ? 100.0 * static_cast<double>(correct) / static_cast<double>(total) : NAN;
    f.test_tp = 100.0 * engine::true_positive_rates(y.middleRows(f.test.begin, f.test.size()),
                                                    eval.middleRows(f.test.begin, f.test.size()));
    for (Index c = 0; c < eval.cols(); ++c) tp[static_cast<std::size_t>(c)].push_back(f.test_tp(c));
    train_sum += f.train_cr;
    test_sum += f.test_cr;
    if (k == folds - 1) {
      out.last_outputs = y.middleRows(f.test.begin, f.test.size());
      out.last_readout = std::move(readout);
    }
    out.folds.push_back(std::move(f));
  }
  const double n = static_cast<double>(out.folds.size());
  out.train_cr = train_sum / n;
  out.test_cr = test_sum / n;
  out.test_tp = VectorXd::Constant(eval.cols(), NAN);
  for (Index c = 0; c < eval.cols(); ++c) {
    double sum = 0.0;
    int m = 0;
    for (double v : tp[static_cast<std::size_t>(c)])
      if (std::isfinite(v)) sum += v, ++m;
    if (m > 0) out.test_tp(c) = sum / m;
  }
  return out;
}

ClassificationOutcome last_fold_only(ClassificationOutcome all) {
  if (all.folds.empty()) throw InvalidArgument("last_fold_only: the outcome has no fold");
  FoldScore last = std::move(all.folds.back());
  all.train_cr = last.train_cr;
  all.test_cr = last.test_cr;
  all.test_tp = last.test_tp;
  all.folds = {std::move(last)};
  return all;  // last_outputs and last_readout already belong to the last fold
}

}  // namespace rcnav::experiments::ch4
