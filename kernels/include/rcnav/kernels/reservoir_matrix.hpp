#pragma once
// ReservoirMatrix: a weight matrix (W, Win or Wfb) stored dense (row-major) or as CSR,
// chosen by density from a measured crossover, and applied to a batch of B columns.
//
// Why row-major dense: a reservoir step reads W row by row; splitting the rows between
// threads keeps each thread's half of a 600 x 600 matrix in its own core's L2 cache.
#include <Eigen/SparseCore>

#include <vector>

#include "rcnav/kernels/types.hpp"

namespace rcnav::kernels {

enum class Storage { Auto, Dense, Sparse };

template <class T>
class ReservoirMatrix {
 public:
  using DenseStorage = RowMajorMatrixX<T>;
  using SparseStorage = Eigen::SparseMatrix<T, Eigen::RowMajor, int>;  // CSR

  ReservoirMatrix() = default;  // empty 0 x 0: "no such connection"

  // From a dense matrix; zeros are dropped when stored as CSR.
  static ReservoirMatrix from_dense(const MatrixXd& W, Storage storage = Storage::Auto);
  // From (row, col, value) triplets; duplicates are summed.
  static ReservoirMatrix from_triplets(Index rows, Index cols,
                                       const std::vector<Eigen::Triplet<double>>& triplets,
                                       Storage storage = Storage::Auto);
  // From a CSR (or any) sparse matrix.
  static ReservoirMatrix from_sparse(const Eigen::SparseMatrix<double>& W,
                                     Storage storage = Storage::Auto);

  // Density at or below which Auto stores CSR, for an n-row matrix applied to B columns.
  // Measured on the benchmark machine (see BENCHMARKS.md, bench_step).
  static double sparse_crossover_density(Index rows, Index batch = 1) noexcept;

  Index rows() const noexcept;
  Index cols() const noexcept;
  Index nonzeros() const noexcept;
  double density() const noexcept;  // nonzeros / (rows * cols); 0 for an empty matrix
  bool empty() const noexcept { return rows() == 0 || cols() == 0; }
  bool is_sparse() const noexcept { return sparse_; }

  // Y = A X (accumulate = false) or Y += A X (accumulate = true).
  // X is cols() x B, Y is rows() x B; X and Y must not alias. Uses kernel_threads().
  void apply(const Eigen::Ref<const MatrixX<T>>& X, Eigen::Ref<MatrixX<T>> Y,
             bool accumulate = false) const;

  // Y = A X restricted to rows [row_begin, row_end) of A and Y (for row-split kernels).
  void apply_rows(Index row_begin, Index row_end, const Eigen::Ref<const MatrixX<T>>& X,
                  Eigen::Ref<MatrixX<T>> Y, bool accumulate) const;

  MatrixXd to_dense() const;                   // as double, for I/O and checks
  Eigen::SparseMatrix<double> to_sparse() const;
  const DenseStorage& dense() const noexcept { return dense_; }
  const SparseStorage& sparse() const noexcept { return csr_; }

 private:
  static ReservoirMatrix from_csr(const Eigen::SparseMatrix<double, Eigen::RowMajor, int>& S,
                                  Storage storage);

  bool sparse_ = false;
  Index nonzeros_ = 0;  // counted once at construction
  DenseStorage dense_;
  SparseStorage csr_;
};

extern template class ReservoirMatrix<float>;
extern template class ReservoirMatrix<double>;

}  // namespace rcnav::kernels
