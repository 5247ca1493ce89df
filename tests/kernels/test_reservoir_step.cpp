// The fused reservoir step and harvest, checked against a plain Eigen + std::tanh transcription
// of the thesis equations (2.9), (2.10), (2.13)-(2.15), (2.20), against each other (batch versus
// single sequences, thread counts), and for the echo state property and input validation.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <vector>

#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/reservoir_step.hpp"
#include "rcnav/kernels/threading.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_kernels_reservoir_step {

using rcnav::Index;
using rcnav::MatrixX;
using rcnav::MatrixXd;
using rcnav::Rng;
using rcnav::VectorX;
using rcnav::VectorXd;
using namespace rcnav::kernels;

namespace {

MatrixXd random_matrix(Index rows, Index cols, double density, double scale, std::uint64_t seed) {
  Rng rng(seed);
  MatrixXd W = MatrixXd::Zero(rows, cols);
  for (Index i = 0; i < rows; ++i)
    for (Index j = 0; j < cols; ++j)
      if (rng.uniform() < density) W(i, j) = scale * rng.uniform(-1.0, 1.0);
  return W;
}

// The parts of a reservoir in double, and their ReservoirOperator in T.
struct Parts {
  MatrixXd W, Win, Wfb;
  VectorXd bias, leak;
  LeakForm form = LeakForm::After;
};

Parts random_parts(Index n, Index n_i, Index n_o, double density, bool per_unit, LeakForm form,
                   std::uint64_t seed) {
  Parts p;
  p.W = random_matrix(n, n, density, 1.5 / std::sqrt(density * n), seed);
  p.Win = random_matrix(n, n_i, 1.0, 1.0, seed + 1);
  p.Wfb = random_matrix(n, n_o, 1.0, 0.5, seed + 2);
  p.bias = random_matrix(n, 1, 1.0, 0.2, seed + 3).col(0);
  if (per_unit)
    p.leak = (random_matrix(n, 1, 1.0, 0.45, seed + 4).array() + 0.5).matrix().col(0);
  else
    p.leak = VectorXd::Constant(1, 0.3);
  p.form = form;
  return p;
}

template <class T>
ReservoirOperator<T> make_operator(const Parts& p, Storage storage = Storage::Auto) {
  ReservoirOperator<T> op;
  op.W = ReservoirMatrix<T>::from_dense(p.W, storage);
  op.Win = ReservoirMatrix<T>::from_dense(p.Win, storage);
  op.Wfb = ReservoirMatrix<T>::from_dense(p.Wfb, storage);
  op.bias = p.bias.cast<T>();
  op.leak = p.leak.cast<T>();
  op.form = p.form;
  op.validate();
  return op;
}

// The thesis equations, one column, in double with std::tanh.
VectorXd reference_step(const Parts& p, const VectorXd& x, const VectorXd& u, const VectorXd& y) {
  const Index n = p.W.rows();
  const VectorXd a = p.leak.size() == 1 ? VectorXd::Constant(n, p.leak[0]) : p.leak;
  VectorXd pre = p.W * x + p.bias;
  if (p.Win.cols() > 0) pre += p.Win * u;
  if (p.Wfb.cols() > 0) pre += p.Wfb * y;
  const VectorXd one_minus_a = (1.0 - a.array()).matrix();
  if (p.form == LeakForm::After)
    return (one_minus_a.array() * x.array() + a.array() * pre.array().tanh()).matrix();
  return (one_minus_a.array() * x.array() + a.array() * pre.array()).tanh().matrix();
}

template <class T>
MatrixX<T> random_block(Index rows, Index cols, std::uint64_t seed) {
  return random_matrix(rows, cols, 1.0, 1.0, seed).cast<T>();
}

template <class T>
double max_abs(const MatrixX<T>& A) {
  return A.size() == 0 ? 0.0 : static_cast<double>(A.cwiseAbs().maxCoeff());
}

}  // namespace

TEST_CASE("vector_tanh is accurate to about an ulp in double", "[tanh]") {
  const Index n = 400001;
  std::vector<double> x(n), y;
  for (Index i = 0; i < n; ++i) x[i] = -20.0 + 40.0 * static_cast<double>(i) / (n - 1);
  // tiny values, around the 0.625 switch and around saturation
  for (double v : {1e-300, 4.9e-324, 1e-200, 1e-16, 1e-8, 1e-3, 0.6249999999, 0.625, 0.6250000001, 18.0, 18.7, 19.06, 19.1, 25.0, 400.0})
    for (double s : {1.0, -1.0}) x.push_back(s * v);
  y = x;
  vector_tanh<double>(y);
  double worst = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const long double truth = std::tanh(static_cast<long double>(x[i]));
    if (truth == 0) continue;
    const double rel = static_cast<double>(std::fabs((y[i] - truth) / truth));
    worst = std::max(worst, rel);
  }
  INFO("max relative error " << worst);
  CHECK(worst < 3e-16);  // measured 2.5e-16 (1.1 ulp)
  // exact properties
  std::vector<double> e = {0.0, -0.0, 1e-310, -1e-310, 19.5, -19.5, 1e300, -INFINITY, INFINITY,
                           std::numeric_limits<double>::quiet_NaN()};
  vector_tanh<double>(e);
  CHECK(e[0] == 0.0);
  CHECK_FALSE(std::signbit(e[0]));
  CHECK(std::signbit(e[1]));
  CHECK(e[2] == 1e-310);
  CHECK(e[3] == -1e-310);
  CHECK(e[4] == 1.0);
  CHECK(e[5] == -1.0);
  CHECK(e[6] == 1.0);
  CHECK(e[7] == -1.0);
  CHECK(e[8] == 1.0);
  CHECK(std::isnan(e[9]));
}

TEST_CASE("vector_tanh in float is accurate to about an ulp", "[tanh]") {
  const Index n = 200001;
  std::vector<float> x(n);
  for (Index i = 0; i < n; ++i) x[i] = static_cast<float>(-20.0 + 40.0 * static_cast<double>(i) / (n - 1));
  for (float v : {1e-30f, 1e-40f, 1e-6f, 0.6249f, 0.625f, 0.6251f, 9.0f, 9.1f, 12.0f}) {
    x.push_back(v);
    x.push_back(-v);
  }
  std::vector<float> y = x;
  vector_tanh<float>(y);
  double worst = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double truth = std::tanh(static_cast<double>(x[i]));
    if (truth == 0) continue;
    worst = std::max(worst, std::fabs((y[i] - truth) / truth));
  }
  INFO("max relative error " << worst);
  CHECK(worst < 2.4e-7);  // measured 1.3e-7 (1.1 ulp of float)
  std::vector<float> e = {-0.0f, 10.0f, -10.0f, std::numeric_limits<float>::quiet_NaN()};
  vector_tanh<float>(e);
  CHECK(std::signbit(e[0]));
  CHECK(e[1] == 1.0f);
  CHECK(e[2] == -1.0f);
  CHECK(std::isnan(e[3]));
}

TEST_CASE("one step follows (2.9), (2.10), (2.14), (2.15) with bias and feedback", "[step]") {
  const Index n = 45, n_i = 3, n_o = 2, B = 5;
  for (LeakForm form : {LeakForm::After, LeakForm::Over})
    for (bool per_unit : {false, true})
      for (Storage storage : {Storage::Dense, Storage::Sparse}) {
        CAPTURE(static_cast<int>(form), per_unit, static_cast<int>(storage));
        const Parts p = random_parts(n, n_i, n_o, 0.3, per_unit, form, 17);
        const auto op = make_operator<double>(p, storage);
        const MatrixXd X = random_block<double>(n, B, 1), U = random_block<double>(n_i, B, 2),
                       Y = random_block<double>(n_o, B, 3);
        MatrixXd Xn(n, B);
        StepWorkspace<double> ws;
        reservoir_step<double>(op, X, U, Y, Xn, ws);
        for (Index b = 0; b < B; ++b) {
          const VectorXd ref = reference_step(p, X.col(b), U.col(b), Y.col(b));
          CHECK((Xn.col(b) - ref).cwiseAbs().maxCoeff() < 1e-14);
        }
        // Additive noise (2.20) lands on x' unchanged.
        const MatrixXd nu = random_block<double>(n, B, 4) * 0.01;
        MatrixXd Xnoisy(n, B);
        reservoir_step<double>(op, X, U, Y, Xnoisy, ws, &nu);
        CHECK(((Xnoisy - Xn) - nu).cwiseAbs().maxCoeff() < 1e-15);
      }
}

TEST_CASE("(2.10) equals (2.13) with W~ = aW + (1-a)I, W~in = aWin", "[step]") {
  const Index n = 30, n_i = 4, n_o = 2, B = 3;
  for (bool per_unit : {false, true}) {
    const Parts p = random_parts(n, n_i, n_o, 0.5, per_unit, LeakForm::Over, 5);
    const VectorXd a = per_unit ? p.leak : VectorXd::Constant(n, p.leak[0]);
    Parts t;  // the plain ESN (leak 1) with folded weights
    t.W = a.asDiagonal() * p.W;
    t.W.diagonal() += (1.0 - a.array()).matrix();
    t.Win = a.asDiagonal() * p.Win;
    t.Wfb = a.asDiagonal() * p.Wfb;
    t.bias = a.cwiseProduct(p.bias);
    t.leak = VectorXd::Ones(1);
    t.form = LeakForm::Over;
    const auto op_leaky = make_operator<double>(p), op_folded = make_operator<double>(t);
    t.form = LeakForm::After;  // with leak 1 both forms are (2.1)
    const auto op_folded_after = make_operator<double>(t);
    MatrixXd X = random_block<double>(n, B, 8), X1(n, B), X2(n, B), X3(n, B);
    MatrixXd X2s = X, X3s = X;
    StepWorkspace<double> ws;
    for (int step = 0; step < 20; ++step) {
      const MatrixXd U = random_block<double>(n_i, B, 100 + step), Y = random_block<double>(n_o, B, 200 + step);
      reservoir_step<double>(op_leaky, X, U, Y, X1, ws);
      reservoir_step<double>(op_folded, X2s, U, Y, X2, ws);
      reservoir_step<double>(op_folded_after, X3s, U, Y, X3, ws);
      CHECK((X1 - X2).cwiseAbs().maxCoeff() < 1e-13);
      CHECK((X2 - X3).cwiseAbs().maxCoeff() < 1e-15);
      X = X1;
      X2s = X2;
      X3s = X3;
    }
  }
}

TEMPLATE_TEST_CASE("a batch of B columns equals B single-column steps bit for bit", "[step]", float, double) {
  using T = TestType;
  // n_i = 11 and 19: narrow dense input matrices (the HRC's modules), whose single-column
  // gather once rounded differently from the batched broadcast.
  const Index n = 70, n_o = 3, B = 11;
  for (const Index n_i : {Index{5}, Index{11}, Index{19}}) {
    for (Storage storage : {Storage::Dense, Storage::Sparse}) {
      const Parts p = random_parts(n, n_i, n_o, 0.2, true, LeakForm::After, 31);
      const auto op = make_operator<T>(p, storage);
      const MatrixX<T> X = random_block<T>(n, B, 1), U = random_block<T>(n_i, B, 2), Y = random_block<T>(n_o, B, 3);
      MatrixX<T> Xn(n, B), xn(n, 1);
      StepWorkspace<T> ws;
      reservoir_step<T>(op, X, U, Y, Xn, ws);
      StepWorkspace<T> ws1;
      for (Index b = 0; b < B; ++b) {
        reservoir_step<T>(op, X.col(b), U.col(b), Y.col(b), xn, ws1);
        INFO("n_i " << n_i << ", column " << b << ", sparse " << (storage == Storage::Sparse));
        CHECK(max_abs<T>(xn.col(0) - Xn.col(b)) == T(0));
      }
    }
  }
}

TEST_CASE("float and double steps agree to float precision", "[step]") {
  const Parts p = random_parts(50, 3, 0, 1.0, false, LeakForm::After, 3);
  const auto opd = make_operator<double>(p);
  const auto opf = make_operator<float>(p);
  const MatrixXd X = random_block<double>(50, 4, 1), U = random_block<double>(3, 4, 2);
  MatrixXd Xd(50, 4);
  MatrixX<float> Xf(50, 4);
  StepWorkspace<double> wsd;
  StepWorkspace<float> wsf;
  reservoir_step<double>(opd, X, U, MatrixXd(0, 4), Xd, wsd);
  reservoir_step<float>(opf, X.cast<float>(), U.cast<float>(), MatrixX<float>(0, 4), Xf, wsf);
  CHECK((Xf.cast<double>() - Xd).cwiseAbs().maxCoeff() < 1e-5);
}

TEST_CASE("echo state property: different initial states converge under the same input", "[step]") {
  // rho(W) < 1 with a leak: the state forgets its initial condition.
  const Index n = 40;
  Parts p = random_parts(n, 2, 0, 1.0, false, LeakForm::After, 77);
  p.Wfb = MatrixXd(n, 0);
  const double rho = p.W.eigenvalues().cwiseAbs().maxCoeff();
  p.W *= 0.8 / rho;
  const auto op = make_operator<double>(p);
  MatrixXd X(n, 2);
  X.col(0) = VectorXd::Constant(n, 0.9);
  X.col(1) = -VectorXd::Constant(n, 0.9);
  MatrixXd Xn(n, 2), U(2, 2);
  StepWorkspace<double> ws;
  Rng rng(4);
  const double d0 = (X.col(0) - X.col(1)).norm();
  double d = d0;
  for (int step = 0; step < 300; ++step) {
    U.col(0) << rng.uniform(-1, 1), rng.uniform(-1, 1);
    U.col(1) = U.col(0);  // the same input drives both
    reservoir_step<double>(op, X, U, MatrixXd(0, 2), Xn, ws);
    X = Xn;
    const double dn = (X.col(0) - X.col(1)).norm();
    CHECK(dn <= d * (1.0 + 1e-12));  // contraction: never grows
    d = dn;
  }
  CHECK(d < 1e-10 * d0);
}

namespace {

template <class T>
std::vector<MatrixX<T>> random_sequences(std::size_t count, Index steps, Index cols, std::uint64_t seed) {
  std::vector<MatrixX<T>> s;
  for (std::size_t b = 0; b < count; ++b) s.push_back(random_block<T>(steps, cols, seed + b));
  return s;
}

}  // namespace

TEST_CASE("harvest follows the teacher-forcing convention of the header", "[harvest]") {
  const Index n = 25, n_i = 2, n_o = 2, steps = 19;  // not a multiple of the state buffer
  const Parts p = random_parts(n, n_i, n_o, 0.4, false, LeakForm::After, 9);
  const auto op = make_operator<double>(p);
  const auto inputs = random_sequences<double>(1, steps, n_i, 1);
  const auto teacher = random_sequences<double>(1, steps, n_o, 50);
  std::vector<MatrixXd> states(1);
  harvest<double>(op, inputs, teacher, states);
  REQUIRE(states[0].rows() == steps);
  REQUIRE(states[0].cols() == n);
  VectorXd x = VectorXd::Zero(n);
  for (Index t = 0; t < steps; ++t) {
    const VectorXd y = t == 0 ? VectorXd::Zero(n_o) : VectorXd(teacher[0].row(t - 1).transpose());
    x = reference_step(p, x, inputs[0].row(t).transpose(), y);
    CHECK((states[0].row(t).transpose() - x).cwiseAbs().maxCoeff() < 1e-12);
  }
}

TEST_CASE("harvest with state noise draws one stream per sequence", "[harvest]") {
  const Index n = 21, n_i = 3, steps = 12;
  Parts p = random_parts(n, n_i, 0, 0.5, false, LeakForm::Over, 13);
  p.Wfb = MatrixXd(n, 0);
  const auto op = make_operator<double>(p);
  const auto inputs = random_sequences<double>(1, steps, n_i, 3);
  HarvestNoise options;
  options.noise_std = 0.01;
  options.seed = 1234;
  options.first_sequence = 6;
  std::vector<MatrixXd> states(1);
  harvest<double>(op, inputs, {}, states, options);
  // The same run by hand: Rng(derive_seed(seed, {first_sequence})), n normals per step.
  Rng rng(rcnav::derive_seed(1234, {6}));
  MatrixXd x = MatrixXd::Zero(n, 1), xn(n, 1), nu(n, 1);
  StepWorkspace<double> ws;
  for (Index t = 0; t < steps; ++t) {
    for (Index i = 0; i < n; ++i) nu(i, 0) = 0.01 * rng.normal();
    reservoir_step<double>(op, x, inputs[0].row(t).transpose(), MatrixXd(0, 1), xn, ws, &nu);
    x = xn;
    CHECK((states[0].row(t).transpose() - x.col(0)).cwiseAbs().maxCoeff() < 1e-12);
  }
  std::vector<MatrixXd> quiet(1);
  harvest<double>(op, inputs, {}, quiet);
  CHECK((quiet[0] - states[0]).cwiseAbs().maxCoeff() > 1e-3);  // the noise did something
}

TEMPLATE_TEST_CASE("harvest of B sequences equals B separate harvests", "[harvest]", float, double) {
  using T = TestType;
  const std::size_t B = 7;
  const Index n = 60, n_i = 3, n_o = 2, steps = 23;
  for (Storage storage : {Storage::Dense, Storage::Sparse}) {
    const Parts p = random_parts(n, n_i, n_o, 0.1, true, LeakForm::After, 41);
    const auto op = make_operator<T>(p, storage);
    const auto inputs = random_sequences<T>(B, steps, n_i, 100);
    const auto teacher = random_sequences<T>(B, steps, n_o, 200);
    HarvestNoise options;
    options.noise_std = 0.001;
    options.seed = 99;
    options.first_sequence = 3;
    std::vector<MatrixX<T>> batch(B);
    harvest<T>(op, inputs, teacher, batch, options);
    for (std::size_t b = 0; b < B; ++b) {
      HarvestNoise one = options;
      one.first_sequence = options.first_sequence + static_cast<Index>(b);
      std::vector<MatrixX<T>> single(1);
      harvest<T>(op, std::span(inputs).subspan(b, 1), std::span(teacher).subspan(b, 1), single, one);
      CHECK(max_abs<T>(single[0] - batch[b]) <= (std::is_same_v<T, double> ? 1e-12 : 1e-5));
    }
  }
}

TEST_CASE("harvest and step do not depend on the thread count", "[harvest][threads]") {
  const std::size_t B = 9;
  const Index n = 200, n_i = 4, steps = 10;
  for (Storage storage : {Storage::Dense, Storage::Sparse}) {
    Parts p = random_parts(n, n_i, 0, 0.1, false, LeakForm::After, 8);
    p.Wfb = MatrixXd(n, 0);
    const auto op = make_operator<double>(p, storage);
    const auto inputs = random_sequences<double>(B, steps, n_i, 10);
    HarvestNoise options;
    options.noise_std = 0.01;
    std::vector<MatrixXd> s1(B), s2(B), s3(B);
    rcnav::set_thread_count(1);
    harvest<double>(op, inputs, {}, s1, options);
    rcnav::set_thread_count(2);
    harvest<double>(op, inputs, {}, s2, options);
    {
      rcnav::SerialKernelScope serial;
      harvest<double>(op, inputs, {}, s3, options);
    }
    for (std::size_t b = 0; b < B; ++b) {
      CHECK(s1[b] == s2[b]);
      CHECK(s1[b] == s3[b]);
    }
  }
  rcnav::set_thread_count(0);
}

// A single sequence through a reservoir large enough for both threads: harvest runs a chunk
// of steps in one parallel region with barriers between steps; it must equal the same steps
// taken one reservoir_step call at a time, exactly, on 1 and 2 threads.
TEST_CASE("harvest of one long sequence equals step-by-step calls on any thread count", "[harvest][threads]") {
  const Index n = 320, n_i = 3, n_o = 2, steps = 21;  // not a multiple of the chunk
  for (Storage storage : {Storage::Dense, Storage::Sparse}) {
    // Densities high enough that both storages pass the parallel-work threshold (two threads).
    const Parts p = random_parts(n, n_i, n_o, storage == Storage::Dense ? 1.0 : 0.3, true,
                                 LeakForm::After, 17);
    const auto op = make_operator<double>(p, storage);
    const auto inputs = random_sequences<double>(1, steps, n_i, 5);
    const auto teacher = random_sequences<double>(1, steps, n_o, 6);
    HarvestNoise options;
    options.noise_std = 0.001;
    options.seed = 77;
    for (int threads : {1, 2}) {
      rcnav::set_thread_count(threads);
      std::vector<MatrixXd> states(1);
      harvest<double>(op, inputs, teacher, states, options);
      Rng rng(rcnav::derive_seed(77, {0}));
      MatrixXd x = MatrixXd::Zero(n, 1), xn(n, 1), nu(n, 1);
      StepWorkspace<double> ws;
      bool same = true;
      for (Index t = 0; t < steps; ++t) {
        for (Index i = 0; i < n; ++i) nu(i, 0) = 0.001 * rng.normal();
        const MatrixXd y = t == 0 ? MatrixXd::Zero(n_o, 1) : MatrixXd(teacher[0].row(t - 1).transpose());
        reservoir_step<double>(op, x, inputs[0].row(t).transpose(), y, xn, ws, &nu);
        x = xn;
        same = same && states[0].row(t).transpose() == x.col(0);
      }
      CHECK(same);
    }
  }
  rcnav::set_thread_count(0);
}

TEST_CASE("validate rejects bad leaks, shapes and non-finite values, naming the field", "[validate]") {
  const Parts p = random_parts(6, 2, 1, 1.0, false, LeakForm::After, 1);
  const auto good = make_operator<double>(p);
  auto with = [&](auto change) {
    auto op = good;
    change(op);
    return op;
  };
  using Op = ReservoirOperator<double>;
  CHECK_NOTHROW(good.validate());
  CHECK_THROWS_WITH(with([](Op& o) { o.leak[0] = 1.5; }).validate(), Catch::Contains("leak: 1.5 is outside (0, 1]"));
  CHECK_THROWS_WITH(with([](Op& o) { o.leak[0] = 0.0; }).validate(), Catch::Contains("leak"));
  CHECK_THROWS_WITH(with([](Op& o) { o.leak[0] = std::nan(""); }).validate(), Catch::Contains("leak"));
  CHECK_THROWS_WITH(with([](Op& o) { o.leak = VectorXd::Constant(6, 0.5); o.leak[4] = -0.1; }).validate(),
                    Catch::Contains("leak[4]"));
  CHECK_THROWS_WITH(with([](Op& o) { o.leak = VectorXd::Constant(4, 0.5); }).validate(), Catch::Contains("leak"));
  CHECK_THROWS_WITH(with([](Op& o) { o.leak = VectorXd(); }).validate(), Catch::Contains("leak"));
  CHECK_NOTHROW(with([](Op& o) { o.leak = VectorXd::Constant(6, 1.0); }).validate());
  CHECK_THROWS_WITH(with([](Op& o) { o.W = ReservoirMatrix<double>::from_dense(MatrixXd::Ones(6, 5)); }).validate(),
                    Catch::Contains("W:"));
  CHECK_THROWS_WITH(with([](Op& o) { o.W = ReservoirMatrix<double>(); }).validate(), Catch::Contains("W:"));
  CHECK_THROWS_WITH(with([](Op& o) { o.Win = ReservoirMatrix<double>::from_dense(MatrixXd::Ones(5, 2)); }).validate(),
                    Catch::Contains("Win"));
  CHECK_THROWS_WITH(with([](Op& o) { o.Wfb = ReservoirMatrix<double>::from_dense(MatrixXd::Ones(7, 1)); }).validate(),
                    Catch::Contains("Wfb"));
  CHECK_THROWS_WITH(with([](Op& o) { o.bias = VectorXd::Zero(5); }).validate(), Catch::Contains("bias"));
  CHECK_THROWS_WITH(with([](Op& o) { o.bias[2] = INFINITY; }).validate(), Catch::Contains("bias[2]"));
  for (Storage storage : {Storage::Dense, Storage::Sparse}) {
    MatrixXd W = p.W;
    W(3, 4) = std::nan("");
    CHECK_THROWS_WITH(with([&](Op& o) { o.W = ReservoirMatrix<double>::from_dense(W, storage); }).validate(),
                      Catch::Contains("W: non-finite"));
  }

  // Step shapes
  StepWorkspace<double> ws;
  MatrixXd X = MatrixXd::Zero(6, 2), Xn(6, 2), U = MatrixXd::Zero(2, 2), Y = MatrixXd::Zero(1, 2);
  CHECK_NOTHROW(reservoir_step<double>(good, X, U, Y, Xn, ws));
  CHECK_THROWS_WITH(reservoir_step<double>(good, MatrixXd::Zero(5, 2), U, Y, Xn, ws), Catch::Contains("X:"));
  CHECK_THROWS_WITH(reservoir_step<double>(good, X, MatrixXd::Zero(3, 2), Y, Xn, ws), Catch::Contains("U:"));
  CHECK_THROWS_WITH(reservoir_step<double>(good, X, U, MatrixXd::Zero(1, 3), Xn, ws), Catch::Contains("Y:"));
  CHECK_THROWS_WITH(reservoir_step<double>(good, X, U, Y, X, ws), Catch::Contains("alias"));
  const MatrixXd bad_noise = MatrixXd::Zero(6, 1);
  CHECK_THROWS_WITH(reservoir_step<double>(good, X, U, Y, Xn, ws, &bad_noise), Catch::Contains("noise"));
}

TEST_CASE("harvest validates its sequences", "[validate][harvest]") {
  const Parts p = random_parts(6, 2, 1, 1.0, false, LeakForm::After, 1);
  const auto op = make_operator<double>(p);
  auto inputs = random_sequences<double>(2, 5, 2, 1);
  auto teacher = random_sequences<double>(2, 5, 1, 2);
  std::vector<MatrixXd> states(2);
  CHECK_NOTHROW(harvest<double>(op, inputs, teacher, states));
  CHECK_THROWS_WITH(harvest<double>(op, inputs, {}, states), Catch::Contains("teacher"));
  std::vector<MatrixXd> one_state(1);
  CHECK_THROWS_WITH(harvest<double>(op, inputs, teacher, one_state), Catch::Contains("states"));
  auto shorter = inputs;
  shorter[1] = random_block<double>(4, 2, 3);
  CHECK_THROWS_WITH(harvest<double>(op, shorter, teacher, states), Catch::Contains("inputs[1]"));
  auto wide = inputs;
  wide[0] = random_block<double>(5, 3, 3);
  CHECK_THROWS_WITH(harvest<double>(op, wide, teacher, states), Catch::Contains("inputs[0]"));
  auto nan_input = inputs;
  nan_input[1](2, 1) = std::nan("");
  CHECK_THROWS_WITH(harvest<double>(op, nan_input, teacher, states), Catch::Contains("inputs[1]: non-finite"));
  auto bad_teacher = teacher;
  bad_teacher[0] = random_block<double>(5, 2, 3);
  CHECK_THROWS_WITH(harvest<double>(op, inputs, bad_teacher, states), Catch::Contains("teacher[0]"));
  HarvestNoise negative;
  negative.noise_std = -1.0;
  CHECK_THROWS_WITH(harvest<double>(op, inputs, teacher, states, negative), Catch::Contains("noise_std"));
  auto bad_op = op;
  bad_op.leak[0] = 2.0;
  CHECK_THROWS_WITH(harvest<double>(bad_op, inputs, teacher, states), Catch::Contains("leak"));
}

}  // namespace rcnav_test_kernels_reservoir_step
