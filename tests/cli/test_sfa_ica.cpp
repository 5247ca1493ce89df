// rcnav sfa and rcnav ica: round trips through files against the library (same numbers), the
// saved model files reproducing the outputs, and the one-line errors with exit code 2.
// GCC 12 false positive inside its AVX-512 intrinsics (Eigen products, -march=native).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "cli_support.hpp"
#include "rcnav/kernels/fastica.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/sfa.hpp"
#pragma GCC diagnostic pop

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_cli_sfa_ica {

using namespace cli_test;
using rcnav::Index;
using rcnav::MatrixXd;
using rcnav::VectorXd;

namespace {

// A slow sine, a fast sine and two noise channels, mixed, with offsets: T x 4.
MatrixXd series(Index T) {
  rcnav::Rng rng(5);
  MatrixXd S(T, 4);
  for (Index t = 0; t < T; ++t) {
    const double x = static_cast<double>(t) / static_cast<double>(T);
    S(t, 0) = std::sin(6.283185307179586 * x);
    S(t, 1) = std::sin(6.283185307179586 * 91.0 * x);
    S(t, 2) = rng.uniform(-1.0, 1.0);
    S(t, 3) = rng.uniform() < 0.2 ? rng.normal() : 0.0;
  }
  return S * pattern(4, 4, 1.0, 3).transpose() + MatrixXd::Constant(T, 4, 2.0);
}

}  // namespace

TEST_CASE("sfa writes the library's slow features and a model that reproduces them", "[cli][sfa]") {
  TempDir dir;
  const MatrixXd X = series(600);
  save(dir / "X.npy", X);
  const Result r = run_rcnav(dir, "sfa --in " + (dir / "X.npy") + " --out-dim 3 --out " + (dir / "Y.npy") +
                                      " --save-model " + (dir / "model"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(contains(r.out, "600 rows, 4 inputs, 3 outputs"));
  const MatrixXd Y = load(dir / "Y.npy");
  REQUIRE(Y.rows() == 600);
  REQUIRE(Y.cols() == 3);
  rcnav::kernels::SfaOptions o;
  o.out_dim = 3;
  const auto model = rcnav::kernels::fit_sfa(X, o);
  CHECK((Y - model.transform(X)).cwiseAbs().maxCoeff() < 1e-12);
  // The saved parts: Y = ((X - mean) / scale) @ weights.
  const MatrixXd mean = load(dir / "model/mean.npy"), scale = load(dir / "model/scale.npy");
  const MatrixXd W = load(dir / "model/weights.npy"), delta = load(dir / "model/delta.npy");
  REQUIRE(W.rows() == 4);
  REQUIRE(W.cols() == 3);
  REQUIRE(delta.size() == 3);
  MatrixXd Xs = X.rowwise() - mean.col(0).transpose();
  Xs = Xs * scale.col(0).cwiseInverse().asDiagonal();
  CHECK((Xs * W - Y).cwiseAbs().maxCoeff() < 1e-10);
  CHECK(delta(0) <= delta(1));
}

TEST_CASE("ica writes the library's components and a model that reproduces them", "[cli][ica]") {
  TempDir dir;
  const MatrixXd X = series(2000);
  save(dir / "X.npy", X);
  for (const std::string fun : {"pow3", "gauss"}) {
    const Result r = run_rcnav(dir, "ica --in " + (dir / "X.npy") + " --components 4 --fun " + fun +
                                        " --seed 9 --out " + (dir / "S.npy") + " --save-model " + (dir / "m"));
    INFO(r.err);
    REQUIRE(r.code == 0);
    CHECK(contains(r.out, "converged: yes"));
    rcnav::kernels::FastIcaOptions o;
    o.components = 4;
    o.fun = rcnav::kernels::ica_nonlinearity_from_name(fun);
    o.seed = 9;
    const auto model = rcnav::kernels::fit_fastica(X, o);
    const MatrixXd S = load(dir / "S.npy");
    CHECK((S - model.transform(X)).cwiseAbs().maxCoeff() < 1e-12);
    CHECK(contains(r.out, "iterations: " + std::to_string(model.iterations())));
    const MatrixXd mean = load(dir / "m/mean.npy"), U = load(dir / "m/unmixing.npy");
    CHECK(((X.rowwise() - mean.col(0).transpose()) * U.transpose() - S).cwiseAbs().maxCoeff() < 1e-10);
    const MatrixXd kurt = load(dir / "m/kurtosis.npy");
    CHECK(kurt(0) >= kurt(3));
  }
}

TEST_CASE("sfa and ica reject bad arguments with one line and exit code 2", "[cli][sfa][ica][errors]") {
  TempDir dir;
  save(dir / "X.npy", series(100));
  save(dir / "one.npy", series(1));
  MatrixXd nan = series(100);
  nan(41, 3) = std::numeric_limits<double>::quiet_NaN();
  nan(60, 0) = std::numeric_limits<double>::infinity();
  save(dir / "nan.npy", nan);
  const std::string in = " --in " + (dir / "X.npy");
  const std::string out = " --out " + (dir / "Y.npy");
  struct Case {
    std::string args, needle;
  };
  const Case cases[] = {
      {"sfa" + in + " --out-dim 0" + out, "--out-dim 0"},
      {"sfa" + in + " --out-dim 5" + out, "--out-dim 5"},
      {"sfa" + in + " --out-dim x" + out, "--out-dim"},
      {"sfa --in " + (dir / "missing.npy") + " --out-dim 2" + out, "no such file"},
      {"sfa --in " + (dir / "one.npy") + " --out-dim 2" + out, "at least 2"},
      {"sfa" + in + " --out-dim 2 --cutoff 2" + out, "--cutoff"},
      {"sfa" + in + " --out-dim 2 --out " + (dir / "nofolder/Y.npy"), "does not exist"},
      {"sfa --in " + (dir / "nan.npy") + " --out-dim 2" + out, "index [41, 3]"},  // the first bad entry
      {"ica --in " + (dir / "nan.npy") + " --components 2" + out, "nan.npy: non-finite value"},
      {"ica" + in + " --components 2 --fun tanh" + out, "--fun tanh"},
      {"ica" + in + " --components 9" + out, "--components 9"},
      {"ica" + in + " --components 2 --decorrelation x" + out, "--decorrelation x"},
      {"ica" + in + " --components 2 --tol 0" + out, "--tol"},
      {"ica" + in + " --components 2 --max-iter 0" + out, "--max-iter"},
      {"ica" + in + out, "--components"},
  };
  for (const Case& c : cases) {
    const Result r = run_rcnav(dir, c.args);
    INFO(c.args << "\n" << r.err);
    CHECK(r.code == 2);
    CHECK(line_count(r.err) == 1);
    CHECK(contains(r.err, c.needle));
  }
  CHECK_FALSE(std::filesystem::exists(dir / "Y.npy"));
}

}  // namespace rcnav_test_cli_sfa_ica
