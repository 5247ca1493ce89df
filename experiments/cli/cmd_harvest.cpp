// rcnav harvest: runs a reservoir over input sequences and writes the states.
//
// Weights come from .npy/.mtx files (--W, --Win, --bias, --Wfb) or are generated from a
// ReservoirSpec (--spec). Row n of the output is x[n+1] of (2.1)/(2.9)/(2.10) from x[0] = 0,
// computed from input row n and teacher row n-1 (kernels::harvest), so row n lines up with
// teacher row n as a regression target.
#include <cmath>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "common.hpp"
#include "rcnav/engine/esn.hpp"
#include "rcnav/engine/model_io.hpp"
#include "rcnav/engine/reservoir_spec.hpp"
#include "rcnav/kernels/reservoir_step.hpp"

namespace rcnav::cli {

namespace {

namespace fs = std::filesystem;
using kernels::LeakForm;
using kernels::ReservoirMatrix;
using kernels::ReservoirOperator;

struct HarvestArgs {
  std::string W, Win, bias, Wfb, teacher, u, out, spec, save_weights;
  std::string leak, leak_form, noise;
  std::uint64_t seed = 1;
  long long steps = -1;
  bool float32 = false;
  bool leak_given = false, steps_given = false, spec_given = false;  // given on the command line, even as ""
};

bool given(const std::string& s) { return !s.empty(); }

std::string with_extension(const std::string& path) { return fs::path(path).extension().string(); }

// --W as .npy (dense) or .mtx (Matrix Market, kept sparse).
ReservoirMatrix<double> load_reservoir_matrix(const std::string& path) {
  if (with_extension(path) == ".npy") {
    const npy::Array a = load_array("--W", path);
    const MatrixXd W = matrix_argument("--W", path, a);
    if (W.rows() != W.cols()) throw ArgumentError("--W", path, "must be square, got shape " + shape_of(a));
    if (W.rows() == 0) throw ArgumentError("--W", path, "is empty, shape " + shape_of(a));
    return ReservoirMatrix<double>::from_dense(W);
  }
  if (!fs::exists(path)) throw ArgumentError("--W", path, "no such file");
  ReservoirMatrix<double> W;
  try {
    W = engine::load_weight_matrix(path);
  } catch (const InvalidArgument& e) {
    throw ArgumentError("--W", path, e.what());
  } catch (const IoError& e) {
    throw ArgumentError("--W", path, e.what());
  }
  if (W.rows() != W.cols())
    throw ArgumentError("--W", path,
                        "must be square, got " + std::to_string(W.rows()) + " x " + std::to_string(W.cols()));
  if (W.rows() == 0) throw ArgumentError("--W", path, "is empty, 0 x 0");
  // (load_weight_matrix has refused NaN and Inf; a dense copy of a large sparse W would not fit)
  return W;
}

// A weight matrix with n_r rows and `cols` columns (cols < 0: any).
MatrixXd load_weights(const std::string& argument, const std::string& path, Index n_r, Index cols,
                      const std::string& cols_source) {
  const npy::Array a = load_array(argument, path);
  const MatrixXd M = matrix_argument(argument, path, a);
  if (M.rows() != n_r)
    throw ArgumentError(argument, path,
                        "shape " + shape_of(a) + " needs " + std::to_string(n_r) + " rows (n_r of --W)");
  if (cols >= 0 && M.cols() != cols)
    throw ArgumentError(argument, path,
                        "shape " + shape_of(a) + " needs " + std::to_string(cols) + " columns (" + cols_source + ")");
  return M;
}

// --leak: one number in (0, 1] or an .npy vector of 1 or n_r rates.
VectorXd parse_leak(const std::string& text, Index n_r) {
  if (const auto v = parse_number(text)) {
    if (!(*v > 0.0 && *v <= 1.0)) throw ArgumentError("--leak", text, "must be in (0, 1]");
    return VectorXd::Constant(1, *v);
  }
  if (with_extension(text) != ".npy")
    throw ArgumentError("--leak", text, "must be a number in (0, 1] or an .npy file of per-unit rates");
  const npy::Array a = load_array("--leak", text);
  const auto v = as_vector(a);
  if (!v || (v->size() != 1 && v->size() != n_r))
    throw ArgumentError("--leak", text,
                        "shape " + shape_of(a) + " must hold 1 or " + std::to_string(n_r) + " rates (n_r)");
  for (Index i = 0; i < v->size(); ++i)
    if (!((*v)(i) > 0.0 && (*v)(i) <= 1.0))
      throw ArgumentError("--leak", text,
                          "rate " + number_text((*v)(i)) + " at index " + std::to_string(i) + " is outside (0, 1]");
  return *v;
}

LeakForm parse_leak_form(const std::string& text) {
  if (text == "after") return LeakForm::After;
  if (text == "over") return LeakForm::Over;
  throw ArgumentError("--leak-form", text, "must be 'after' (2.9) or 'over' (2.10)");
}

double parse_noise_variance(const std::string& text) {
  const auto v = parse_number(text);
  if (!v || !std::isfinite(*v) || *v < 0.0) throw ArgumentError("--noise", text, "must be a variance >= 0");
  return *v;
}

template <class T>
ReservoirMatrix<T> cast_matrix(const ReservoirMatrix<double>& m) {
  if (m.empty()) return ReservoirMatrix<T>();
  return m.is_sparse() ? ReservoirMatrix<T>::from_sparse(m.to_sparse(), kernels::Storage::Sparse)
                       : ReservoirMatrix<T>::from_dense(m.to_dense(), kernels::Storage::Dense);
}

template <class T>
ReservoirOperator<T> cast_operator(const ReservoirOperator<double>& op) {
  if constexpr (std::is_same_v<T, double>) {
    return op;
  } else {
    ReservoirOperator<T> out;
    out.W = cast_matrix<T>(op.W);
    out.Win = cast_matrix<T>(op.Win);
    out.Wfb = cast_matrix<T>(op.Wfb);
    out.bias = op.bias.template cast<T>();
    out.leak = op.leak.template cast<T>();
    out.form = op.form;
    return out;
  }
}

template <class T>
std::vector<MatrixXd> run_harvest(const ReservoirOperator<double>& op_double, const std::vector<MatrixXd>& inputs,
                                  const std::vector<MatrixXd>& teacher, const kernels::HarvestNoise& options) {
  const ReservoirOperator<T> op = cast_operator<T>(op_double);
  std::vector<MatrixX<T>> u, y, x(inputs.size());
  for (const auto& m : inputs) u.push_back(m.template cast<T>());
  for (const auto& m : teacher) y.push_back(m.template cast<T>());
  kernels::harvest<T>(op, std::span<const MatrixX<T>>(u), std::span<const MatrixX<T>>(y), std::span<MatrixX<T>>(x),
                      options);
  std::vector<MatrixXd> states;
  states.reserve(x.size());
  for (const auto& m : x) states.push_back(m.template cast<double>());
  return states;
}

void harvest(const HarvestArgs& a) {
  require_output_folder("--out", a.out);

  // --- the sequences ---
  Sequences u, y;
  if (given(a.u)) u = sequences_argument("--u", a.u, load_array("--u", a.u));
  if (given(a.teacher)) y = sequences_argument("--teacher", a.teacher, load_array("--teacher", a.teacher));
  if (given(a.u) && given(a.teacher)) {
    if (u.batched != y.batched || u.items.size() != y.items.size() || u.length() != y.length())
      throw ArgumentError("--teacher", a.teacher,
                          "has " + std::to_string(y.items.size()) + " sequence(s) of " + std::to_string(y.length()) +
                              " rows, --u has " + std::to_string(u.items.size()) + " of " +
                              std::to_string(u.length()) + (u.batched != y.batched ? " (one is 3-D, one is not)" : ""));
  }
  if (a.steps_given && a.steps < 0) throw ArgumentError("--steps", std::to_string(a.steps), "must be >= 0");
  if (a.leak_given && a.leak.empty()) throw ArgumentError("--leak", "\"\"", "must be a number in (0, 1] or an .npy file");
  if (a.spec_given && a.spec.empty()) throw ArgumentError("--spec", "\"\"", "must name a TOML file");
  if (a.steps >= 0 && (given(a.u) || given(a.teacher)))
    throw ArgumentError("--steps", std::to_string(a.steps), "is only for runs without --u and --teacher");

  // --- the reservoir ---
  ReservoirOperator<double> op;
  std::unique_ptr<engine::Esn> esn;  // with --spec, for --save-weights
  double noise_variance = 0.0;
  bool use_float = a.float32;
  const Index n_i = given(a.u) ? u.width() : 0;
  const Index n_o = given(a.teacher) ? y.width() : 0;
  if (given(a.spec)) {
    for (const auto& [name, value] : {std::pair{"--W", &a.W}, {"--Win", &a.Win}, {"--bias", &a.bias}, {"--Wfb", &a.Wfb}})
      if (given(*value)) throw ArgumentError(name, *value, "cannot be combined with --spec (the spec generates it)");
    if (!fs::exists(a.spec)) throw ArgumentError("--spec", a.spec, "no such file");
    if (fs::is_directory(a.spec)) throw ArgumentError("--spec", a.spec, "is a folder, not a TOML file");
    engine::ReservoirSpec spec;
    try {
      spec = engine::load_spec_toml(a.spec);
    } catch (const InvalidArgument& e) {
      throw ArgumentError("--spec", a.spec, e.what());
    } catch (const IoError& e) {
      throw ArgumentError("--spec", a.spec, e.what());
    }
    if (spec.feedback && !given(a.teacher))
      throw ArgumentError("--spec", a.spec, "feedback = true needs --teacher (teacher forcing)");
    if (!spec.feedback && given(a.teacher))
      throw ArgumentError("--teacher", a.teacher, "is only used with feedback (the spec has feedback = false)");
    if (spec.downsample != 1)
      throw ArgumentError("--spec", a.spec,
                          "downsample = " + std::to_string(spec.downsample) +
                              " is not applied by harvest; bring --u to the reservoir rate with 'rcnav resample' "
                              "and set downsample = 1");
    esn = std::make_unique<engine::Esn>(engine::Esn::generate(spec, n_i, std::max<Index>(n_o, 1)));
    op = esn->op();
    noise_variance = spec.noise_variance;
    use_float = use_float || spec.precision == engine::Precision::Float;
  } else {
    if (!given(a.W)) throw ArgumentError("--W", "", "is required (or --spec to generate the weights)");
    if (given(a.save_weights)) throw ArgumentError("--save-weights", a.save_weights, "needs --spec");
    op.W = load_reservoir_matrix(a.W);
    const Index n_r = op.W.rows();
    if (given(a.Win) != given(a.u))
      throw ArgumentError(given(a.Win) ? "--Win" : "--u", given(a.Win) ? a.Win : a.u,
                          given(a.Win) ? "needs --u (the inputs)" : "needs --Win (the input weights)");
    if (given(a.Win)) op.Win = ReservoirMatrix<double>::from_dense(load_weights("--Win", a.Win, n_r, n_i, "n_i of --u"));
    if (given(a.Wfb) != given(a.teacher))
      throw ArgumentError(given(a.Wfb) ? "--Wfb" : "--teacher", given(a.Wfb) ? a.Wfb : a.teacher,
                          given(a.Wfb) ? "needs --teacher (teacher forcing)" : "needs --Wfb (the feedback weights)");
    if (given(a.Wfb)) op.Wfb = ReservoirMatrix<double>::from_dense(load_weights("--Wfb", a.Wfb, n_r, n_o, "n_o of --teacher"));
    if (given(a.bias)) {
      const npy::Array b = load_array("--bias", a.bias);
      const auto v = as_vector(b);
      if (!v || v->size() != n_r)
        throw ArgumentError("--bias", a.bias, "shape " + shape_of(b) + " must hold n_r = " + std::to_string(n_r) + " values");
      op.bias = *v;
    }
    op.leak = VectorXd::Constant(1, 1.0);
    op.form = LeakForm::After;
  }
  if (given(a.leak)) op.leak = parse_leak(a.leak, op.size());
  if (given(a.leak_form)) op.form = parse_leak_form(a.leak_form);
  if (given(a.noise)) noise_variance = parse_noise_variance(a.noise);
  op.validate();

  // --- the run ---
  Index T = given(a.u) ? u.length() : given(a.teacher) ? y.length() : static_cast<Index>(a.steps);
  if (T < 0) throw ArgumentError("--u", "", "is required (or --steps N for a run without inputs)");
  const std::size_t B = given(a.u) ? u.items.size() : given(a.teacher) ? y.items.size() : 1;
  // The states are held about three times (step precision, double, the output array).
  require_memory(given(a.u) ? "--u" : given(a.teacher) ? "--teacher" : "--steps",
                 given(a.u) ? a.u : given(a.teacher) ? a.teacher : std::to_string(T),
                 3.0 * 8.0 * static_cast<double>(B) * static_cast<double>(T) * static_cast<double>(op.size()),
                 fmt::format("{} x {} x {} states", B, T, op.size()));
  std::vector<MatrixXd> inputs = given(a.u) ? u.items : std::vector<MatrixXd>(B, MatrixXd(T, 0));
  const bool batched = given(a.u) ? u.batched : given(a.teacher) && y.batched;

  kernels::HarvestNoise options;
  options.noise_std = std::sqrt(noise_variance);
  options.seed = a.seed;
  const std::vector<MatrixXd> states = use_float ? run_harvest<float>(op, inputs, y.items, options)
                                                 : run_harvest<double>(op, inputs, y.items, options);

  // Outputs only after everything succeeded.
  if (given(a.save_weights)) {
    try {
      fs::create_directories(a.save_weights);
      engine::save_model(*esn, a.save_weights);
    } catch (const fs::filesystem_error& e) {
      throw ArgumentError("--save-weights", a.save_weights, e.code().message());
    } catch (const IoError& e) {
      throw ArgumentError("--save-weights", a.save_weights, e.what());
    }
  }
  save_array("--out", a.out, sequences_to_array(states, batched));
}

}  // namespace

Command add_harvest(CLI::App& root) {
  auto args = std::make_shared<HarvestArgs>();
  CLI::App* app = root.add_subcommand("harvest", "run a reservoir over input sequences and write its states");
  app->footer(
      "Output: (T, n_r) states, or (B, T, n_r) when --u is (B, T, n_i). Row n is x[n+1] from x[0] = 0,\n"
      "computed from --u row n and --teacher row n-1.");
  app->add_option("--W", args->W, "reservoir matrix (n_r, n_r): .npy, or .mtx (Matrix Market, kept sparse)");
  app->add_option("--Win", args->Win, "input weights (n_r, n_i)");
  app->add_option("--bias", args->bias, "bias (n_r,)");
  app->add_option("--Wfb", args->Wfb, "output-feedback weights (n_r, n_o); needs --teacher");
  app->add_option("--teacher", args->teacher, "teacher outputs (T, n_o) or (B, T, n_o), fed back through --Wfb");
  app->add_option("--u", args->u, "inputs (T, n_i) or (B, T, n_i); a 1-D array is (T, 1)");
  auto* steps = app->add_option("--steps", args->steps, "run length when there is neither --u nor --teacher");
  auto* spec = app->add_option("--spec", args->spec, "generate the weights from a ReservoirSpec TOML file instead of --W ...");
  app->add_option("--save-weights", args->save_weights, "with --spec: save the generated model into this folder");
  auto* leak = app->add_option("--leak", args->leak,
                  "leak rate in (0, 1], or an .npy file of n_r per-unit rates (default 1, or the spec's)");
  app->add_option("--leak-form", args->leak_form, "'after' (2.9, default) or 'over' (2.10) the nonlinearity");
  app->add_option("--noise", args->noise, "state-noise VARIANCE of (2.20) (std = sqrt); default 0, or the spec's");
  app->add_option("--seed", args->seed, "seed of the state noise (sequence b uses derive_seed(seed, {b}))")
      ->check(non_negative_integer())->capture_default_str();
  app->add_flag("--float32", args->float32, "run the reservoir step in single precision");
  app->add_option("--out", args->out, "output states (.npy)")->required();
  return {app, [args, steps, spec, leak] {
            args->steps_given = steps->count() > 0;
            args->spec_given = spec->count() > 0;
            args->leak_given = leak->count() > 0;
            harvest(*args);
          }};
}

}  // namespace rcnav::cli
