#include "common/classification_task.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "rcnav/engine/classification.hpp"
#include "rcnav/engine/esn.hpp"
#include "rcnav/engine/grid_search.hpp"
#include "rcnav/kernels/error.hpp"

namespace rcnav::experiments {

Relabel parse_relabel(const std::string& text) {
  if (text == "none") return Relabel::None;
  if (text == "events") return Relabel::Events;
  if (text == "classes") return Relabel::Classes;
  throw InvalidArgument("targets.relabel: '" + text + "' is not one of none, events, classes");
}

ClassData make_class_data(MatrixXd inputs, const std::vector<int>& class_index, std::vector<int> labels,
                          Relabel relabel) {
  if (labels.empty()) throw InvalidArgument("the map defines no classes (no [[event]] or [[location]])");
  if (static_cast<Index>(class_index.size()) != inputs.rows())
    throw InvalidArgument("labels and inputs differ in length");
  ClassData d;
  d.inputs = std::move(inputs);
  d.eval = engine::one_vs_all(class_index, static_cast<Index>(labels.size()));
  if (relabel != Relabel::None) {
    for (Index c = 0; c < d.eval.cols(); ++c)
      if ((d.eval.col(c).array() > 0).count() == 0)
        throw InvalidArgument("label " + std::to_string(labels[static_cast<std::size_t>(c)]) +
                              " never occurs in the data, so it cannot be relabelled; use more data.steps");
    d.train = relabel == Relabel::Events ? engine::fisher_relabel_events(d.eval) : engine::fisher_relabel(d.eval);
  } else {
    d.train = d.eval;
  }
  d.labels = std::move(labels);
  return d;
}

nlohmann::json steps_per_class(const ClassData& data) {
  nlohmann::json counts = nlohmann::json::object();
  for (std::size_t k = 0; k < data.labels.size(); ++k)
    counts[std::to_string(data.labels[k])] = (data.eval.col(static_cast<Index>(k)).array() > 0).count();
  return counts;
}

ClassificationOutcome percent_outcome(engine::CrossValidationResult result) {
  ClassificationOutcome out;
  const Index classes = result.folds.empty() ? 0 : result.folds.front().test_scores.true_positive_rate.size();
  std::vector<std::vector<double>> tp(static_cast<std::size_t>(classes));
  double train_sum = 0.0, test_sum = 0.0;
  for (const engine::FoldResult& r : result.folds) {
    FoldScore f;
    f.test = r.scored;
    const auto& train = r.train;
    f.train_cr = train.samples > 0 ? 100.0 * static_cast<double>(train.correct) / static_cast<double>(train.samples) : NAN;
    f.test_cr = r.test_scores.samples > 0 ? 100.0 * r.test_scores.classification_rate : NAN;
    f.test_tp = 100.0 * r.test_scores.true_positive_rate;
    for (Index c = 0; c < classes; ++c) tp[static_cast<std::size_t>(c)].push_back(f.test_tp(c));
    train_sum += f.train_cr;
    test_sum += f.test_cr;
    out.folds.push_back(std::move(f));
  }
  const double n = static_cast<double>(out.folds.size());
  out.train_cr = train_sum / n;
  out.test_cr = test_sum / n;
  out.test_tp = VectorXd::Constant(classes, NAN);
  for (Index c = 0; c < classes; ++c) out.test_tp(c) = engine::make_statistic(tp[static_cast<std::size_t>(c)]).mean;
  out.last_outputs = std::move(result.last_test_outputs);
  out.last_readout = std::move(result.last_readout);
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

ClassificationOutcome run_classification(const engine::ReservoirSpec& spec, const ClassData& data, int folds,
                                         int first_fold) {
  const auto esn = engine::Esn::generate(spec, data.inputs.cols(), data.eval.cols());
  const engine::HarvestedSeries s = engine::harvest_series(esn, data.inputs);
  const MatrixXd targets_rr = engine::downsample(spec, data.train);
  engine::CrossValidationOptions o;
  o.folds = folds;
  o.first_fold = first_fold;
  o.task = engine::TaskKind::Classification;
  return percent_outcome(engine::cross_validate_series(esn, s, targets_rr, data.eval, o));
}

void add_tp_rows(ExperimentResult& res, const std::string& experiment, const std::vector<VectorXd>& per_reservoir_tp,
                 const std::vector<int>& labels, const std::string& prefix, const std::string& suffix,
                 const std::vector<double>& thesis_tp, const Config& config, const std::string& why) {
  for (std::size_t k = 0; k < labels.size(); ++k) {
    std::vector<double> tp;
    for (const auto& v : per_reservoir_tp) tp.push_back(v(static_cast<Index>(k)));
    auto row = make_row(experiment, prefix + std::to_string(labels[k]) + suffix, "%", make_statistic(tp), config, "");
    if (k < thesis_tp.size()) row.thesis = thesis_tp[k];
    note_if_notable(row, why);
    res.rows.push_back(row);
  }
}

BlockProtocol block_protocol(const Config& config, int reservoirs) {
  BlockProtocol b;
  b.folds = static_cast<int>(config.integer_in("protocol.folds", 2, 1000));
  b.first_fold = config.boolean("protocol.cross_validate") ? 0 : b.folds - 1;
  if (b.first_fold > 0)
    b.cv_reservoirs = static_cast<int>(std::min<std::int64_t>(config.integer_in("protocol.cv_reservoirs", 0, 1000), reservoirs));
  return b;
}

LeakComparison compare_leak(const engine::ReservoirSpec& with_leak, const ClassData& data, const BlockProtocol& blocks,
                            int reservoirs, std::uint64_t seed, Progress* progress) {
  const int cv_reservoirs = blocks.cv_reservoirs;
  auto plain_spec = with_leak;
  plain_spec.leak = 1.0;
  plain_spec.pools.clear();
  const auto n = static_cast<std::size_t>(reservoirs);
  LeakComparison out;
  out.plain.resize(n);
  out.leak.resize(n);
  out.cv.resize(static_cast<std::size_t>(cv_reservoirs));
  out.cv_tp.resize(static_cast<std::size_t>(cv_reservoirs));
  for_each_reservoir(2 * reservoirs, progress, [&](int task) {
    const int r = task / 2;
    const bool leaky = task % 2 == 1, all_blocks = leaky && r < cv_reservoirs;
    auto spec = leaky ? with_leak : plain_spec;
    spec.seed = reservoir_seed(seed, r);
    auto o = run_classification(spec, data, blocks.folds, all_blocks ? 0 : blocks.first_fold);
    if (all_blocks) {
      out.cv[static_cast<std::size_t>(r)] = o.test_cr;
      out.cv_tp[static_cast<std::size_t>(r)] = o.test_tp;
      o = last_fold_only(std::move(o));
    }
    (leaky ? out.leak : out.plain)[static_cast<std::size_t>(r)] = std::move(o);
  });
  return out;
}

std::vector<int> predicted_labels(const MatrixXd& outputs, const std::vector<int>& labels) {
  const auto idx = engine::labels_from_one_vs_all(outputs);
  std::vector<int> out(idx.size(), 0);
  for (std::size_t t = 0; t < idx.size(); ++t)
    if (idx[t] >= 0) out[t] = labels[static_cast<std::size_t>(idx[t])];
  return out;
}

std::vector<long> steps_to_label_change(const std::vector<int>& labels) {
  const long size = static_cast<long>(labels.size()), far = 2 * size + 2;
  std::vector<long> d(labels.size(), far);
  long last = -far;  // the latest change at or before t
  for (long t = 0; t < size; ++t) {
    if (t > 0 && labels[static_cast<std::size_t>(t)] != labels[static_cast<std::size_t>(t - 1)]) last = t;
    d[static_cast<std::size_t>(t)] = t - last;
  }
  long next = size + far;  // the earliest change after t
  for (long t = size - 1; t >= 0; --t) {
    d[static_cast<std::size_t>(t)] = std::min(d[static_cast<std::size_t>(t)], next - t);
    if (t > 0 && labels[static_cast<std::size_t>(t)] != labels[static_cast<std::size_t>(t - 1)]) next = t;
  }
  return d;
}

std::vector<int> true_labels(const MatrixXd& eval, const std::vector<int>& labels, Index begin, Index end) {
  return predicted_labels(eval.middleRows(begin, end - begin), labels);
}

Statistic add_cr_rows(ExperimentResult& res, const std::string& experiment, const std::vector<ClassificationOutcome>& outcomes,
                 const std::string& tag, const Config& config, const std::string& key, const std::string& why) {
  std::vector<double> train, test;
  for (const auto& o : outcomes) train.push_back(o.train_cr), test.push_back(o.test_cr);
  const auto thesis = [&](const char* field) { return key.empty() ? std::string() : "thesis." + std::string(field) + key; };
  auto row = make_row(experiment, "train CR (" + tag + ")", "%", make_statistic(train), config, thesis("train_cr_"));
  note_if_notable(row, why);
  res.rows.push_back(row);
  row = make_row(experiment, "test CR (" + tag + ")", "%", make_statistic(test), config, thesis("test_cr_"), thesis("test_std_"));
  note_if_notable(row, why);
  res.rows.push_back(row);
  return make_statistic(test);
}

}  // namespace rcnav::experiments
