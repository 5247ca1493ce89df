// ReservoirMatrix: storage choice, conversions, and products checked against a plain
// long double triple loop, between CSR and dense storage, between batch and single columns,
// and between thread counts.
#include <catch2/catch.hpp>
#include <omp.h>

#include <cmath>
#include <vector>

#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/reservoir_matrix.hpp"
#include "rcnav/kernels/threading.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_kernels_reservoir_matrix {

using rcnav::Index;
using rcnav::MatrixXd;
using rcnav::Rng;
using rcnav::kernels::ReservoirMatrix;
using rcnav::kernels::Storage;

namespace {

// rows x cols with about density * rows * cols nonzeros, uniform in (-1, 1).
MatrixXd random_sparse(Index rows, Index cols, double density, std::uint64_t seed) {
  Rng rng(seed);
  MatrixXd W = MatrixXd::Zero(rows, cols);
  for (Index i = 0; i < rows; ++i)
    for (Index j = 0; j < cols; ++j)
      if (rng.uniform() < density) W(i, j) = rng.uniform(-1.0, 1.0);
  return W;
}

template <class T>
rcnav::MatrixX<T> random_dense(Index rows, Index cols, std::uint64_t seed) {
  Rng rng(seed);
  rcnav::MatrixX<T> X(rows, cols);
  for (Index j = 0; j < cols; ++j)
    for (Index i = 0; i < rows; ++i) X(i, j) = static_cast<T>(rng.uniform(-1.0, 1.0));
  return X;
}

// Y = W X in long double, from the double W and the T-valued X.
template <class T>
MatrixXd reference_product(const MatrixXd& W, const rcnav::MatrixX<T>& X) {
  MatrixXd Y(W.rows(), X.cols());
  for (Index i = 0; i < W.rows(); ++i)
    for (Index j = 0; j < X.cols(); ++j) {
      long double s = 0;
      for (Index k = 0; k < W.cols(); ++k)
        s += static_cast<long double>(static_cast<T>(W(i, k))) * X(k, j);
      Y(i, j) = static_cast<double>(s);
    }
  return Y;
}

template <class T>
double tolerance() {
  return std::is_same_v<T, double> ? 1e-12 : 2e-5;
}

}  // namespace

TEMPLATE_TEST_CASE("CSR and dense products agree with a reference for many shapes", "[reservoir_matrix]",
                   float, double) {
  using T = TestType;
  struct Shape { Index rows, cols; };
  const Shape shapes[] = {{1, 1}, {7, 5}, {37, 37}, {64, 3}, {50, 70}, {130, 129}, {13, 1100}};  // 1100: several depth passes
  const double densities[] = {1.0, 0.3, 0.05};
  const Index batches[] = {1, 2, 3, 8, 17, 70};
  std::uint64_t seed = 1;
  for (const Shape& s : shapes)
    for (double d : densities) {
      const MatrixXd W = random_sparse(s.rows, s.cols, d, ++seed);
      const auto dense = ReservoirMatrix<T>::from_dense(W, Storage::Dense);
      const auto csr = ReservoirMatrix<T>::from_dense(W, Storage::Sparse);
      REQUIRE_FALSE(dense.is_sparse());
      REQUIRE(csr.is_sparse());
      for (Index B : batches) {
        CAPTURE(s.rows, s.cols, d, B);
        const auto X = random_dense<T>(s.cols, B, ++seed);
        const MatrixXd ref = reference_product(W, X);
        rcnav::MatrixX<T> Yd(s.rows, B), Ys(s.rows, B);
        dense.apply(X, Yd);
        csr.apply(X, Ys);
        const double scale = std::max(1.0, ref.cwiseAbs().maxCoeff());
        CHECK((Yd.template cast<double>() - ref).cwiseAbs().maxCoeff() <= tolerance<T>() * scale);
        CHECK((Ys.template cast<double>() - ref).cwiseAbs().maxCoeff() <= tolerance<T>() * scale);
        // accumulate adds onto what is there
        rcnav::MatrixX<T> Ya = rcnav::MatrixX<T>::Constant(s.rows, B, T(0.5));
        csr.apply(X, Ya, true);
        const MatrixXd shifted = (ref.array() + 0.5).matrix();
        CHECK((Ya.template cast<double>() - shifted).cwiseAbs().maxCoeff() <= tolerance<T>() * (scale + 1));
        dense.apply(X, Ya, false);
        CHECK((Ya.template cast<double>() - ref).cwiseAbs().maxCoeff() <= tolerance<T>() * scale);
      }
    }
}

TEMPLATE_TEST_CASE("a batch of columns equals one column at a time", "[reservoir_matrix]", float, double) {
  using T = TestType;
  for (Storage storage : {Storage::Dense, Storage::Sparse})
    for (Index cols : {Index(5), Index(90)}) {
      const MatrixXd W = random_sparse(60, cols, 0.4, 11 + cols);
      const auto A = ReservoirMatrix<T>::from_dense(W, storage);
      const Index B = 13;
      const auto X = random_dense<T>(cols, B, 5);
      rcnav::MatrixX<T> Y(60, B);
      A.apply(X, Y);
      for (Index j = 0; j < B; ++j) {
        rcnav::MatrixX<T> y(60, 1);
        A.apply(X.col(j), y);
        const double err = (y.col(0) - Y.col(j)).cwiseAbs().maxCoeff();
        CHECK(err <= (std::is_same_v<T, double> ? 1e-12 : 1e-6));
      }
    }
}

TEST_CASE("apply_rows computes only its rows and matches apply", "[reservoir_matrix]") {
  const MatrixXd W = random_sparse(50, 40, 0.5, 3);
  for (Storage storage : {Storage::Dense, Storage::Sparse})
    for (Index B : {Index(1), Index(6)}) {
      const auto A = ReservoirMatrix<double>::from_dense(W, storage);
      const MatrixXd X = random_dense<double>(40, B, 9);
      MatrixXd full(50, B), part = MatrixXd::Constant(50, B, 7.0);
      A.apply(X, full);
      A.apply_rows(10, 33, X, part, false);
      CHECK(part.middleRows(10, 23) == full.middleRows(10, 23));
      CHECK((part.topRows(10).array() == 7.0).all());
      CHECK((part.bottomRows(17).array() == 7.0).all());
      A.apply_rows(0, 50, X, part, true);
      CHECK((part.topRows(10) - (full.topRows(10).array() + 7.0).matrix()).norm() < 1e-12);
      CHECK_THROWS_AS(A.apply_rows(20, 10, X, part, false), rcnav::InvalidArgument);
      CHECK_THROWS_AS(A.apply_rows(0, 51, X, part, false), rcnav::InvalidArgument);
    }
}

TEST_CASE("products do not depend on the thread count", "[reservoir_matrix][threads]") {
  const MatrixXd W = random_sparse(300, 300, 0.15, 21);
  const MatrixXd X = random_dense<double>(300, 24, 4);
  for (Storage storage : {Storage::Dense, Storage::Sparse})
    for (Index B : {Index(1), Index(24)}) {
      const auto A = ReservoirMatrix<double>::from_dense(W, storage);
      MatrixXd Y1(300, B), Y2(300, B), Y3(300, B);
      rcnav::set_thread_count(1);
      A.apply(X.leftCols(B), Y1);
      rcnav::set_thread_count(2);
      A.apply(X.leftCols(B), Y2);
      {
        rcnav::SerialKernelScope serial;
        REQUIRE(rcnav::kernel_threads() == 1);
        A.apply(X.leftCols(B), Y3);
      }
      CHECK(Y1 == Y2);
      CHECK(Y1 == Y3);
    }
  rcnav::set_thread_count(0);
}

TEST_CASE("a serial kernel scope gives OpenMP teams of one on its thread, nested or not, and restores them",
          "[threads]") {
  // Library code that asks OpenMP itself (Eigen's matrix products) must not start a team of
  // its own inside a TBB task either.
  const int before = rcnav::thread_count();
  rcnav::set_thread_count(2);
  REQUIRE(omp_get_max_threads() == 2);
  {
    rcnav::SerialKernelScope serial;
    REQUIRE(rcnav::kernel_threads() == 1);
    REQUIRE(omp_get_max_threads() == 1);
    int team = 0;
#pragma omp parallel
    {
#pragma omp single
      team = omp_get_num_threads();
    }
    REQUIRE(team == 1);
    {
      rcnav::SerialKernelScope nested;
      REQUIRE(omp_get_max_threads() == 1);
    }
    REQUIRE(omp_get_max_threads() == 1);
    REQUIRE(rcnav::kernel_threads() == 1);
  }
  REQUIRE(omp_get_max_threads() == 2);
  REQUIRE(rcnav::kernel_threads() == 2);
  rcnav::set_thread_count(before);
}

TEST_CASE("Auto storage follows the crossover density", "[reservoir_matrix]") {
  const Index n = 200;
  const double crossover = ReservoirMatrix<double>::sparse_crossover_density(n);
  REQUIRE(crossover > 0.0);
  REQUIRE(crossover < 1.0);
  const auto sparse = ReservoirMatrix<double>::from_dense(random_sparse(n, n, crossover * 0.5, 1));
  const auto dense = ReservoirMatrix<double>::from_dense(random_sparse(n, n, std::min(1.0, crossover * 2 + 0.05), 2));
  CHECK(sparse.is_sparse());
  CHECK_FALSE(dense.is_sparse());
  CHECK(sparse.density() <= crossover);
  CHECK(dense.density() > crossover);
  CHECK_FALSE(ReservoirMatrix<float>::from_dense(MatrixXd::Ones(n, n)).is_sparse());
}

TEST_CASE("constructors, counts and conversions", "[reservoir_matrix]") {
  std::vector<Eigen::Triplet<double>> t = {{0, 1, 2.0}, {2, 0, -1.0}, {0, 1, 3.0}, {1, 1, 0.0}, {2, 2, 1.0}, {2, 2, -1.0}};
  for (Storage storage : {Storage::Dense, Storage::Sparse}) {
    const auto A = ReservoirMatrix<double>::from_triplets(3, 4, t, storage);
    CHECK(A.rows() == 3);
    CHECK(A.cols() == 4);
    CHECK(A.is_sparse() == (storage == Storage::Sparse));
    MatrixXd expected = MatrixXd::Zero(3, 4);
    expected(0, 1) = 5.0;  // duplicates summed
    expected(2, 0) = -1.0;
    CHECK(A.to_dense() == expected);
    CHECK(A.nonzeros() == 2);  // explicit zeros and cancelled entries dropped
    CHECK(A.density() == Approx(2.0 / 12.0));
    CHECK(MatrixXd(A.to_sparse()) == expected);
    const auto B = ReservoirMatrix<float>::from_sparse(A.to_sparse(), storage);
    CHECK(B.to_dense() == expected);
  }
  CHECK_THROWS_AS(ReservoirMatrix<double>::from_triplets(3, 4, {{3, 0, 1.0}}), rcnav::InvalidArgument);
  CHECK_THROWS_AS(ReservoirMatrix<double>::from_triplets(3, 4, {{0, -1, 1.0}}), rcnav::InvalidArgument);
  const ReservoirMatrix<double> none;
  CHECK(none.empty());
  CHECK(none.density() == 0.0);
}

TEST_CASE("empty matrices and bad shapes", "[reservoir_matrix]") {
  const auto A = ReservoirMatrix<double>::from_dense(MatrixXd::Zero(4, 0));
  REQUIRE(A.empty());
  MatrixXd Y = MatrixXd::Ones(4, 2);
  A.apply(MatrixXd(0, 2), Y, true);
  CHECK((Y.array() == 1.0).all());
  A.apply(MatrixXd(0, 2), Y);
  CHECK((Y.array() == 0.0).all());

  const auto W = ReservoirMatrix<double>::from_dense(MatrixXd::Ones(4, 3));
  MatrixXd X = MatrixXd::Ones(3, 2), Z(4, 2), bad(5, 2);
  CHECK_THROWS_AS(W.apply(MatrixXd::Ones(2, 2), Z), rcnav::InvalidArgument);
  CHECK_THROWS_AS(W.apply(X, bad), rcnav::InvalidArgument);
  MatrixXd square = MatrixXd::Ones(3, 3);
  const auto S = ReservoirMatrix<double>::from_dense(square);
  CHECK_THROWS_WITH(S.apply(square, square), Catch::Contains("alias"));
}

}  // namespace rcnav_test_kernels_reservoir_matrix
