// Model folders: spec.json/spec.toml, model.json, weight .npy/.mtx files, readout.json.
#include "rcnav/engine/model_io.hpp"

#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "rcnav/engine/spec_json.hpp"
#include "rcnav/engine/version.hpp"
#include "rcnav/kernels/atomic_file.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/npy.hpp"

namespace rcnav::engine {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

void write_json(const fs::path& path, const json& j) { write_file_atomically(path, j.dump(2) + "\n"); }

json read_json(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(fmt::format("{}: cannot open for reading", path.string()));
  std::ostringstream text;
  text << in.rdbuf();
  try {
    return json::parse(text.str());
  } catch (const json::exception& e) {
    throw InvalidArgument(fmt::format("{}: malformed JSON: {}", path.string(), e.what()));
  }
}

// A required member of a JSON object, with the file and key in the error.
template <class V>
V member(const json& j, const char* key, const fs::path& file) {
  if (!j.contains(key))
    throw InvalidArgument(fmt::format("{}: missing key '{}'", file.string(), key));
  try {
    return j.at(key).get<V>();
  } catch (const json::exception&) {
    throw InvalidArgument(fmt::format("{}: key '{}' has the wrong type ({})", file.string(), key,
                                      j.at(key).dump()));
  }
}

void remove_if_present(const fs::path& path) {
  std::error_code ec;
  fs::remove(path, ec);
}

MatrixXd load_dense(const fs::path& path, Index rows, Index cols) {
  const MatrixXd m = npy::load_matrix(path);
  if (m.rows() != rows || m.cols() != cols)
    throw InvalidArgument(fmt::format("{}: shape {} x {}, expected {} x {}", path.string(), m.rows(),
                                      m.cols(), rows, cols));
  if (!m.allFinite()) throw InvalidArgument(fmt::format("{}: contains NaN or Inf", path.string()));
  return m;
}

VectorXd load_vector(const fs::path& path) {
  const npy::Array a = npy::load(path);
  if (a.shape.size() > 1 && !(a.shape.size() == 2 && (a.shape[0] == 1 || a.shape[1] == 1)))
    throw InvalidArgument(fmt::format("{}: expected a 1-D array", path.string()));
  npy::require_finite(a, path.string());
  return Eigen::Map<const VectorXd>(a.data.data(), static_cast<Index>(a.data.size()));
}

std::string storage_name(const kernels::ReservoirMatrix<double>& m) {
  return m.is_sparse() ? "sparse" : "dense";
}

// Storage recorded at save time, so that a loaded model multiplies exactly as the saved one.
kernels::Storage storage_of(const json& model, const char* matrix, const fs::path& file) {
  if (!model.contains("storage") || !model["storage"].contains(matrix)) return kernels::Storage::Auto;
  const json& v = model["storage"][matrix];
  if (v == "sparse") return kernels::Storage::Sparse;
  if (v == "dense") return kernels::Storage::Dense;
  throw InvalidArgument(fmt::format("{}: storage.{} is {}, expected \"dense\" or \"sparse\"",
                                    file.string(), matrix, v.dump()));
}

json parts_to_json(const ReadoutParts& p) {
  return {{"state", p.state}, {"input", p.input}, {"output", p.output}, {"bias", p.bias}};
}

}  // namespace

void save_model(const Esn& esn, const fs::path& folder) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw IoError(fmt::format("{}: cannot create folder: {}", folder.string(), ec.message()));
  const auto& op = esn.op();
  const bool sparse = op.W.is_sparse();

  write_json(folder / "spec.json", to_json(esn.spec()));
  save_spec_toml(folder / "spec.toml", esn.spec());
  if (sparse) {
    save_matrix_market(folder / "W.mtx", op.W.to_sparse());
    remove_if_present(folder / "W.npy");
  } else {
    npy::save_matrix(folder / "W.npy", op.W.to_dense());
    remove_if_present(folder / "W.mtx");
  }
  if (esn.inputs() > 0)
    npy::save_matrix(folder / "Win.npy", op.Win.to_dense());
  else
    remove_if_present(folder / "Win.npy");
  if (esn.has_feedback())
    npy::save_matrix(folder / "Wfb.npy", op.Wfb.to_dense());
  else
    remove_if_present(folder / "Wfb.npy");
  if (op.bias.size() > 0)
    npy::save_vector(folder / "bias.npy", op.bias);
  else
    remove_if_present(folder / "bias.npy");
  npy::save_vector(folder / "leak.npy", op.leak);

  if (esn.trained()) {
    const Readout& r = esn.readout();
    // Files hold readouts as (features, outputs), as `rcnav train` writes them: Y = Z @ Wout.
    npy::save_matrix(folder / "Wout.npy", MatrixXd(r.weights.transpose()));
    const ReadoutLayout& l = r.layout;
    json segments = json::array();
    if (l.parts.state) segments.push_back({{"part", "state"}, {"offset", 0}, {"size", l.n_r}});
    if (l.parts.input)
      segments.push_back({{"part", "input"}, {"offset", l.input_offset()}, {"size", l.n_i}});
    if (l.parts.output)
      segments.push_back({{"part", "output"}, {"offset", l.output_offset()}, {"size", l.n_o}});
    if (l.parts.bias) segments.push_back({{"part", "bias"}, {"offset", l.bias_offset()}, {"size", 1}});
    write_json(folder / "readout.json", {{"parts", parts_to_json(l.parts)},
                                         {"features", l.features()},
                                         {"Wout_shape", {"features", "outputs"}},
                                         {"segments", segments},
                                         {"output_function", to_string(r.function)},
                                         {"threshold", r.threshold}});
  } else {
    remove_if_present(folder / "Wout.npy");
    remove_if_present(folder / "readout.json");
  }
  // Written last: a folder with a model.json describes complete files.
  write_json(folder / "model.json", {{"format", "rcnav-esn"},
                                     {"format_version", kModelFormatVersion},
                                     {"rcnav_version", version()},
                                     {"n_reservoir", esn.size()},
                                     {"n_inputs", esn.inputs()},
                                     {"n_outputs", esn.outputs()},
                                     {"W_file", sparse ? "W.mtx" : "W.npy"},
                                     {"leak_form", to_string(op.form)},
                                     {"storage", {{"W", storage_name(op.W)},
                                                  {"Win", storage_name(op.Win)},
                                                  {"Wfb", storage_name(op.Wfb)}}},
                                     {"feedback", esn.has_feedback()},
                                     {"bias", op.bias.size() > 0},
                                     {"trained", esn.trained()}});
}

Esn load_model(const fs::path& folder) {
  const fs::path model_file = folder / "model.json";
  const json model = read_json(model_file);
  if (member<std::string>(model, "format", model_file) != "rcnav-esn")
    throw InvalidArgument(fmt::format("{}: format is not rcnav-esn", model_file.string()));
  const int format_version = member<int>(model, "format_version", model_file);
  if (format_version < 1 || format_version > kModelFormatVersion)
    throw InvalidArgument(fmt::format("{}: format_version {} is not supported (this rcnav reads {})",
                                      model_file.string(), format_version, kModelFormatVersion));
  const auto n_r = member<Index>(model, "n_reservoir", model_file);
  const auto n_i = member<Index>(model, "n_inputs", model_file);
  const auto n_o = member<Index>(model, "n_outputs", model_file);
  const auto W_file = member<std::string>(model, "W_file", model_file);
  if (W_file != "W.npy" && W_file != "W.mtx")
    throw InvalidArgument(fmt::format("{}: W_file '{}' must be W.npy or W.mtx", model_file.string(), W_file));

  const ReservoirSpec spec = spec_from_json(read_json(folder / "spec.json"), (folder / "spec.json").string());
  ExternalWeights w;
  w.W = load_weight_matrix(folder / W_file);
  if (const kernels::Storage st = storage_of(model, "W", model_file); st != kernels::Storage::Auto)
    w.W = W_file == "W.mtx" ? kernels::ReservoirMatrix<double>::from_sparse(w.W.to_sparse(), st)
                            : kernels::ReservoirMatrix<double>::from_dense(w.W.to_dense(), st);
  if (w.W.rows() != n_r || w.W.cols() != n_r)
    throw InvalidArgument(fmt::format("{}: shape {} x {}, model.json says n_reservoir = {}",
                                      (folder / W_file).string(), w.W.rows(), w.W.cols(), n_r));
  if (n_i > 0)
    w.Win = kernels::ReservoirMatrix<double>::from_dense(load_dense(folder / "Win.npy", n_r, n_i),
                                                         storage_of(model, "Win", model_file));
  if (member<bool>(model, "feedback", model_file))
    w.Wfb = kernels::ReservoirMatrix<double>::from_dense(load_dense(folder / "Wfb.npy", n_r, n_o),
                                                         storage_of(model, "Wfb", model_file));
  if (member<bool>(model, "bias", model_file)) w.bias = load_vector(folder / "bias.npy");
  w.leak = load_vector(folder / "leak.npy");
  Esn esn = Esn::from_weights(spec, std::move(w), n_o);

  if (member<bool>(model, "trained", model_file)) {
    const fs::path readout_file = folder / "readout.json";
    const json r = read_json(readout_file);
    const json parts = member<json>(r, "parts", readout_file);
    Readout readout;
    readout.layout = esn.layout();
    const ReadoutParts saved{member<bool>(parts, "state", readout_file),
                             member<bool>(parts, "input", readout_file),
                             member<bool>(parts, "output", readout_file),
                             member<bool>(parts, "bias", readout_file)};
    if (!(saved == readout.layout.parts))
      throw InvalidArgument(fmt::format("{}: parts disagree with the readout_* fields of spec.json",
                                        readout_file.string()));
    ReservoirSpec probe;
    set_field(probe, "output_function", member<std::string>(r, "output_function", readout_file));
    readout.function = probe.output_function;
    readout.threshold = member<double>(r, "threshold", readout_file);
    // Format 1 stored Wout as (outputs, features); format 2 stores (features, outputs).
    const Index n_z = readout.layout.features();
    readout.weights = format_version == 1 ? load_dense(folder / "Wout.npy", n_o, n_z)
                                          : MatrixXd(load_dense(folder / "Wout.npy", n_z, n_o).transpose());
    esn.set_readout(std::move(readout));
  }
  return esn;
}

}  // namespace rcnav::engine
