#include "rcnav/kernels/reservoir_matrix.hpp"

#include <cmath>
#include <vector>

#include "detail/message.hpp"
#include "detail/parallel.hpp"
#include "detail/products.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/threading.hpp"

namespace rcnav::kernels {
namespace {

using CsrD = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

bool choose_sparse(Index rows, Index cols, Index nonzeros, Storage storage) {
  if (storage == Storage::Dense) return false;
  if (storage == Storage::Sparse) return true;
  if (rows == 0 || cols == 0) return false;
  const double density = static_cast<double>(nonzeros) / (static_cast<double>(rows) * cols);
  return density <= ReservoirMatrix<double>::sparse_crossover_density(rows, 1);
}

// Per-thread scratch for X transposed; grows, never shrinks, so steady state allocates nothing.
template <class T>
T* transpose_scratch(std::size_t size) {
  thread_local std::vector<T> buffer;
  if (buffer.size() < size) buffer.resize(size);
  return buffer.data();
}

template <class T>
void check_product_shapes(const ReservoirMatrix<T>& A, Index x_rows, Index x_cols, Index y_rows,
                          Index y_cols, const void* x, const void* y) {
  if (x_rows != A.cols())
    throw InvalidArgument(detail::message("X: has ", x_rows, " rows, expected ", A.cols(), " (the matrix's columns)"));
  if (y_rows != A.rows() || y_cols != x_cols)
    throw InvalidArgument(
        detail::message("Y: is ", y_rows, " x ", y_cols, ", expected ", A.rows(), " x ", x_cols));
  if (x == y && x_rows * x_cols > 0) throw InvalidArgument("Y: must not alias X");
}

}  // namespace

template <class T>
ReservoirMatrix<T> ReservoirMatrix<T>::from_csr(const CsrD& S, Storage storage) {
  ReservoirMatrix m;
  m.sparse_ = choose_sparse(S.rows(), S.cols(), S.nonZeros(), storage);
  if (m.sparse_) {
    m.csr_ = S.template cast<T>();
    m.csr_.prune(T(0), T(0));  // values that round to zero in T
    m.csr_.makeCompressed();
    m.nonzeros_ = m.csr_.nonZeros();
  } else {
    m.dense_ = DenseStorage(S.template cast<T>());
    m.nonzeros_ = (m.dense_.array() != T(0)).count();
  }
  return m;
}

template <class T>
ReservoirMatrix<T> ReservoirMatrix<T>::from_dense(const MatrixXd& W, Storage storage) {
  const Index nonzeros = (W.array() != 0.0).count();
  if (choose_sparse(W.rows(), W.cols(), nonzeros, storage)) {
    const CsrD S = W.sparseView(0.0, 0.0);  // drops exact zeros only
    return from_csr(S, Storage::Sparse);
  }
  ReservoirMatrix m;
  m.dense_ = W.cast<T>();
  m.nonzeros_ = (m.dense_.array() != T(0)).count();
  return m;
}

template <class T>
ReservoirMatrix<T> ReservoirMatrix<T>::from_triplets(
    Index rows, Index cols, const std::vector<Eigen::Triplet<double>>& triplets, Storage storage) {
  if (rows < 0 || cols < 0)
    throw InvalidArgument(detail::message("rows, cols: ", rows, " x ", cols, " is not a valid shape"));
  for (const auto& t : triplets)
    if (t.row() < 0 || t.row() >= rows || t.col() < 0 || t.col() >= cols)
      throw InvalidArgument(detail::message("triplets: entry (", t.row(), ", ", t.col(),
                                            ") is outside a ", rows, " x ", cols, " matrix"));
  CsrD S(rows, cols);
  S.setFromTriplets(triplets.begin(), triplets.end());  // sums duplicates
  S.prune(0.0, 0.0);
  return from_csr(S, storage);
}

template <class T>
ReservoirMatrix<T> ReservoirMatrix<T>::from_sparse(const Eigen::SparseMatrix<double>& W,
                                                   Storage storage) {
  CsrD S = W;
  S.prune(0.0, 0.0);
  return from_csr(S, storage);
}

template <class T>
double ReservoirMatrix<T>::sparse_crossover_density(Index rows, Index batch) noexcept {
  // Measured with bench_step (docs/bench_step.md): the density where a CSR step becomes as
  // fast as a dense one.
  (void)rows;
  return batch <= 1 ? 0.1 : 0.1;
}

template <class T>
Index ReservoirMatrix<T>::rows() const noexcept {
  return sparse_ ? csr_.rows() : dense_.rows();
}
template <class T>
Index ReservoirMatrix<T>::cols() const noexcept {
  return sparse_ ? csr_.cols() : dense_.cols();
}
template <class T>
Index ReservoirMatrix<T>::nonzeros() const noexcept {
  return nonzeros_;
}
template <class T>
double ReservoirMatrix<T>::density() const noexcept {
  if (empty()) return 0.0;
  return static_cast<double>(nonzeros_) / (static_cast<double>(rows()) * cols());
}

template <class T>
void ReservoirMatrix<T>::apply(const Eigen::Ref<const MatrixX<T>>& X, Eigen::Ref<MatrixX<T>> Y,
                               bool accumulate) const {
  check_product_shapes(*this, X.rows(), X.cols(), Y.rows(), Y.cols(), X.data(), Y.data());
  if (empty()) {
    if (!accumulate) Y.setZero();
    return;
  }
  const Index B = X.cols();
  const detail::Kernel kernel = detail::choose_kernel(*this, B);
  const Index ldxt = detail::padded_columns<T>(B);
  T* Xt = kernel == detail::Kernel::Broadcast
              ? transpose_scratch<T>(static_cast<std::size_t>(cols() * ldxt))
              : nullptr;
  const Index stored = sparse_ ? nonzeros_ : rows() * cols();
  const int nt = stored * B < detail::kMinParallelWork ? 1 : kernel_threads();
  detail::parallel_run(nt, [&](int t, int team) {
    if (Xt) {
      detail::transpose_rows<T>(X.data(), X.outerStride(), cols() * t / team,
                                cols() * (t + 1) / team, B, Xt, ldxt);
      if (team > 1) {
#pragma omp barrier
      }
    }
    Index r0, r1;
    detail::row_range(*this, t, team, r0, r1);
    detail::product_rows(*this, kernel, r0, r1, X.data(), X.outerStride(), B, Xt, ldxt,
                         Y.data(), Y.outerStride(), accumulate);
  });
}

template <class T>
void ReservoirMatrix<T>::apply_rows(Index row_begin, Index row_end,
                                    const Eigen::Ref<const MatrixX<T>>& X,
                                    Eigen::Ref<MatrixX<T>> Y, bool accumulate) const {
  check_product_shapes(*this, X.rows(), X.cols(), Y.rows(), Y.cols(), X.data(), Y.data());
  if (row_begin < 0 || row_end < row_begin || row_end > rows())
    throw InvalidArgument(detail::message("row_begin, row_end: [", row_begin, ", ", row_end,
                                          ") is not within [0, ", rows(), ")"));
  if (row_begin == row_end) return;
  if (cols() == 0) {
    if (!accumulate) Y.middleRows(row_begin, row_end - row_begin).setZero();
    return;
  }
  const Index B = X.cols();
  const detail::Kernel kernel = detail::choose_kernel(*this, B);
  const Index ldxt = detail::padded_columns<T>(B);
  T* Xt = nullptr;
  if (kernel == detail::Kernel::Broadcast) {
    Xt = transpose_scratch<T>(static_cast<std::size_t>(cols() * ldxt));
    detail::transpose_rows<T>(X.data(), X.outerStride(), 0, cols(), B, Xt, ldxt);
  }
  detail::product_rows(*this, kernel, row_begin, row_end, X.data(), X.outerStride(), B, Xt,
                       ldxt, Y.data(), Y.outerStride(), accumulate);
}

template <class T>
MatrixXd ReservoirMatrix<T>::to_dense() const {
  if (sparse_) return MatrixXd(csr_.template cast<double>());
  return dense_.template cast<double>();
}

template <class T>
Eigen::SparseMatrix<double> ReservoirMatrix<T>::to_sparse() const {
  if (sparse_) return Eigen::SparseMatrix<double>(csr_.template cast<double>());
  return MatrixXd(dense_.template cast<double>()).sparseView(0.0, 0.0);
}

template class ReservoirMatrix<float>;
template class ReservoirMatrix<double>;

}  // namespace rcnav::kernels
