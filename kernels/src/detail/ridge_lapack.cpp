#include "ridge_lapack.hpp"

#include <cblas.h>

#include <climits>
#include <cstddef>
#include <mutex>
#include <string>

#include "rcnav/kernels/error.hpp"

// LAPACK's Fortran symbol (gfortran ABI: string lengths passed as hidden trailing arguments).
extern "C" void dsyevd_(const char* jobz, const char* uplo, const int* n, double* a, const int* lda,
                        double* w, double* work, const int* lwork, int* iwork, const int* liwork,
                        int* info, std::size_t jobz_len, std::size_t uplo_len);

namespace rcnav::kernels::detail {

void ensure_blas_single_threaded() {
  static std::once_flag once;
  std::call_once(once, [] { openblas_set_num_threads(1); });
}

VectorXd symmetric_eigen_inplace(MatrixXd& A) {
  ensure_blas_single_threaded();
  if (A.rows() != A.cols()) throw InvalidArgument("symmetric_eigen: matrix is not square");
  if (A.rows() > INT_MAX / 4) throw InvalidArgument("symmetric_eigen: matrix too large for LAPACK");
  const int n = static_cast<int>(A.rows());
  VectorXd w(n);
  if (n == 0) return w;
  int info = 0, lwork = -1, liwork = -1, iwork_query = 0;
  double work_query = 0.0;
  dsyevd_("V", "U", &n, A.data(), &n, w.data(), &work_query, &lwork, &iwork_query, &liwork, &info,
          1, 1);
  if (info != 0) throw NumericalError("symmetric_eigen: dsyevd workspace query failed");
  lwork = static_cast<int>(work_query) + 1;
  liwork = iwork_query;
  VectorXd work(lwork);
  Eigen::VectorXi iwork(liwork);
  dsyevd_("V", "U", &n, A.data(), &n, w.data(), work.data(), &lwork, iwork.data(), &liwork, &info,
          1, 1);
  if (info != 0)
    throw NumericalError("symmetric_eigen: dsyevd did not converge (info = " +
                         std::to_string(info) + ")");
  return w;
}

}  // namespace rcnav::kernels::detail
