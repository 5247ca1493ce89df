// rcnav resample: output lengths, column-wise and sequence-wise independence, and the
// values of a slow sine (whose resampled version is the same sine at the new rate).
#include <catch2/catch.hpp>

#include <cmath>

#include "cli_support.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_cli_resample {

using namespace cli_test;
using rcnav::Index;
using rcnav::MatrixXd;

namespace {

std::string resample_cmd(const TempDir& dir, const std::string& in, int p, int q, const std::string& out) {
  return "resample --in " + (dir / in) + " --up " + std::to_string(p) + " --down " + std::to_string(q) + " --out " + (dir / out);
}

}  // namespace

TEST_CASE("resample gives ceil(T * P / Q) rows", "[cli][resample]") {
  TempDir dir;
  save(dir / "X.npy", pattern(101, 2, 1.0, 1));
  for (const auto& [p, q, rows] : {std::tuple{1, 3, 34}, {3, 2, 152}, {2, 4, 51}, {1, 1, 101}, {5, 1, 505}}) {
    const Result r = run_rcnav(dir, resample_cmd(dir, "X.npy", p, q, "Y.npy"));
    INFO(r.err << " p=" << p << " q=" << q);
    REQUIRE(r.code == 0);
    const MatrixXd Y = load(dir / "Y.npy");
    CHECK(Y.rows() == rows);
    CHECK(Y.cols() == 2);
  }
}

TEST_CASE("resample of a slow sine is the same sine at the new rate", "[cli][resample]") {
  TempDir dir;
  const Index T = 400;
  const double w = 2 * M_PI / 80;  // 80 samples per period: far below the new Nyquist rate
  MatrixXd x(T, 1);
  for (Index t = 0; t < T; ++t) x(t, 0) = std::sin(w * static_cast<double>(t));
  save(dir / "X.npy", x);
  for (const auto& [p, q] : {std::pair{2, 1}, {1, 2}, {3, 2}}) {
    const Result r = run_rcnav(dir, resample_cmd(dir, "X.npy", p, q, "Y.npy"));
    INFO(r.err);
    REQUIRE(r.code == 0);
    const MatrixXd y = load(dir / "Y.npy");
    // Output row k is at input time k Q / P. Away from the edges (zero padding) it follows the sine.
    double worst = 0;
    for (Index k = 0; k < y.rows(); ++k) {
      const double t = static_cast<double>(k) * q / p;
      if (t < 60 || t > T - 60) continue;
      worst = std::max(worst, std::abs(y(k, 0) - std::sin(w * t)));
    }
    INFO("p=" << p << " q=" << q);
    CHECK(worst < 5e-3);
  }
}

TEST_CASE("resample works column by column and sequence by sequence", "[cli][resample]") {
  TempDir dir;
  const MatrixXd a = pattern(50, 1, 1.0, 2), b = pattern(50, 1, 1.0, 3);
  MatrixXd ab(50, 2);
  ab << a, b;
  save(dir / "AB.npy", ab);
  save(dir / "B.npy", b);
  REQUIRE(run_rcnav(dir, resample_cmd(dir, "AB.npy", 3, 2, "ABr.npy")).code == 0);
  REQUIRE(run_rcnav(dir, resample_cmd(dir, "B.npy", 3, 2, "Br.npy")).code == 0);
  CHECK(load(dir / "ABr.npy").col(1) == load(dir / "Br.npy").col(0));

  // 1-D in, 1-D out.
  rcnav::npy::save(dir / "v.npy", rcnav::npy::Array{{50}, std::vector<double>(b.data(), b.data() + 50)});
  REQUIRE(run_rcnav(dir, resample_cmd(dir, "v.npy", 3, 2, "vr.npy")).code == 0);
  const rcnav::npy::Array vr = rcnav::npy::load(dir / "vr.npy");
  REQUIRE(vr.shape == std::vector<std::size_t>{75});
  CHECK(load(dir / "vr.npy") == load(dir / "Br.npy"));

  // (B, T, n): every sequence resampled on its own.
  save(dir / "S3.npy", stack3({ab, 2 * ab}));
  REQUIRE(run_rcnav(dir, resample_cmd(dir, "S3.npy", 3, 2, "S3r.npy")).code == 0);
  const rcnav::npy::Array s3 = rcnav::npy::load(dir / "S3r.npy");
  REQUIRE(s3.shape == std::vector<std::size_t>{2, 75, 2});
  CHECK(slice3(s3, 0) == load(dir / "ABr.npy"));
  CHECK((slice3(s3, 1) - 2 * load(dir / "ABr.npy")).cwiseAbs().maxCoeff() < 1e-12);
}

}  // namespace rcnav_test_cli_resample
