// rcnav harvest against a hand-written loop of the state equations (2.1), (2.9), (2.10),
// (2.14), (2.20) on tiny reservoirs.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "cli_support.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_cli_harvest {

using namespace cli_test;
using rcnav::Index;
using rcnav::MatrixXd;
using rcnav::VectorXd;

namespace {

enum class Form { After, Over };

// Row n = x[n+1] from x[0] = 0, driven by input row n and teacher row n-1 (zero before).
MatrixXd reference_states(const MatrixXd& W, const MatrixXd& Win, const MatrixXd& U, const VectorXd& bias,
                          const MatrixXd& Wfb, const MatrixXd& Y, const VectorXd& leak, Form form) {
  const Index n = W.rows(), T = U.rows();
  MatrixXd X(T, n);
  VectorXd x = VectorXd::Zero(n);
  for (Index t = 0; t < T; ++t) {
    VectorXd pre = W * x + Win * U.row(t).transpose();
    if (bias.size() > 0) pre += bias;
    if (Wfb.size() > 0 && t > 0) pre += Wfb * Y.row(t - 1).transpose();
    VectorXd next(n);
    for (Index i = 0; i < n; ++i) {
      const double a = leak.size() == 1 ? leak(0) : leak(i);
      next(i) = form == Form::After ? (1 - a) * x(i) + a * std::tanh(pre(i)) : std::tanh((1 - a) * x(i) + a * pre(i));
    }
    x = next;
    X.row(t) = x.transpose();
  }
  return X;
}

struct Tiny {
  MatrixXd W = pattern(5, 5, 0.4, 1);
  MatrixXd Win = pattern(5, 2, 0.8, 2);
  MatrixXd U = pattern(30, 2, 1.0, 3);
  VectorXd bias = pattern(5, 1, 0.3, 4).col(0);
  MatrixXd Wfb = pattern(5, 3, 0.5, 5);
  MatrixXd Y = pattern(30, 3, 0.9, 6);
};

}  // namespace

TEST_CASE("harvest equals the equations: plain ESN (2.1)", "[cli][harvest]") {
  TempDir dir;
  Tiny k;
  save(dir / "W.npy", k.W);
  save(dir / "Win.npy", k.Win);
  save(dir / "U.npy", k.U);
  const Result r = run_rcnav(dir, "harvest --W " + (dir / "W.npy") + " --Win " + (dir / "Win.npy") + " --u " +
                                  (dir / "U.npy") + " --leak 1 --out " + (dir / "X.npy"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  const MatrixXd X = load(dir / "X.npy");
  const MatrixXd ref = reference_states(k.W, k.Win, k.U, VectorXd(), MatrixXd(), MatrixXd(), VectorXd::Ones(1), Form::After);
  REQUIRE(X.rows() == 30);
  REQUIRE(X.cols() == 5);
  CHECK((X - ref).cwiseAbs().maxCoeff() < 1e-12);
  // First row: x[1] = tanh(Win u[0]) exactly.
  CHECK((X.row(0).transpose() - (k.Win * k.U.row(0).transpose()).array().tanh().matrix()).cwiseAbs().maxCoeff() < 1e-14);
}

TEST_CASE("harvest equals the equations: leak forms, bias, feedback, per-unit leak", "[cli][harvest]") {
  TempDir dir;
  Tiny k;
  save(dir / "W.npy", k.W);
  save(dir / "Win.npy", k.Win);
  save(dir / "U.npy", k.U);
  save(dir / "b.npy", rcnav::npy::Array{{5}, {k.bias.data(), k.bias.data() + 5}});
  save(dir / "Wfb.npy", k.Wfb);
  save(dir / "Y.npy", k.Y);
  const std::string base = "harvest --W " + (dir / "W.npy") + " --Win " + (dir / "Win.npy") + " --u " + (dir / "U.npy") +
                           " --bias " + (dir / "b.npy") + " --Wfb " + (dir / "Wfb.npy") + " --teacher " +
                           (dir / "Y.npy") + " --out " + (dir / "X.npy");
  SECTION("scalar leak, integrator after the nonlinearity (2.9), the default form") {
    const Result r = run_rcnav(dir, base + " --leak 0.3");
    INFO(r.err);
    REQUIRE(r.code == 0);
    const MatrixXd ref = reference_states(k.W, k.Win, k.U, k.bias, k.Wfb, k.Y, VectorXd::Constant(1, 0.3), Form::After);
    CHECK((load(dir / "X.npy") - ref).cwiseAbs().maxCoeff() < 1e-12);
  }
  SECTION("integrator over the nonlinearity (2.10)") {
    const Result r = run_rcnav(dir, base + " --leak 0.3 --leak-form over");
    INFO(r.err);
    REQUIRE(r.code == 0);
    const MatrixXd ref = reference_states(k.W, k.Win, k.U, k.bias, k.Wfb, k.Y, VectorXd::Constant(1, 0.3), Form::Over);
    CHECK((load(dir / "X.npy") - ref).cwiseAbs().maxCoeff() < 1e-12);
  }
  SECTION("per-unit leak rates from a file (2.14)") {
    VectorXd leak(5);
    leak << 0.1, 0.5, 1.0, 0.05, 0.7;
    rcnav::npy::save_vector(dir / "leak.npy", leak);
    const Result r = run_rcnav(dir, base + " --leak " + (dir / "leak.npy"));
    INFO(r.err);
    REQUIRE(r.code == 0);
    const MatrixXd ref = reference_states(k.W, k.Win, k.U, k.bias, k.Wfb, k.Y, leak, Form::After);
    CHECK((load(dir / "X.npy") - ref).cwiseAbs().maxCoeff() < 1e-12);
  }
  SECTION("float32 stays within single-precision error of the double run") {
    const Result r = run_rcnav(dir, base + " --leak 0.3 --float32");
    INFO(r.err);
    REQUIRE(r.code == 0);
    const MatrixXd ref = reference_states(k.W, k.Win, k.U, k.bias, k.Wfb, k.Y, VectorXd::Constant(1, 0.3), Form::After);
    const double err = (load(dir / "X.npy") - ref).cwiseAbs().maxCoeff();
    CHECK(err < 1e-5);
    CHECK(err > 0.0);  // it really ran in float
  }
}

TEST_CASE("harvest of a (B, T, n) batch equals B separate runs", "[cli][harvest]") {
  TempDir dir;
  Tiny k;
  save(dir / "W.npy", k.W);
  save(dir / "Win.npy", k.Win);
  save(dir / "Wfb.npy", k.Wfb);
  std::vector<MatrixXd> us, ys;
  for (int b = 0; b < 3; ++b) {
    us.push_back(pattern(12, 2, 1.0, 10 + b));
    ys.push_back(pattern(12, 3, 0.7, 20 + b));
  }
  save(dir / "U3.npy", stack3(us));
  save(dir / "Y3.npy", stack3(ys));
  const std::string weights = "harvest --W " + (dir / "W.npy") + " --Win " + (dir / "Win.npy") + " --Wfb " +
                              (dir / "Wfb.npy") + " --leak 0.6 --noise 0.01 --seed 7";
  Result r = run_rcnav(dir, weights + " --u " + (dir / "U3.npy") + " --teacher " + (dir / "Y3.npy") + " --out " + (dir / "X3.npy"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  const rcnav::npy::Array X3 = rcnav::npy::load(dir / "X3.npy");
  REQUIRE(X3.shape == std::vector<std::size_t>{3, 12, 5});
  // Without noise each sequence matches the equations; with noise, sequence b of the batch
  // draws from its own stream, so only sequence 0 equals a separate run with the same seed.
  r = run_rcnav(dir, weights + " --u " + (dir / "U3.npy") + " --teacher " + (dir / "Y3.npy") + " --noise 0 --out " + (dir / "X3q.npy"));
  REQUIRE(r.code == 0);
  const rcnav::npy::Array X3q = rcnav::npy::load(dir / "X3q.npy");
  for (std::size_t b = 0; b < 3; ++b) {
    const MatrixXd ref = reference_states(k.W, k.Win, us[b], VectorXd(), k.Wfb, ys[b], VectorXd::Constant(1, 0.6), Form::After);
    CHECK((slice3(X3q, b) - ref).cwiseAbs().maxCoeff() < 1e-12);
  }
  save(dir / "U0.npy", us[0]);
  save(dir / "Y0.npy", ys[0]);
  r = run_rcnav(dir, weights + " --u " + (dir / "U0.npy") + " --teacher " + (dir / "Y0.npy") + " --out " + (dir / "X0.npy"));
  REQUIRE(r.code == 0);
  // Equal up to rounding: a batched product may sum in another order than a single one.
  CHECK((load(dir / "X0.npy") - slice3(X3, 0)).cwiseAbs().maxCoeff() < 1e-13);
  CHECK((slice3(X3, 0) - slice3(X3q, 0)).cwiseAbs().maxCoeff() > 1e-3);  // the noise was applied
  CHECK(slice3(X3, 1) != slice3(X3, 0));
}

TEST_CASE("harvest --noise is the variance of the state noise (2.20)", "[cli][harvest]") {
  // W = 0, Win = 0, leak 1: x[n+1] = tanh(0) + nu[n] = nu[n], so the states are the noise.
  TempDir dir;
  save(dir / "W.npy", MatrixXd::Zero(4, 4));
  save(dir / "Win.npy", MatrixXd::Zero(4, 1));
  save(dir / "U.npy", MatrixXd::Zero(4000, 1));
  const std::string cmd = "harvest --W " + (dir / "W.npy") + " --Win " + (dir / "Win.npy") + " --u " + (dir / "U.npy") +
                          " --noise 0.04 --seed 3 --out ";
  Result r = run_rcnav(dir, cmd + (dir / "N1.npy"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  const MatrixXd N = load(dir / "N1.npy");
  const double mean = N.mean();
  const double var = (N.array() - mean).square().mean();
  CHECK(std::abs(mean) < 0.01);               // 16000 draws: std of the mean 0.0016
  CHECK(var == Approx(0.04).epsilon(0.05));   // variance 0.04, not std 0.04 (var 0.0016)
  r = run_rcnav(dir, cmd + (dir / "N2.npy"));
  REQUIRE(r.code == 0);
  CHECK(load(dir / "N2.npy") == N);           // same seed, same noise
}

TEST_CASE("harvest without inputs runs on the teacher or --steps", "[cli][harvest]") {
  TempDir dir;
  Tiny k;
  save(dir / "W.npy", k.W);
  save(dir / "Wfb.npy", k.Wfb);
  save(dir / "Y.npy", k.Y);
  save(dir / "b.npy", MatrixXd(k.bias));
  Result r = run_rcnav(dir, "harvest --W " + (dir / "W.npy") + " --Wfb " + (dir / "Wfb.npy") + " --teacher " + (dir / "Y.npy") +
                            " --out " + (dir / "X.npy"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  const MatrixXd ref =
      reference_states(k.W, MatrixXd::Zero(5, 0), MatrixXd::Zero(30, 0), VectorXd(), k.Wfb, k.Y, VectorXd::Ones(1), Form::After);
  CHECK((load(dir / "X.npy") - ref).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(load(dir / "X.npy").row(0).isZero());  // no teacher row before the first step

  r = run_rcnav(dir, "harvest --W " + (dir / "W.npy") + " --bias " + (dir / "b.npy") + " --steps 8 --out " + (dir / "S.npy"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  const MatrixXd ref2 = reference_states(k.W, MatrixXd::Zero(5, 0), MatrixXd::Zero(8, 0), k.bias, MatrixXd(), MatrixXd(),
                                         VectorXd::Ones(1), Form::After);
  CHECK((load(dir / "S.npy") - ref2).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("harvest --spec generates a reservoir and --save-weights reproduces it", "[cli][harvest]") {
  TempDir dir;
  {
    std::ofstream spec(dir / "spec.toml");
    spec << "size = 20\nspectral_radius = 0.8\ninput_scaling = 0.5\ninput_fraction = 1.0\nbias = true\nleak = 0.5\nseed = 5\n";
  }
  save(dir / "U.npy", pattern(25, 2, 1.0, 30));
  Result r = run_rcnav(dir, "harvest --spec " + (dir / "spec.toml") + " --u " + (dir / "U.npy") + " --save-weights " +
                            (dir / "model") + " --out " + (dir / "X.npy"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  const MatrixXd X = load(dir / "X.npy");
  REQUIRE(X.rows() == 25);
  REQUIRE(X.cols() == 20);
  // The saved weights, given back as files, give the same states.
  const fs::path model = dir.path / "model";
  const std::string W = fs::exists(model / "W.npy") ? (model / "W.npy").string() : (model / "W.mtx").string();
  REQUIRE(fs::exists(W));
  REQUIRE(fs::exists(model / "Win.npy"));
  REQUIRE(fs::exists(model / "bias.npy"));
  r = run_rcnav(dir, "harvest --W " + W + " --Win " + (model / "Win.npy").string() + " --bias " + (model / "bias.npy").string() +
                     " --leak 0.5 --u " + (dir / "U.npy") + " --out " + (dir / "X2.npy"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK((load(dir / "X2.npy") - X).cwiseAbs().maxCoeff() < 1e-12);
  // The spectral radius of the generated W is the spec's.
  r = run_rcnav(dir, "info --W " + W);
  REQUIRE(r.code == 0);
  CHECK(contains(r.out, "n_r: 20\n"));
  CHECK(value_of(r.out, "spectral_radius") == Approx(0.8).epsilon(1e-9));
}

}  // namespace rcnav_test_cli_harvest
