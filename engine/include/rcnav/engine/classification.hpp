#pragma once
// One-vs-all classification with a linear readout (thesis Section 2.7): +-1 targets from
// integer labels, winner-take-all post-processing (2.21), thresholded WTA (2.22) and Fisher
// relabelling of unbalanced targets (2.23), (2.24).
//
// Rows are time steps, columns classes, as everywhere in rcnav.
#include <vector>

#include "rcnav/engine/reservoir_spec.hpp"
#include "rcnav/kernels/types.hpp"

namespace rcnav::engine {

// Label of "no event / no class": the row's targets are all -1.
inline constexpr int kNoClass = -1;

// labels[t] in {-1, 0, ..., n_classes - 1} -> T x n_classes matrix, +1 in the label's column,
// -1 elsewhere (all -1 for kNoClass). Other labels -> InvalidArgument naming the row.
MatrixXd one_vs_all(const std::vector<int>& labels, Index n_classes);

// Inverse: per row the column holding +1 if exactly one does, else kNoClass.
std::vector<int> labels_from_one_vs_all(const Eigen::Ref<const MatrixXd>& targets);

// (2.21): +1 for the output strictly greater than every other output of its row, -1 for the
// rest. A tie for the maximum (or a NaN) gives a row of -1 (no strict winner).
MatrixXd winner_take_all(const Eigen::Ref<const MatrixXd>& y);

// (2.22): as WTA, and the winner must also exceed theta; otherwise the row is all -1.
MatrixXd thresholded_winner_take_all(const Eigen::Ref<const MatrixXd>& y, double theta);

// Applies g: identity, (2.21) or (2.22) with theta.
MatrixXd apply_output_function(const Eigen::Ref<const MatrixXd>& y, OutputFunction g,
                               double theta = 0.0);

// Fisher relabelling (2.23) of +-1 one-vs-all targets, per class i with P_i positives and N_i
// negatives: +1 -> (P_i + N_i) / P_i, -1 -> -(P_i + N_i) / N_i. A class without positives or
// without negatives -> InvalidArgument naming the class.
MatrixXd fisher_relabel(const Eigen::Ref<const MatrixXd>& targets);

// Event form (2.24), for tasks where rows may be all -1: +1 -> (sum_k P_k) / P_i,
// -1 -> -(sum_k P_k) / (sum_{k != i} P_k). Needs P_i > 0 and sum_{k != i} P_k > 0.
MatrixXd fisher_relabel_events(const Eigen::Ref<const MatrixXd>& targets);

}  // namespace rcnav::engine
