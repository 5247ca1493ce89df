#pragma once
// Saving and loading models as a folder of files that numpy can read (docs/engine.md):
//
//   spec.json     the ReservoirSpec (same keys as the TOML config), plus spec.toml
//   model.json    format version, sizes n_r / n_i / n_o, rcnav version, trained or not
//   W.npy | W.mtx reservoir matrix, dense .npy or Matrix Market coordinate (sparse models)
//   Win.npy       n_r x n_i (absent without inputs)
//   Wfb.npy       n_r x n_o (absent without feedback)
//   bias.npy      n_r (absent without bias)
//   leak.npy      1 or n_r leak rates
//   Wout.npy      n_z x n_o readout weights, (features, outputs) like `rcnav train` writes:
//                 Y = Z @ Wout (absent when untrained; format 1 stored n_o x n_z)
//   readout.json  parts of z, output function, threshold (absent when untrained)
//
// Every file is written atomically; weights are stored as float64 whatever the precision,
// so a loaded model predicts exactly as the saved one.
#include <filesystem>

#include <Eigen/SparseCore>

#include "rcnav/engine/esn.hpp"
#include "rcnav/kernels/types.hpp"

namespace rcnav::engine {

// 2: Wout.npy is (features, outputs). Format 1 folders ((outputs, features)) still load.
inline constexpr int kModelFormatVersion = 2;

// Writes the model into `folder` (created if needed; existing model files are replaced and
// stale ones, e.g. W.npy after saving a sparse W.mtx, removed).
void save_model(const Esn& esn, const std::filesystem::path& folder);
// Throws IoError (missing files) or InvalidArgument (malformed or inconsistent files),
// naming the file.
Esn load_model(const std::filesystem::path& folder);

// --- Matrix Market (coordinate real general), for sparse reservoirs ---
void save_matrix_market(const std::filesystem::path& path, const Eigen::SparseMatrix<double>& m);
// Accepts "coordinate real|integer|pattern general|symmetric" and "array real general".
Eigen::SparseMatrix<double> load_matrix_market(const std::filesystem::path& path);

// A weight matrix from .npy (dense) or .mtx (sparse), chosen by extension.
kernels::ReservoirMatrix<double> load_weight_matrix(const std::filesystem::path& path);

}  // namespace rcnav::engine
