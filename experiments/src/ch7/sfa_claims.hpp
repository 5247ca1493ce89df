#pragma once
// The place-cell measures and claim checks of ch7.sfa.S6 / S6dyn, apart from the experiment so
// a test can feed them.
#include <string>
#include <vector>

#include "rcnav/experiments/result.hpp"
#include "rcnav/kernels/types.hpp"

namespace rcnav::experiments::ch7 {

// Spatial sparsity of every unit (column of `activations`, rows = time steps; cells[t] the
// decoder cell of row t, in [0, n_cells)), measured the same way for SFA and ICA units so that
// neither wins by its scale, sign or offset (docs/ch7.md): the unit's mean activation per visited
// cell, turned so that its larger pole is positive, rectified at 0 (the unit's training mean for
// both SFA and ICA outputs) and divided by its peak; then the Treves-Rolls sparsity
// a = (sum_c p_c r_c)^2 / sum_c p_c r_c^2 with p_c the share of rows in cell c. a is in (0, 1]:
// 1 / (number of cells) for a unit active in one cell, 1 for one equally active everywhere (and
// for a unit with no positive cell).
VectorXd spatial_sparsity(const Eigen::Ref<const MatrixXd>& activations, const std::vector<Index>& cells, Index n_cells);

// "ICA units are more place-selective than SFA units": per reservoir the median spatial sparsity
// of its ICA and of its SFA units; passes when the mean over reservoirs is smaller for ICA.
Claim selectivity_claim(const std::string& env, const std::vector<double>& ica_sparsity,
                        const std::vector<double>& sfa_sparsity);

// Share of the better chance baseline that the ICA decoder's error must stay below.
inline constexpr double kLocaliseShare = 0.5;

// Chance baselines of one run's test rows (mean errors over reservoirs, d.u.).
struct ChanceErrors {
  double prior_only = 0.0;     // the decoder with no activity
  double shuffled = 0.0;       // the decoder on time-shuffled activity
  double mean_position = 0.0;  // a constant guess at the mean training position
};

// "the ICA place cells localise the robot": the mean test error (over reservoirs) of the ICA
// decoder against the chance baselines of the same run. Passes when the error is below
// kLocaliseShare times the smallest baseline.
Claim localisation_claim(const std::string& env, double ica_error, const ChanceErrors& chance);

}  // namespace rcnav::experiments::ch7
