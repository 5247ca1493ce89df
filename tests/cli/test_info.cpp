// rcnav info on matrices whose spectral radius is known in closed form.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>

#include "cli_support.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_cli_info {

using namespace cli_test;
using rcnav::MatrixXd;

TEST_CASE("info reports size, nonzeros, density and spectral radius of .npy matrices", "[cli][info]") {
  TempDir dir;
  SECTION("triangular: the eigenvalues are the diagonal") {
    MatrixXd W = MatrixXd::Zero(4, 4);
    W.diagonal() << 0.5, -0.8, 0.3, 0.1;
    W(0, 1) = 2.0;
    W(0, 3) = -1.0;
    W(2, 3) = 5.0;
    save(dir / "W.npy", W);
    const Result r = run_rcnav(dir, "info --W " + (dir / "W.npy"));
    INFO(r.err);
    REQUIRE(r.code == 0);
    CHECK(value_of(r.out, "n_r") == 4);
    CHECK(value_of(r.out, "nonzeros") == 7);
    CHECK(value_of(r.out, "density") == Approx(7.0 / 16.0));
    CHECK(value_of(r.out, "spectral_radius") == Approx(0.8).epsilon(1e-9));
    CHECK(line_count(r.out) == 4);
  }
  SECTION("a scaled rotation: complex eigenvalues +-0.9i") {
    MatrixXd W(2, 2);
    W << 0, -0.9, 0.9, 0;
    save(dir / "R.npy", W);
    const Result r = run_rcnav(dir, "info --W " + (dir / "R.npy"));
    REQUIRE(r.code == 0);
    CHECK(value_of(r.out, "spectral_radius") == Approx(0.9).epsilon(1e-9));
  }
}

TEST_CASE("info reads sparse Matrix Market files", "[cli][info]") {
  TempDir dir;
  // A weighted 3-cycle 1 -> 2 -> 3 -> 1: eigenvalues are the cube roots of 2 * 3 * 0.5 = 3.
  {
    std::ofstream f(dir / "W.mtx");
    f << "%%MatrixMarket matrix coordinate real general\n% a 3-cycle\n3 3 3\n1 2 2.0\n2 3 3.0\n3 1 0.5\n";
  }
  const Result r = run_rcnav(dir, "info --W " + (dir / "W.mtx"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(value_of(r.out, "n_r") == 3);
  CHECK(value_of(r.out, "nonzeros") == 3);
  CHECK(value_of(r.out, "density") == Approx(3.0 / 9.0));
  CHECK(value_of(r.out, "spectral_radius") == Approx(std::cbrt(3.0)).epsilon(1e-9));
}

}  // namespace rcnav_test_cli_info
