#pragma once
// The Gram kernel behind GramAccumulator::add: G += X'X (upper triangle) and C += X'Y.
//
// Work is cut into fixed pieces that do not depend on the thread count: rows in chunks of
// kGramChunkRows, columns of X in tiles of kGramTile. For each chunk, every upper tile pair
// (i <= j) and every X'Y tile is one task; threads share the tasks of a chunk, and chunks
// follow each other in order. Each task runs one serial Eigen product of fixed shape, so every
// entry of G and C is summed in the same order whatever the number of threads: results are
// bit-identical with 1 or N threads.
#include "rcnav/kernels/types.hpp"

namespace rcnav::kernels::detail {

inline constexpr Index kGramTile = 160;         // columns per tile (tuned: docs/bench_ridge.md)
inline constexpr Index kGramChunkRows = 8192;   // rows per chunk: a chunk of two tiles stays in L3

// G: n x n (only its upper triangle is written), C: n x m. X: rows x n, Y: rows x m.
// Uses kernel_threads() threads.
void gram_update(const Eigen::Ref<const MatrixXd>& X, const Eigen::Ref<const MatrixXd>& Y,
                 MatrixXd& G, MatrixXd& C);

// Per-column sums of squares added to s (length m), in a fixed order (8 interleaved partial
// sums), independent of the data's address and of threads.
void add_column_sums_of_squares(const Eigen::Ref<const MatrixXd>& Y, VectorXd& s);

}  // namespace rcnav::kernels::detail
