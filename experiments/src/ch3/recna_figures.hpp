#pragma once
// Figures of ch3.recna (thesis Figs 3.4-3.9), drawn from the runs of the plotted reservoir.
#include <filesystem>
#include <vector>

#include "behaviour_criterion.hpp"
#include "rcnav/experiments/result.hpp"
#include "rcnav/kernels/types.hpp"
#include "rcnav/sims/map.hpp"
#include "rcnav/sims/recording.hpp"

namespace rcnav::experiments::ch3 {

struct RecnaFigureData {
  const sims::MapSpec* train_map = nullptr;
  const sims::MapSpec* gen_map = nullptr;          // null: no S2 figure
  const sims::Recording* ee_teacher = nullptr;
  const sims::Recording* ts_teacher = nullptr;
  const sims::Recording* test_train = nullptr;     // closed loop in the training world
  const sims::Recording* test_gen = nullptr;       // closed loop in S2 (may be null)
  SwitchSchedule schedule;
  std::vector<double> unit_times;                  // Fig. 3.6: steps of the rows below
  MatrixXd unit_states;                            // T x k chosen units
  std::vector<Index> units;                        // their indices
  MatrixXd pcs;                                    // Fig. 3.7: T' x 3 projected states
  std::vector<bool> pcs_ts;                        // selector of each row
  std::vector<double> teacher_turn, network_turn;  // Fig. 3.9 (EE)
  Index reservoir_size = 0;
};

// Writes the SVG files into `dir` and returns their list.
std::vector<Figure> write_recna_figures(const RecnaFigureData& d, const std::filesystem::path& dir);

}  // namespace rcnav::experiments::ch3
