#include "ch4/classification_task.hpp"

#include <string>

#include "rcnav/engine/classification.hpp"
#include "rcnav/engine/esn.hpp"
#include "rcnav/kernels/error.hpp"

namespace rcnav::experiments::ch4 {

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

ClassificationOutcome run_classification(const engine::ReservoirSpec& spec, const ClassData& data, int folds,
                                         int first_fold) {
  const auto esn = engine::Esn::generate(spec, data.inputs.cols(), data.eval.cols());
  const StateSeries s = harvest_series(esn, data.inputs);
  const MatrixXd targets_rr = engine::downsample(spec, data.train);
  return classify_folds(esn, s, targets_rr, data.eval, folds, first_fold);
}

std::vector<int> predicted_labels(const MatrixXd& outputs, const std::vector<int>& labels) {
  const auto idx = engine::labels_from_one_vs_all(outputs);
  std::vector<int> out(idx.size(), 0);
  for (std::size_t t = 0; t < idx.size(); ++t)
    if (idx[t] >= 0) out[t] = labels[static_cast<std::size_t>(idx[t])];
  return out;
}

std::vector<int> true_labels(const MatrixXd& eval, const std::vector<int>& labels, Index begin, Index end) {
  return predicted_labels(eval.middleRows(begin, end - begin), labels);
}

Stat add_cr_rows(ExperimentResult& res, const std::string& experiment, const std::vector<ClassificationOutcome>& outcomes,
                 const std::string& tag, const Config& config, const std::string& key, const std::string& why) {
  std::vector<double> train, test;
  for (const auto& o : outcomes) train.push_back(o.train_cr), test.push_back(o.test_cr);
  const auto thesis = [&](const char* field) { return key.empty() ? std::string() : "thesis." + std::string(field) + key; };
  auto row = make_row(experiment, "train CR (" + tag + ")", "%", stat_of(train), config, thesis("train_cr_"));
  note_if_notable(row, why);
  res.rows.push_back(row);
  row = make_row(experiment, "test CR (" + tag + ")", "%", stat_of(test), config, thesis("test_cr_"), thesis("test_std_"));
  note_if_notable(row, why);
  res.rows.push_back(row);
  return stat_of(test);
}

}  // namespace rcnav::experiments::ch4
