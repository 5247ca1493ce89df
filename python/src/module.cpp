// rcnav._core: the pybind11 bindings of rcnav's kernels and engine (docs/python.md).
//
// The Python package rcnav (python/rcnav/__init__.py) wraps these in a scikit-learn style API
// (rcnav.ESN); everything here is a thin layer over the C++ functions of the same name.
//
// Arrays: time along rows, shape (T, n), float64. Results are the engine's column-major
// matrices handed to NumPy without a copy (Fortran-ordered arrays). Arguments that the C++
// side takes as Eigen::Ref (ridge, sfa, fastica, transform) map Fortran-ordered float64
// arrays without a copy; other layouts and dtypes are converted (one copy). The engine's ESN
// entry points take MatrixXd, so their inputs are always copied once.
//
// Errors: rcnav::InvalidArgument -> ValueError, rcnav::IoError -> OSError,
// rcnav::NumericalError -> rcnav.NumericalError (an ArithmeticError), each with the C++
// one-line message. The GIL is released while the engine runs.
#include <filesystem>
#include <string>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "rcnav/engine/datasets.hpp"
#include "rcnav/engine/esn.hpp"
#include "rcnav/engine/grc.hpp"
#include "rcnav/engine/model_io.hpp"
#include "rcnav/engine/readout.hpp"
#include "rcnav/engine/reservoir_spec.hpp"
#include "rcnav/engine/version.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/fastica.hpp"
#include "rcnav/kernels/ridge.hpp"
#include "rcnav/kernels/sfa.hpp"
#include "rcnav/kernels/threading.hpp"

namespace py = pybind11;

namespace {

using rcnav::Index;
using rcnav::MatrixXd;
using rcnav::VectorXd;
using rcnav::engine::Esn;
using rcnav::engine::ReservoirSpec;
using Sequences = std::vector<MatrixXd>;
using ConstRef = Eigen::Ref<const MatrixXd>;

// A copy of the matrix as double (the reservoir operator is always held in double too).
MatrixXd dense(const rcnav::kernels::ReservoirMatrix<double>& m, Index rows) {
  if (m.empty()) return MatrixXd(rows, 0);
  return m.to_dense();
}

py::dict train_report(const rcnav::engine::TrainReport& r) {
  py::dict d;
  d["samples"] = r.samples;
  d["train_nmse"] = r.train_nmse;
  d["ridge"] = r.lambda;
  d["solver"] = std::string(rcnav::kernels::to_string(r.solver));
  d["condition"] = r.condition;
  return d;
}

void require_sequences(const Sequences& s, const char* name) {
  if (s.empty()) throw rcnav::InvalidArgument(std::string(name) + ": no sequences given");
}

// The `steps` free-running steps after teacher-forcing the fed-back outputs with `prime`
// (rows 0..T0-1 of the signal, T0 >= 0): returns the predictions of rows T0..T0+steps-1.
// `prime_inputs` (T0 x n_i) and `inputs` (steps x n_i) drive a model with external inputs.
MatrixXd generate_after_prime(const Esn& model, Index steps, const MatrixXd& prime, const MatrixXd& prime_inputs,
                              const MatrixXd& inputs) {
  using namespace rcnav::engine;
  if (!model.has_feedback())
    throw rcnav::InvalidArgument("generate: the model has no output feedback; build it with feedback = true");
  if (!model.trained()) throw rcnav::InvalidArgument("generate: the model is not trained");
  if (model.spec().downsample != 1)
    throw rcnav::InvalidArgument("generate: downsample = " + std::to_string(model.spec().downsample) +
                                 "; a generative run needs downsample = 1 (it runs at the reservoir rate)");
  if (steps < 0) throw rcnav::InvalidArgument("steps: " + std::to_string(steps) + " must be >= 0");
  const Index n_i = model.inputs(), n_o = model.outputs();
  if (prime.size() != 0 && prime.cols() != n_o)
    throw rcnav::InvalidArgument("prime: " + std::to_string(prime.cols()) + " columns, the model has " +
                                 std::to_string(n_o) + " outputs");
  GenerateOptions free;
  free.steps = steps;
  if (prime.rows() > 0) {
    const MatrixXd u0 = n_i == 0 ? MatrixXd(prime.rows(), 0) : prime_inputs;
    if (n_i > 0 && (u0.rows() != prime.rows() || u0.cols() != n_i))
      throw rcnav::InvalidArgument("prime_inputs: shape " + std::to_string(u0.rows()) + " x " +
                                   std::to_string(u0.cols()) + ", need " + std::to_string(prime.rows()) + " x " +
                                   std::to_string(n_i));
    const SituatedState s = drive(model, u0, prime);
    free.start_state = s.x;
    free.start_feedback = s.feedback;
  }
  if (n_i > 0 && (inputs.rows() != steps || inputs.cols() != n_i))
    throw rcnav::InvalidArgument("inputs: shape " + std::to_string(inputs.rows()) + " x " +
                                 std::to_string(inputs.cols()) + ", need " + std::to_string(steps) + " x " +
                                 std::to_string(n_i) + " (the model has inputs)");
  const MatrixXd u = n_i == 0 ? MatrixXd() : inputs;
  return std::move(generate(model, u, MatrixXd(), ForcingSchedule::all_free(), free).outputs.front());
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "rcnav's C++ kernels and engine (use the rcnav package, docs/python.md)";
  m.attr("__version__") = rcnav::version();

  py::register_exception<rcnav::NumericalError>(m, "NumericalError", PyExc_ArithmeticError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const rcnav::InvalidArgument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const rcnav::IoError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });

  // --- ReservoirSpec, by field name (the TOML / spec.json keys of docs/engine.md) ---
  py::class_<ReservoirSpec>(m, "Spec", "rcnav::engine::ReservoirSpec: every hyper-parameter of an ESN")
      .def(py::init<>(), "the engine's defaults (docs/engine.md, 'ReservoirSpec fields')")
      .def_static("fields", &rcnav::engine::spec_field_names, "names of all fields, in declaration order")
      .def("set", [](ReservoirSpec& s, const std::string& name, const std::string& text) {
        rcnav::engine::set_field(s, name, text);
      }, py::arg("name"), py::arg("value"), "sets a field from TOML value text ('0.6', 'true', 'binary')")
      .def("get", [](const ReservoirSpec& s, const std::string& name) { return rcnav::engine::get_field(s, name); },
           py::arg("name"), "a field's value as TOML value text")
      .def("validate", &ReservoirSpec::validate, "raises ValueError naming the first bad field")
      .def("to_toml", [](const ReservoirSpec& s) { return rcnav::engine::to_toml(s); })
      .def_static("from_toml", [](const std::string& text) { return rcnav::engine::parse_spec_toml(text, "spec"); },
                  py::arg("text"))
      .def("__eq__", [](const ReservoirSpec& a, const ReservoirSpec& b) { return a == b; })
      .def("__copy__", [](const ReservoirSpec& s) { return s; })
      .def("__repr__", [](const ReservoirSpec& s) { return "rcnav.Spec(size=" + std::to_string(s.size) + ", ...)"; });

  // --- the model ---
  py::class_<Esn>(m, "Model", "rcnav::engine::Esn: reservoir weights, spec and (once trained) the readout")
      .def_static("from_spec", &Esn::generate, py::arg("spec"), py::arg("inputs"), py::arg("outputs"),
                  py::call_guard<py::gil_scoped_release>(),
                  "Esn::generate: draws the weights from spec.seed (bit-identical for the same spec and sizes)")
      .def_static("from_weights",
          [](ReservoirSpec spec, const MatrixXd& W, const MatrixXd& Win, const MatrixXd& Wfb, const VectorXd& bias,
             const VectorXd& leak, Index outputs) {
            rcnav::engine::ExternalWeights w;
            using RM = rcnav::kernels::ReservoirMatrix<double>;
            w.W = RM::from_dense(W);
            if (Win.size() != 0) w.Win = RM::from_dense(Win);
            if (Wfb.size() != 0) w.Wfb = RM::from_dense(Wfb);
            w.bias = bias;
            w.leak = leak;
            return Esn::from_weights(std::move(spec), std::move(w), outputs);
          },
          py::arg("spec"), py::arg("W"), py::arg("Win"), py::arg("Wfb"), py::arg("bias"), py::arg("leak"),
          py::arg("outputs"), py::call_guard<py::gil_scoped_release>())
      .def_static("load", [](const std::filesystem::path& dir) { return rcnav::engine::load_model(dir); },
                  py::arg("dir"), py::call_guard<py::gil_scoped_release>(),
                  "reads a model folder (rcnav::engine::load_model; format 1 and 2)")
      .def("save", [](const Esn& e, const std::filesystem::path& dir) { rcnav::engine::save_model(e, dir); },
           py::arg("dir"), py::call_guard<py::gil_scoped_release>(), "writes a model folder (save_model)")
      .def_property_readonly("spec", [](const Esn& e) { return ReservoirSpec(e.spec()); }, "a copy of the spec")
      .def_property_readonly("size", &Esn::size)
      .def_property_readonly("inputs", &Esn::inputs)
      .def_property_readonly("outputs", &Esn::outputs)
      .def_property_readonly("has_feedback", &Esn::has_feedback)
      .def_property_readonly("needs_teacher", &Esn::needs_teacher)
      .def_property_readonly("trained", &Esn::trained)
      .def_property_readonly("W", [](const Esn& e) { return dense(e.op().W, e.size()); }, "n_r x n_r (a dense copy)")
      .def_property_readonly("Win", [](const Esn& e) { return dense(e.op().Win, e.size()); }, "n_r x n_i")
      .def_property_readonly("Wfb", [](const Esn& e) { return dense(e.op().Wfb, e.size()); }, "n_r x n_o")
      .def_property_readonly("bias", [](const Esn& e) { return VectorXd(e.op().bias); }, "n_r, or empty")
      .def_property_readonly("leak", [](const Esn& e) { return VectorXd(e.op().leak); }, "1 or n_r rates")
      .def_property_readonly("leak_form", [](const Esn& e) { return rcnav::engine::to_string(e.op().form); })
      .def_property_readonly("Wout", [](const Esn& e) { return MatrixXd(e.readout().weights.transpose()); },
                             "n_z x n_o, (features, outputs): Y = Z @ Wout, as in model folders")
      .def_property_readonly("features", [](const Esn& e) { return e.layout().features(); })
      .def_property_readonly("feature_names",
          [](const Esn& e) {
            const auto layout = e.layout();
            std::vector<std::string> names;
            for (Index i = 0; i < layout.features(); ++i) names.push_back(layout.column_name(i));
            return names;
          },
          "what each column of z is: 'state k', 'input k', 'output feedback k', 'bias'")
      .def("_train",
          [](Esn& e, const Sequences& inputs, const Sequences& targets) {
            require_sequences(targets, "targets");
            py::gil_scoped_release release;
            return rcnav::engine::train(e, inputs, targets);
          },
          py::arg("inputs"), py::arg("targets"),
          "rcnav::engine::train: teacher-forced harvest, warm-up dropped, ridge readout installed")
      .def("_harvest",
          [](const Esn& e, const Sequences& inputs, const Sequences& teacher, bool extended) {
            require_sequences(inputs, "inputs");
            rcnav::engine::HarvestOptions o;
            o.extended = extended;
            py::gil_scoped_release release;
            return rcnav::engine::harvest(e, inputs, teacher, o);
          },
          py::arg("inputs"), py::arg("teacher") = Sequences{}, py::arg("extended") = false,
          "states x (or z when extended) per sequence, from x = 0, teacher-forced when given")
      .def("_run",
          [](const Esn& e, const Sequences& inputs, Index steps) {
            require_sequences(inputs, "inputs");
            rcnav::engine::RunOptions o;
            o.steps = steps;
            py::gil_scoped_release release;
            return rcnav::engine::run(e, inputs, o);
          },
          py::arg("inputs"), py::arg("steps") = -1, "free run (outputs fed back) of every sequence: outputs")
      .def("_generate",
          [](const Esn& e, Index steps, const MatrixXd& prime, const MatrixXd& prime_inputs, const MatrixXd& inputs) {
            py::gil_scoped_release release;
            return generate_after_prime(e, steps, prime, prime_inputs, inputs);
          },
          py::arg("steps"), py::arg("prime"), py::arg("prime_inputs"), py::arg("inputs"),
          "teacher-forced prime, then `steps` free steps: the predicted rows after the prime");

  py::class_<rcnav::engine::TrainReport>(m, "TrainReport")
      .def_readonly("samples", &rcnav::engine::TrainReport::samples)
      .def_readonly("train_nmse", &rcnav::engine::TrainReport::train_nmse)
      .def_readonly("ridge", &rcnav::engine::TrainReport::lambda)
      .def_property_readonly("solver", [](const rcnav::engine::TrainReport& r) {
        return std::string(rcnav::kernels::to_string(r.solver));
      })
      .def_readonly("condition", &rcnav::engine::TrainReport::condition)
      .def("as_dict", &train_report);

  // --- threads (kernels/threading.hpp) ---
  m.def("set_thread_count", &rcnav::set_thread_count, py::arg("threads"),
        "threads for TBB and OpenMP (0 = all hardware threads); returns the count in force");
  m.def("thread_count", &rcnav::thread_count);

  // --- kernels ---
  m.def("ridge",
      [](const ConstRef& X, const ConstRef& Y, double lam, std::vector<Index> unpenalized, bool allow_singular) {
        rcnav::kernels::RidgeOptions o;
        o.lambda = lam;
        o.unpenalized = std::move(unpenalized);
        o.allow_singular = allow_singular;
        if (X.rows() != Y.rows())
          throw rcnav::InvalidArgument("Y: " + std::to_string(Y.rows()) + " rows (time steps), X has " +
                                       std::to_string(X.rows()));
        py::gil_scoped_release release;
        return rcnav::kernels::ridge_fit(X, Y, o);
      },
      py::arg("X"), py::arg("Y"), py::arg("lam"), py::arg("unpenalized") = std::vector<Index>{},
      py::arg("allow_singular") = false,
      "W (features x outputs) minimising |X W - Y|^2 + lam |W|^2 over the penalised columns");

  using rcnav::kernels::SfaModel;
  py::class_<SfaModel>(m, "SfaModel", "linear SFA (kernels/sfa.hpp): slowest output first")
      .def_property_readonly("mean", &SfaModel::mean)
      .def_property_readonly("scale", &SfaModel::scale)
      .def_property_readonly("weights", &SfaModel::weights, "n x K, acting on (x - mean) / scale")
      .def_property_readonly("delta", &SfaModel::delta)
      .def_property_readonly("dropped_dimensions", &SfaModel::dropped_dimensions)
      .def("transform", &SfaModel::transform, py::arg("X"), py::call_guard<py::gil_scoped_release>());
  m.def("sfa",
      [](const ConstRef& X, Index out_dim, double relative_cutoff, double negative_tolerance) {
        rcnav::kernels::SfaOptions o;
        o.out_dim = out_dim;
        o.relative_cutoff = relative_cutoff;
        o.negative_tolerance = negative_tolerance;
        o.validate();
        py::gil_scoped_release release;
        return rcnav::kernels::fit_sfa(X, o);
      },
      py::arg("X"), py::arg("out_dim"), py::arg("relative_cutoff") = rcnav::kernels::SfaOptions{}.relative_cutoff,
      py::arg("negative_tolerance") = rcnav::kernels::SfaOptions{}.negative_tolerance);

  using rcnav::kernels::FastIcaModel;
  py::class_<FastIcaModel>(m, "FastIcaModel", "FastICA (kernels/fastica.hpp): units by kurtosis, highest first")
      .def_property_readonly("mean", &FastIcaModel::mean)
      .def_property_readonly("unmixing", &FastIcaModel::unmixing, "K x n: s = unmixing (x - mean)")
      .def_property_readonly("kurtosis", &FastIcaModel::kurtosis)
      .def_property_readonly("iterations", &FastIcaModel::iterations)
      .def_property_readonly("converged", &FastIcaModel::converged)
      .def("transform", &FastIcaModel::transform, py::arg("X"), py::call_guard<py::gil_scoped_release>());
  m.def("fastica",
      [](const ConstRef& X, Index components, const std::string& fun, const std::string& decorrelation,
         double tolerance, int max_iterations, std::uint64_t seed, double relative_cutoff) {
        rcnav::kernels::FastIcaOptions o;
        o.components = components;
        o.fun = rcnav::kernels::ica_nonlinearity_from_name(fun);
        o.decorrelation = rcnav::kernels::ica_decorrelation_from_name(decorrelation);
        o.tolerance = tolerance;
        o.max_iterations = max_iterations;
        o.seed = seed;
        o.relative_cutoff = relative_cutoff;
        o.validate();
        py::gil_scoped_release release;
        return rcnav::kernels::fit_fastica(X, o);
      },
      py::arg("X"), py::arg("components"), py::arg("fun") = "pow3", py::arg("decorrelation") = "symmetric",
      py::arg("tolerance") = rcnav::kernels::FastIcaOptions{}.tolerance,
      py::arg("max_iterations") = rcnav::kernels::FastIcaOptions{}.max_iterations, py::arg("seed") = 0,
      py::arg("relative_cutoff") = rcnav::kernels::FastIcaOptions{}.relative_cutoff);

  // --- benchmark series (engine/datasets.hpp): rcnav.datasets ---
  py::module_ ds = m.def_submodule("datasets", "benchmark series of the engine (docs/engine.md)");
  ds.def(
      "mackey_glass",
      [](Index samples, double tau, double beta, double gamma, double exponent, double dt, int subsample,
         double x0) {
        rcnav::engine::MackeyGlassOptions o;
        o.tau = tau, o.beta = beta, o.gamma = gamma, o.exponent = exponent, o.dt = dt;
        o.subsample = subsample, o.x0 = x0;
        return rcnav::engine::mackey_glass(samples, o);
      },
      "Mackey-Glass by forward Euler from a constant history, one sample every `subsample` steps",
      py::arg("samples"), py::arg("tau") = 17.0, py::arg("beta") = 0.2, py::arg("gamma") = 0.1,
      py::arg("exponent") = 10.0, py::arg("dt") = 0.1, py::arg("subsample") = 10, py::arg("x0") = 1.2);
  ds.def(
      "narma",
      [](Index samples, int order, std::uint64_t seed) {
        rcnav::engine::NarmaOptions o;
        o.order = order, o.seed = seed;
        const auto s = rcnav::engine::narma(samples, o);
        return py::make_tuple(s.u, s.y);
      },
      "NARMA of the given order: returns (u, y)", py::arg("samples"), py::arg("order") = 10,
      py::arg("seed") = 1);
  ds.def("memory_capacity_input", &rcnav::engine::memory_capacity_input,
         "u ~ U[-0.8, 0.8] (Jaeger 2002)", py::arg("samples"), py::arg("seed") = 1);
}
