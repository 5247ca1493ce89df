#pragma once
// The inverse model of chapter 6 (Fig. 6.3(b), Table 6.1): the pose is an external input, the
// sensor nodes are teacher-forced while training and self-predicting (free) while the map is
// generated along the recorded test poses. Data are decimated (Sec. 6.3.1).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ch6/ch6_common.hpp"
#include "rcnav/engine/reservoir_spec.hpp"
#include "rcnav/experiments/experiment.hpp"
#include "rcnav/kernels/types.hpp"

namespace rcnav::experiments::ch6 {

// Data of one recorded run at the reservoir rate: normalised pose (always decimated: a filtered
// heading would smear its wrap-around), distance readings and colour codes (when recorded),
// downsampled as spec.downsample_mode says (decimation for the maps, Sec. 6.3.1), and the
// world poses.
struct MapData {
  MatrixXd pose;       // T x 3 normalised
  MatrixXd distance;   // T x n
  MatrixXd colour;     // T x n or empty
  MatrixXd world;      // T x 3 (x, y, heading in radians)
};
MapData map_data(const Config& config, const sims::MapSpec& map, std::uint64_t seed,
                 const engine::ReservoirSpec& spec, Index rows, bool colour);

// Trains the inverse model (inputs: pose; nodes: `nodes` columns) on rows [0, train) and
// generates the nodes in free run over rows [train, train + test), starting from the
// situated state at the end of training. Returns the generated test rows (test x n_o).
MatrixXd generate_inverse(const engine::ReservoirSpec& spec, const MatrixXd& pose, const MatrixXd& nodes,
                          const Split& split);

}  // namespace rcnav::experiments::ch6
