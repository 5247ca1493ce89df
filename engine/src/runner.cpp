// EsnRunner (closed-loop steps with optional output forcing) and batched free runs.
#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "rcnav/engine/esn.hpp"
#include "rcnav/kernels/error.hpp"
#include "stepper.hpp"

namespace rcnav::engine {

struct EsnRunner::Impl {
  Esn model;  // a copy shares the immutable weights: cheap, and keeps them alive
  ReadoutLayout layout;
  detail::ModelStepper stepper;
  MatrixXd z, out, fb;  // n_z x B, n_o x B, n_o x B
};

EsnRunner::EsnRunner(const Esn& model, Index batch) : impl_(std::make_unique<Impl>()) {
  if (batch < 1) throw InvalidArgument(fmt::format("batch: {} must be >= 1", batch));
  if (model.size() == 0) throw InvalidArgument("model: empty Esn");
  Impl& m = *impl_;
  m.model = model;
  m.layout = model.layout();
  m.stepper = detail::ModelStepper(model, model.outputs(), batch);
  m.z = MatrixXd::Zero(m.layout.features(), batch);
  m.out = MatrixXd::Zero(model.outputs(), batch);
  m.fb = MatrixXd::Zero(model.outputs(), batch);
}

EsnRunner::~EsnRunner() = default;
EsnRunner::EsnRunner(EsnRunner&&) noexcept = default;
EsnRunner& EsnRunner::operator=(EsnRunner&&) noexcept = default;

Index EsnRunner::batch() const noexcept { return impl_->fb.cols(); }
const Esn& EsnRunner::model() const noexcept { return impl_->model; }
const MatrixXd& EsnRunner::feedback() const noexcept { return impl_->fb; }
const MatrixXd& EsnRunner::extended_state() const noexcept { return impl_->z; }

void EsnRunner::reset() {
  impl_->stepper.visit([](auto& s) { s.x.setZero(); });
  impl_->fb.setZero();
  impl_->out.setZero();
  impl_->z.setZero();
}

void EsnRunner::set_state(const Eigen::Ref<const MatrixXd>& x, const MatrixXd& y_prev) {
  Impl& m = *impl_;
  if (x.rows() != m.model.size() || x.cols() != batch())
    throw InvalidArgument(fmt::format("state: shape {} x {}, need {} x {}", x.rows(), x.cols(),
                                      m.model.size(), batch()));
  if (y_prev.size() != 0 && (y_prev.rows() != m.model.outputs() || y_prev.cols() != batch()))
    throw InvalidArgument(fmt::format("feedback: shape {} x {}, need {} x {}", y_prev.rows(),
                                      y_prev.cols(), m.model.outputs(), batch()));
  m.stepper.visit([&](auto& s) { s.x = x.cast<typename std::decay_t<decltype(s.x)>::Scalar>(); });
  if (y_prev.size() != 0)
    m.fb = y_prev;
  else
    m.fb.setZero();
}

void EsnRunner::enable_state_noise(const std::vector<Index>& streams) {
  Impl& m = *impl_;
  if (static_cast<Index>(streams.size()) != batch())
    throw InvalidArgument(fmt::format("streams: {} entries for a batch of {}", streams.size(), batch()));
  const double variance = m.model.spec().noise_variance;
  m.stepper.visit([&](auto& s) { s.enable_noise(std::sqrt(variance), noise_seed(m.model.spec()), streams); });
}

MatrixXd EsnRunner::state() const {
  return impl_->stepper.visit([](const auto& s) -> MatrixXd { return s.x.template cast<double>(); });
}

const MatrixXd& EsnRunner::step(const Eigen::Ref<const MatrixXd>& u) {
  return step(u, OutputForcing{});
}

const MatrixXd& EsnRunner::step(const Eigen::Ref<const MatrixXd>& u, const OutputForcing& forcing) {
  Impl& m = *impl_;
  const Index n_r = m.model.size(), n_i = m.model.inputs(), n_o = m.model.outputs();
  if (u.rows() != n_i || (n_i > 0 && u.cols() != batch()))
    throw InvalidArgument(fmt::format("u: shape {} x {}, need {} x {}", u.rows(), u.cols(), n_i,
                                      batch()));
  const bool forcing_given = !forcing.mask.empty();
  if (forcing_given) {
    if (static_cast<Index>(forcing.mask.size()) != n_o)
      throw InvalidArgument(fmt::format("forcing.mask: {} entries, the model has {} outputs",
                                        forcing.mask.size(), n_o));
    if (forcing.values.rows() != n_o || forcing.values.cols() != batch())
      throw InvalidArgument(fmt::format("forcing.values: shape {} x {}, need {} x {}",
                                        forcing.values.rows(), forcing.values.cols(), n_o,
                                        batch()));
  }
  const bool all_forced =
      forcing_given && std::all_of(forcing.mask.begin(), forcing.mask.end(), [](bool f) { return f; });
  if (!m.model.trained() && !all_forced)
    throw InvalidArgument("readout: the model is not trained (only pure teacher forcing can step)");

  m.stepper.visit([&](auto& s) {
    using T = typename std::decay_t<decltype(s.x)>::Scalar;
    if (n_i > 0) s.u = u.template cast<T>();
    if (m.model.has_feedback()) s.y = m.fb.template cast<T>();
    s.step();
    if (m.layout.parts.state) m.z.topRows(n_r) = s.x.template cast<double>();
  });
  if (m.layout.parts.input && n_i > 0) m.z.middleRows(m.layout.input_offset(), n_i) = u;
  if (m.layout.parts.output) m.z.middleRows(m.layout.output_offset(), n_o) = m.fb;
  if (m.layout.parts.bias) m.z.row(m.layout.bias_offset()).setOnes();

  if (m.model.trained()) {
    const Readout& r = m.model.readout();
    r.linear(m.z, m.out);
    r.postprocess_columns(m.out);
  } else {
    m.out.setZero();
  }
  m.fb = m.out;
  if (forcing_given)
    for (Index i = 0; i < n_o; ++i)
      if (forcing.mask[static_cast<std::size_t>(i)]) m.fb.row(i) = forcing.values.row(i);
  return m.out;
}

std::vector<MatrixXd> run(const Esn& esn, std::span<const MatrixXd> inputs,
                          const RunOptions& options) {
  (void)esn.readout();  // throws if untrained
  const ReservoirSpec& spec = esn.spec();
  const Index n_o = esn.outputs(), n_i = esn.inputs();
  const bool fixed_length = n_i == 0 && options.steps >= 0;
  std::size_t runs = inputs.size();
  if (runs == 0 && fixed_length) runs = static_cast<std::size_t>(std::max<Index>(1, options.start_state.cols()));
  if (options.start_state.size() != 0 &&
      (options.start_state.rows() != esn.size() ||
       options.start_state.cols() != static_cast<Index>(runs)))
    throw InvalidArgument(fmt::format("start_state: shape {} x {}, need {} x {}",
                                      options.start_state.rows(), options.start_state.cols(),
                                      esn.size(), runs));
  if (options.start_feedback.size() != 0 &&
      (options.start_feedback.rows() != n_o || options.start_feedback.cols() != static_cast<Index>(runs)))
    throw InvalidArgument(fmt::format("start_feedback: shape {} x {}, need {} x {}",
                                      options.start_feedback.rows(), options.start_feedback.cols(),
                                      n_o, runs));
  const bool forced = !options.forced.empty();
  if (forced && static_cast<Index>(options.forced.size()) != n_o)
    throw InvalidArgument(fmt::format("forced: {} entries, the model has {} outputs",
                                      options.forced.size(), n_o));
  if (forced && options.forced_values.size() != runs)
    throw InvalidArgument(fmt::format("forced_values: {} sequences for {} runs",
                                      options.forced_values.size(), runs));

  // Bring every sequence to the reservoir rate.
  auto to_reservoir = [&](const MatrixXd& x) {
    return options.inputs_downsampled ? x : downsample(spec, x);
  };
  std::vector<MatrixXd> U(runs), F(runs);
  std::vector<Index> length(runs), original_length(runs);
  for (std::size_t s = 0; s < runs; ++s) {
    if (!fixed_length) {
      if (inputs[s].cols() != n_i)
        throw InvalidArgument(fmt::format("inputs[{}]: {} columns, the model has {} inputs", s,
                                          inputs[s].cols(), n_i));
      if (!inputs[s].allFinite())
        throw InvalidArgument(fmt::format("inputs[{}]: contains NaN or Inf", s));
      U[s] = to_reservoir(inputs[s]);
      length[s] = U[s].rows();
      original_length[s] = inputs[s].rows();
    } else {
      length[s] = options.steps;
      original_length[s] = options.inputs_downsampled ? options.steps : options.steps * std::max(1, spec.downsample);
    }
    if (forced) {
      const MatrixXd& f = options.forced_values[s];
      const Index expected = options.inputs_downsampled || fixed_length ? length[s] : original_length[s];
      if (f.cols() != n_o || f.rows() != expected)
        throw InvalidArgument(fmt::format("forced_values[{}]: shape {} x {}, need {} x {}", s,
                                          f.rows(), f.cols(), expected, n_o));
      F[s] = options.inputs_downsampled || fixed_length ? f : to_reservoir(f);
    }
  }

  std::map<Index, std::vector<std::size_t>> by_length;
  for (std::size_t s = 0; s < runs; ++s) by_length[length[s]].push_back(s);

  std::vector<MatrixXd> outputs(runs);
  for (const auto& [T, members] : by_length) {
    const auto B = static_cast<Index>(members.size());
    EsnRunner runner(esn, B);
    if (options.start_state.size() != 0 || options.start_feedback.size() != 0) {
      MatrixXd x0 = MatrixXd::Zero(esn.size(), B), y0 = MatrixXd::Zero(n_o, B);
      for (Index b = 0; b < B; ++b) {
        const auto s = static_cast<Index>(members[static_cast<std::size_t>(b)]);
        if (options.start_state.size() != 0) x0.col(b) = options.start_state.col(s);
        if (options.start_feedback.size() != 0) y0.col(b) = options.start_feedback.col(s);
      }
      runner.set_state(x0, y0);
    }
    for (std::size_t s : members) outputs[s].resize(T, n_o);
    MatrixXd u(n_i, B);
    OutputForcing forcing;
    if (forced) {
      forcing.mask = options.forced;
      forcing.values = MatrixXd::Zero(n_o, B);
    }
    for (Index t = 0; t < T; ++t) {
      for (Index b = 0; b < B; ++b) {
        const std::size_t s = members[static_cast<std::size_t>(b)];
        if (n_i > 0) u.col(b) = U[s].row(t).transpose();
        if (forced) forcing.values.col(b) = F[s].row(t).transpose();
      }
      const MatrixXd& y = runner.step(u, forcing);
      for (Index b = 0; b < B; ++b)
        outputs[members[static_cast<std::size_t>(b)]].row(t) = y.col(b).transpose();
    }
  }
  if (options.upsample)
    for (std::size_t s = 0; s < runs; ++s) outputs[s] = upsample(spec, outputs[s], original_length[s]);
  return outputs;
}

MatrixXd predict(const Esn& esn, const MatrixXd& inputs, const RunOptions& options) {
  return std::move(run(esn, std::span<const MatrixXd>(&inputs, 1), options)[0]);
}

}  // namespace rcnav::engine
