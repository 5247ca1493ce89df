// Esn: generation of the random weights from a spec, external weights, readout installation.
#include "rcnav/engine/esn.hpp"

#include <fmt/format.h>

#include "random_weights.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/spectral.hpp"

namespace rcnav::engine {
namespace {

using kernels::ReservoirMatrix;
using Triplets = std::vector<Eigen::Triplet<double>>;

// Above this fraction of nonzeros W is built and rescaled dense, below it sparse.
constexpr double kDenseGenerationFraction = 0.2;

ReservoirMatrix<double> generate_W(const ReservoirSpec& spec) {
  const Index n = spec.size;
  Rng rng(derive_seed(spec.seed, {seed_purpose::W}));
  const Triplets t = detail::random_connections(n, n, spec.reservoir_fraction, spec.distribution,
                                                1.0, rng);
  Eigen::SparseMatrix<double> S(n, n);
  S.setFromTriplets(t.begin(), t.end());
  const bool rescale = spec.spectral_radius > 0.0 && !t.empty();
  if (spec.reservoir_fraction > kDenseGenerationFraction) {
    MatrixXd D = MatrixXd(S);
    if (rescale)
      kernels::rescale_to_spectral_radius(D, spec.spectral_radius);
    else
      D.setZero();
    return ReservoirMatrix<double>::from_dense(D);
  }
  if (rescale)
    kernels::rescale_to_spectral_radius(S, spec.spectral_radius);
  else
    S.setZero();
  return ReservoirMatrix<double>::from_sparse(S);
}

ReservoirMatrix<double> generate_connections(Index rows, Index cols, double fraction,
                                             double scale, const ReservoirSpec& spec,
                                             std::uint64_t purpose) {
  Rng rng(derive_seed(spec.seed, {purpose}));
  return ReservoirMatrix<double>::from_triplets(
      rows, cols, detail::random_connections(rows, cols, fraction, spec.distribution, scale, rng));
}

ReservoirMatrix<float> to_float(const ReservoirMatrix<double>& m) {
  if (m.empty()) return {};
  if (m.is_sparse()) return ReservoirMatrix<float>::from_sparse(m.to_sparse(), kernels::Storage::Sparse);
  return ReservoirMatrix<float>::from_dense(m.to_dense(), kernels::Storage::Dense);
}

}  // namespace

Esn Esn::generate(const ReservoirSpec& spec, Index n_inputs, Index n_outputs) {
  spec.validate();
  if (n_inputs < 0) throw InvalidArgument(fmt::format("n_inputs: {} must be >= 0", n_inputs));
  if (n_outputs < 0) throw InvalidArgument(fmt::format("n_outputs: {} must be >= 0", n_outputs));
  if (spec.feedback && n_outputs == 0)
    throw InvalidArgument("feedback: true needs at least one output");
  const Index n = spec.size;
  ExternalWeights w;
  w.W = generate_W(spec);
  if (n_inputs > 0)
    w.Win = generate_connections(n, n_inputs, spec.input_fraction, spec.input_scaling, spec,
                                 seed_purpose::Win);
  if (spec.feedback)
    w.Wfb = generate_connections(n, n_outputs, spec.feedback_fraction, spec.feedback_scaling,
                                 spec, seed_purpose::Wfb);
  if (spec.bias)
    w.bias = generate_connections(n, 1, spec.bias_fraction, spec.bias_scaling, spec,
                                  seed_purpose::Bias)
                 .to_dense()
                 .col(0);
  w.leak = spec.leak_rates();
  // Win must exist with 0 columns to carry n_i = 0; an empty ReservoirMatrix means exactly that.
  return from_weights(spec, std::move(w), n_outputs);
}

Esn Esn::from_weights(ReservoirSpec spec, ExternalWeights w, Index n_outputs) {
  const Index n = w.W.rows();
  if (n < 1 || w.W.cols() != n)
    throw InvalidArgument(fmt::format("W: shape {} x {} must be square and non-empty",
                                      w.W.rows(), w.W.cols()));
  if (!w.Win.empty() && w.Win.rows() != n)
    throw InvalidArgument(fmt::format("Win: {} rows, W has {}", w.Win.rows(), n));
  if (!w.Wfb.empty() && (w.Wfb.rows() != n || w.Wfb.cols() != n_outputs))
    throw InvalidArgument(fmt::format("Wfb: shape {} x {} must be {} x {}", w.Wfb.rows(),
                                      w.Wfb.cols(), n, n_outputs));
  if (w.bias.size() != 0 && w.bias.size() != n)
    throw InvalidArgument(fmt::format("bias: {} values, W has {} rows", w.bias.size(), n));
  if (n_outputs < 0) throw InvalidArgument(fmt::format("n_outputs: {} must be >= 0", n_outputs));
  spec.size = n;
  spec.feedback = !w.Wfb.empty();
  spec.bias = w.bias.size() != 0;
  if (w.leak.size() == 0) w.leak = spec.leak_rates();
  if (w.leak.size() != 1 && w.leak.size() != n)
    throw InvalidArgument(fmt::format("leak: {} rates, need 1 or {}", w.leak.size(), n));
  spec.validate();

  auto op = std::make_shared<kernels::ReservoirOperator<double>>();
  op->W = std::move(w.W);
  op->Win = std::move(w.Win);
  op->Wfb = std::move(w.Wfb);
  op->bias = std::move(w.bias);
  op->form = spec.leak_form;
  op->leak = std::move(w.leak);
  op->validate();

  Esn esn;
  esn.spec_ = std::move(spec);
  esn.n_r_ = n;
  esn.n_i_ = op->Win.empty() ? 0 : op->Win.cols();
  esn.n_o_ = n_outputs;
  if (esn.spec_.precision == Precision::Float) {
    auto f = std::make_shared<kernels::ReservoirOperator<float>>();
    f->W = to_float(op->W);
    f->Win = to_float(op->Win);
    f->Wfb = to_float(op->Wfb);
    f->bias = op->bias.cast<float>();
    f->form = op->form;
    f->leak = op->leak.cast<float>();
    esn.op_f_ = std::move(f);
  }
  esn.op_ = std::move(op);
  return esn;
}

std::uint64_t noise_seed(const ReservoirSpec& spec) noexcept {
  return derive_seed(spec.seed, {seed_purpose::StateNoise});
}

const kernels::ReservoirOperator<float>& Esn::op_float() const {
  if (!op_f_) throw InvalidArgument("precision: the model is not float");
  return *op_f_;
}

ReadoutLayout Esn::layout() const noexcept {
  return ReadoutLayout{ReadoutParts::from_spec(spec_), n_r_, n_i_, n_o_};
}

const Readout& Esn::readout() const {
  if (!readout_) throw InvalidArgument("readout: the model is not trained");
  return *readout_;
}

void Esn::set_readout(Readout readout) {
  const ReadoutLayout expected = layout();
  if (!(readout.layout.parts == expected.parts) || readout.layout.n_r != n_r_ ||
      readout.layout.n_i != n_i_ || readout.layout.n_o != n_o_)
    throw InvalidArgument("readout: layout does not match the model's spec and sizes");
  if (readout.weights.rows() != n_o_ || readout.weights.cols() != expected.features())
    throw InvalidArgument(fmt::format("readout: Wout is {} x {}, need {} x {}",
                                      readout.weights.rows(), readout.weights.cols(), n_o_,
                                      expected.features()));
  readout_ = std::make_shared<const Readout>(std::move(readout));
}

}  // namespace rcnav::engine
