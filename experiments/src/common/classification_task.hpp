#pragma once
// A classification dataset of chapter 4 (events, locations, rooms) and one random reservoir's
// run on it: generate the reservoir, harvest once, train and score the folds; the leak
// comparison of Table 4.7 over many reservoirs.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/protocol.hpp"
#include "rcnav/engine/cross_validation.hpp"
#include "rcnav/engine/reservoir_spec.hpp"
#include "rcnav/kernels/types.hpp"

namespace rcnav::experiments {

// One scored fold in the tables' units (percent).
struct FoldScore {
  engine::Block test;        // original-rate rows tested
  double train_cr = 0.0;     // percent, training rows (original rate)
  double test_cr = 0.0;      // percent
  VectorXd test_tp;          // percent per class, NaN where the fold has no positive row
};

// engine::cross_validate_series's classification result in percent, as the chapter 4 tables
// report it: per fold, and means over the folds scored.
struct ClassificationOutcome {
  std::vector<FoldScore> folds;
  double train_cr = 0.0, test_cr = 0.0;   // means over folds, percent
  VectorXd test_tp;                       // NaN-skipping means over folds, percent
  MatrixXd last_outputs;                  // g(y) at the original rate, test rows of the last fold
  engine::Readout last_readout;           // readout of the last fold
};
ClassificationOutcome percent_outcome(engine::CrossValidationResult result);

// The outcome of the last fold alone, as scoring folds - 1 .. folds - 1 gives it: a
// cross-validated outcome also holds the train-then-test split's result.
ClassificationOutcome last_fold_only(ClassificationOutcome all);

// How the +-1 one-vs-all training targets are relabelled (Sec. 2.7).
enum class Relabel {
  None,    // plain +-1
  Events,  // (2.24): rows may be "no event" (all -1); used for event detection
  Classes, // (2.23): every row has a class
};
Relabel parse_relabel(const std::string& text);  // "none" | "events" | "classes"

struct ClassData {
  MatrixXd inputs;          // T x n_i, original rate
  MatrixXd eval;            // T x n_o, +-1 one-vs-all
  MatrixXd train;           // T x n_o, relabelled training targets (original rate)
  std::vector<int> labels;  // class label value of each output column
};

// Steps of each class in the data, as {"<label>": count} (the details of a run).
nlohmann::json steps_per_class(const ClassData& data);

// Builds the targets from per-step class indices (-1 = no class). Relabelling needs every
// class to occur: otherwise InvalidArgument naming the label and suggesting longer data.
ClassData make_class_data(MatrixXd inputs, const std::vector<int>& class_index, std::vector<int> labels,
                          Relabel relabel);

// Generates the reservoir of `spec` (its seed set by the caller), harvests the inputs once,
// downsamples the training targets with the spec's rule, and scores folds first..folds-1 of
// engine::cross_validate_series (blocks of the rows after the warm-up, outputs upsampled to
// the original rate and scored there).
ClassificationOutcome run_classification(const engine::ReservoirSpec& spec, const ClassData& data, int folds,
                                         int first_fold);

// Appends one row "<prefix><label><suffix>" per class to `res`: the per-class test TP rate
// (2.27) over reservoirs (`per_reservoir_tp`: one VectorXd of percent per class each; NaN
// entries, classes a test block did not visit, are skipped), with thesis_tp[k] as the thesis
// value where given, noted with `why` where it differs notably.
void add_tp_rows(ExperimentResult& res, const std::string& experiment, const std::vector<VectorXd>& per_reservoir_tp,
                 const std::vector<int>& labels, const std::string& prefix, const std::string& suffix,
                 const std::vector<double>& thesis_tp, const Config& config, const std::string& why);

// The block protocol of the location and room experiments (the thesis gives no split):
// protocol.folds (>= 2) contiguous blocks; protocol.cross_validate = true scores every block,
// else only the last one, held out after training on the others; in that case the first
// protocol.cv_reservoirs reservoirs (at most `reservoirs`) are also scored on every block.
struct BlockProtocol {
  int folds = 8;
  int first_fold = 7;     // folds scored: first_fold .. folds - 1
  int cv_reservoirs = 0;  // 0 when first_fold == 0 (everything is cross-validated already)
};
BlockProtocol block_protocol(const Config& config, int reservoirs);

// The leak comparison of Table 4.7. Per random reservoir r (seed reservoir_seed(seed, r)), the
// same random weights are run with the leak of `with_leak` (a scalar rate or neural pools) and
// with no leak at all (alpha = 1, no pools: "resampling only"), on the folds of `blocks`. The
// leak runs of the first blocks.cv_reservoirs reservoirs are also scored on every block: their
// all-block test CR goes to `cv` (and their per-class TP rates to `cv_tp`), their outcome is
// still the held-out one (last_fold_only).
// Parallel over reservoirs; the result does not depend on the schedule.
struct LeakComparison {
  std::vector<ClassificationOutcome> plain, leak;  // one per reservoir
  std::vector<double> cv;                          // percent, one per cross-validated reservoir
  std::vector<VectorXd> cv_tp;                     // percent per class, one per cross-validated reservoir
};
LeakComparison compare_leak(const engine::ReservoirSpec& with_leak, const ClassData& data, const BlockProtocol& blocks,
                            int reservoirs, std::uint64_t seed, Progress* progress);

// Predicted label value per step from +-1 outputs (0 where no output wins).
std::vector<int> predicted_labels(const MatrixXd& outputs, const std::vector<int>& labels);
// Distance |s - t| in steps from every step s to the nearest change of `labels`, a change at t
// meaning labels[t] != labels[t - 1]; larger than labels.size() everywhere when the labels
// never change.
std::vector<long> steps_to_label_change(const std::vector<int>& labels);
// True label value per step of a row range of the eval targets.
std::vector<int> true_labels(const MatrixXd& eval, const std::vector<int>& labels, Index begin, Index end);

// Appends the rows "train CR (<tag>)" and "test CR (<tag>)" (means over `outcomes`, one per
// reservoir) to `res`, each noted with `why` where it differs notably from the thesis value of
// thesis.train_cr_<key>, thesis.test_cr_<key> +- thesis.test_std_<key> (no key: no thesis
// value). Returns the test CR statistic.
Statistic add_cr_rows(ExperimentResult& res, const std::string& experiment, const std::vector<ClassificationOutcome>& outcomes,
                 const std::string& tag, const Config& config, const std::string& key, const std::string& why);

}  // namespace rcnav::experiments
