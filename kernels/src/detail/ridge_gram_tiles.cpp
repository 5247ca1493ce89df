#include "ridge_gram_tiles.hpp"

#include "column_sums.hpp"

#include <omp.h>

#include <algorithm>

#include "rcnav/kernels/threading.hpp"

namespace rcnav::kernels::detail {
namespace {

// Below this many multiply-adds per chunk, a second thread costs more than it saves.
constexpr double kParallelMinWork = 4.0e6;

struct TileTask {
  enum Kind { OffDiagonal, Diagonal, CrossY } kind;
  Index i, j;  // tile indices (j unused for Diagonal and CrossY)
};

// Task k of a chunk, largest first so that dynamic scheduling balances the threads: the
// off-diagonal tile pairs (full products), then the diagonal tiles (half), then X'Y tiles.
TileTask task_of(Index k, Index tiles) {
  const Index off = tiles * (tiles - 1) / 2;
  if (k < off) {
    Index i = 0;
    while (k >= tiles - 1 - i) {
      k -= tiles - 1 - i;
      ++i;
    }
    return {TileTask::OffDiagonal, i, i + 1 + k};
  }
  k -= off;
  if (k < tiles) return {TileTask::Diagonal, k, k};
  return {TileTask::CrossY, k - tiles, 0};
}

}  // namespace

void gram_update(const Eigen::Ref<const MatrixXd>& X, const Eigen::Ref<const MatrixXd>& Y,
                 MatrixXd& G, MatrixXd& C) {
  const Index rows = X.rows(), n = X.cols(), m = Y.cols();
  if (rows == 0 || n == 0) return;
  const Index tiles = (n + kGramTile - 1) / kGramTile;
  const Index tasks = tiles * (tiles + 1) / 2 + (m > 0 ? tiles : 0);
  const Index chunk_rows = std::min(rows, kGramChunkRows);
  const double work = static_cast<double>(chunk_rows) * static_cast<double>(n) *
                      static_cast<double>(n + m) / 2.0;
  const int threads = work < kParallelMinWork ? 1 : kernel_threads();

#pragma omp parallel num_threads(threads)
  {
    // Eigen must not open its own threads inside a task (and would round differently).
    omp_set_num_threads(1);
    for (Index r0 = 0; r0 < rows; r0 += kGramChunkRows) {
      const Index rr = std::min(kGramChunkRows, rows - r0);
#pragma omp for schedule(dynamic, 1)
      for (Index k = 0; k < tasks; ++k) {
        const TileTask t = task_of(k, tiles);
        const Index a = t.i * kGramTile, wa = std::min(kGramTile, n - a);
        const auto Xa = X.block(r0, a, rr, wa);
        switch (t.kind) {
          case TileTask::OffDiagonal: {
            const Index b = t.j * kGramTile, wb = std::min(kGramTile, n - b);
            G.block(a, b, wa, wb).noalias() += Xa.transpose() * X.block(r0, b, rr, wb);
            break;
          }
          case TileTask::Diagonal:
            G.block(a, a, wa, wa).selfadjointView<Eigen::Upper>().rankUpdate(Xa.transpose());
            break;
          case TileTask::CrossY:
            C.middleRows(a, wa).noalias() += Xa.transpose() * Y.middleRows(r0, rr);
            break;
        }
      }
    }
  }
}

void add_column_sums_of_squares(const Eigen::Ref<const MatrixXd>& Y, VectorXd& s) {
  add_column_sums_of(Y, s, [](double v) { return v * v; });
}

}  // namespace rcnav::kernels::detail
