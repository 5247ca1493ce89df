// Spectral radius (dense exact and Arnoldi paths, dense and sparse) and rescaling. Truths:
// matrices with known eigenvalues (hidden by an orthogonal similarity), and Eigen's complex
// Schur solver (ComplexEigenSolver), an algorithm independent of both paths.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCore>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/spectral.hpp"
#include "rcnav/kernels/threading.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_kernels_spectral {

using namespace rcnav;
using namespace rcnav::kernels;

namespace {

MatrixXd random_matrix(Index n, std::uint64_t seed) {
  Rng rng(seed);
  MatrixXd M(n, n);
  for (Index j = 0; j < n; ++j)
    for (Index i = 0; i < n; ++i) M(i, j) = rng.normal() / std::sqrt(static_cast<double>(n));
  return M;
}

MatrixXd random_orthogonal(Index n, std::uint64_t seed) {
  return random_matrix(n, seed).householderQr().householderQ();
}

// max |eigenvalue| by Eigen's complex Schur decomposition (not used by the library).
double reference_radius(const MatrixXd& W) {
  Eigen::ComplexEigenSolver<MatrixXd> solver(W, false);
  REQUIRE(solver.info() == Eigen::Success);
  return solver.eigenvalues().cwiseAbs().maxCoeff();
}

// Block diagonal with 2 x 2 blocks r_k [cos t, -sin t; sin t, cos t] (eigenvalues r_k e^{+-it})
// and a last 1 x 1 block when n is odd, hidden by Q B Q'.
MatrixXd rotations(Index n, double largest, std::uint64_t seed) {
  Rng rng(seed);
  MatrixXd B = MatrixXd::Zero(n, n);
  for (Index k = 0; k + 1 < n; k += 2) {
    const double r = k == 2 ? largest : rng.uniform(0.1, 0.9 * largest);
    const double t = rng.uniform(0.1, 3.0);
    B(k, k) = B(k + 1, k + 1) = r * std::cos(t);
    B(k, k + 1) = -r * std::sin(t);
    B(k + 1, k) = r * std::sin(t);
  }
  if (n % 2) B(n - 1, n - 1) = -0.5 * largest;
  const MatrixXd Q = random_orthogonal(n, seed + 1);
  return Q * B * Q.transpose();
}

SpectralOptions arnoldi() {
  SpectralOptions o;
  o.exact_up_to = 0;
  return o;
}

Eigen::SparseMatrix<double> random_sparse(Index n, double density, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Eigen::Triplet<double>> t;
  for (Index j = 0; j < n; ++j)
    for (Index i = 0; i < n; ++i)
      if (rng.uniform() < density) t.emplace_back(i, j, rng.uniform(-1.0, 1.0));
  Eigen::SparseMatrix<double> S(n, n);
  S.setFromTriplets(t.begin(), t.end());
  return S;
}

}  // namespace

TEST_CASE("diagonal matrices: the radius is the largest |entry|", "[spectral]") {
  VectorXd d(5);
  d << 0.5, -0.9, 0.3, 0.1, -0.2;
  REQUIRE(spectral_radius(MatrixXd(d.asDiagonal())) == Approx(0.9).epsilon(1e-14));
  // Arnoldi path, with a hidden diagonal.
  Rng rng(3);
  VectorXd e(150);
  for (Index i = 0; i < 150; ++i) e(i) = rng.uniform(-0.8, 0.8);
  e(77) = -1.3;
  const MatrixXd Q = random_orthogonal(150, 4);
  const MatrixXd W = Q * e.asDiagonal() * Q.transpose();
  REQUIRE(spectral_radius(W, arnoldi()) == Approx(1.3).epsilon(1e-9));
  REQUIRE(spectral_radius(W) == Approx(1.3).epsilon(1e-12));
}

TEST_CASE("rotation blocks: complex eigenvalues r e^{+-it}", "[spectral]") {
  const MatrixXd small = rotations(7, 0.95, 5);
  REQUIRE(spectral_radius(small) == Approx(0.95).epsilon(1e-12));
  const MatrixXd big = rotations(161, 1.7, 6);
  REQUIRE(spectral_radius(big, arnoldi()) == Approx(1.7).epsilon(1e-9));
}

TEST_CASE("random matrices: both paths agree with a complex Schur solver", "[spectral]") {
  for (std::uint64_t seed : {7, 8}) {
    const MatrixXd W = random_matrix(150, seed);
    const double ref = reference_radius(W);
    REQUIRE(spectral_radius(W) == Approx(ref).epsilon(1e-12));
    REQUIRE(spectral_radius(W, arnoldi()) == Approx(ref).epsilon(1e-8));
  }
}

TEST_CASE("sparse and dense give the same radius", "[spectral][sparse]") {
  const Eigen::SparseMatrix<double> S = random_sparse(180, 0.06, 9);
  const MatrixXd D(S);
  const double ref = reference_radius(D);
  REQUIRE(spectral_radius(S) == Approx(ref).epsilon(1e-12));             // exact path
  REQUIRE(spectral_radius(S, arnoldi()) == Approx(ref).epsilon(1e-8));   // Arnoldi path
  REQUIRE(spectral_radius(D, arnoldi()) == Approx(ref).epsilon(1e-8));
}

TEST_CASE("rescaled matrices have the requested radius", "[spectral][rescale]") {
  MatrixXd W = random_matrix(120, 10);
  const double before = reference_radius(W);
  const double factor = rescale_to_spectral_radius(W, 0.9);
  REQUIRE(factor == Approx(0.9 / before).epsilon(1e-12));
  REQUIRE(std::abs(reference_radius(W) - 0.9) < 1e-8);

  MatrixXd V = random_matrix(150, 11);
  rescale_to_spectral_radius(V, 0.99, arnoldi());
  REQUIRE(std::abs(reference_radius(V) - 0.99) < 1e-8);

  Eigen::SparseMatrix<double> S = random_sparse(160, 0.06, 12);
  rescale_to_spectral_radius(S, 0.98, arnoldi());
  REQUIRE(std::abs(reference_radius(MatrixXd(S)) - 0.98) < 1e-8);
}

TEST_CASE("Arnoldi is reproducible and independent of the thread count", "[spectral][threads]") {
  const MatrixXd W = random_matrix(300, 13);  // two row blocks of 256
  const Eigen::SparseMatrix<double> S = random_sparse(400, 0.02, 14);
  set_thread_count(1);
  const double d1 = spectral_radius(W, arnoldi()), s1 = spectral_radius(S, arnoldi());
  set_thread_count(2);
  const double d2 = spectral_radius(W, arnoldi()), s2 = spectral_radius(S, arnoldi());
  set_thread_count(0);
  REQUIRE(d1 == d2);
  REQUIRE(s1 == s2);
  SpectralOptions other = arnoldi();
  other.seed = 99;  // another start vector converges to the same value
  REQUIRE(spectral_radius(W, other) == Approx(d1).epsilon(1e-8));
}

TEST_CASE("degenerate and invalid input", "[spectral][errors]") {
  REQUIRE(spectral_radius(MatrixXd::Zero(4, 4)) == 0.0);
  REQUIRE(spectral_radius(Eigen::SparseMatrix<double>(500, 500)) == 0.0);
  MatrixXd zero = MatrixXd::Zero(3, 3);
  REQUIRE_THROWS_AS(rescale_to_spectral_radius(zero, 0.9), NumericalError);
  MatrixXd nilpotent = MatrixXd::Zero(6, 6);
  for (Index i = 0; i + 1 < 6; ++i) nilpotent(i, i + 1) = 1.0;
  REQUIRE_THROWS_AS(rescale_to_spectral_radius(nilpotent, 0.9), NumericalError);

  MatrixXd W = random_matrix(5, 15);
  REQUIRE_THROWS_AS(rescale_to_spectral_radius(W, -1.0), InvalidArgument);
  REQUIRE_THROWS_AS(spectral_radius(MatrixXd(3, 4)), InvalidArgument);
  REQUIRE_THROWS_AS(spectral_radius(MatrixXd(0, 0)), InvalidArgument);
  W(2, 3) = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_THROWS_AS(spectral_radius(W), InvalidArgument);
  SpectralOptions bad;
  bad.tolerance = 0.0;
  REQUIRE_THROWS_AS(spectral_radius(random_matrix(5, 16), bad), InvalidArgument);
  bad = SpectralOptions{};
  bad.exact_up_to = -1;
  REQUIRE_THROWS_AS(spectral_radius(random_matrix(5, 16), bad), InvalidArgument);
}

}  // namespace rcnav_test_kernels_spectral
