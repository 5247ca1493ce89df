// Generative reservoir computing: forcing schedules, training by teacher forcing with state
// noise, batched generative runs with per-step, per-run forced/free nodes.
#include "rcnav/engine/grc.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "rcnav/kernels/error.hpp"

namespace rcnav::engine {
namespace {

void check_mask_size(const std::vector<bool>& m, Index nodes, const char* what) {
  if (static_cast<Index>(m.size()) != nodes)
    throw InvalidArgument(fmt::format("{}: {} entries, the model has {} generative nodes", what, m.size(), nodes));
}

void fill_constant(const std::vector<bool>& m, Index nodes, NodeMask& mask, const char* what) {
  check_mask_size(m, nodes, what);
  for (Index i = 0; i < nodes; ++i) mask.row(i).setConstant(m[static_cast<std::size_t>(i)]);
}

}  // namespace

// --- ForcingSchedule ---

ForcingSchedule::ForcingSchedule() : fill_([](Index, NodeMask& m) { m.setConstant(false); }) {}

ForcingSchedule ForcingSchedule::all_free() { return ForcingSchedule(); }

ForcingSchedule ForcingSchedule::all_forced() {
  return ForcingSchedule([](Index, NodeMask& m) { m.setConstant(true); });
}

ForcingSchedule ForcingSchedule::constant(std::vector<bool> forced) {
  return ForcingSchedule([f = std::move(forced)](Index, NodeMask& m) { fill_constant(f, m.rows(), m, "forced"); });
}

ForcingSchedule ForcingSchedule::switch_at(Index step, std::vector<bool> before, std::vector<bool> after) {
  if (step < 0) throw InvalidArgument(fmt::format("switch step: {} must be >= 0", step));
  if (before.size() != after.size())
    throw InvalidArgument(fmt::format("switch masks: {} entries before, {} after", before.size(), after.size()));
  return ForcingSchedule([step, b = std::move(before), a = std::move(after)](Index t, NodeMask& m) {
    fill_constant(t < step ? b : a, m.rows(), m, t < step ? "forced before the switch" : "forced after the switch");
  });
}

ForcingSchedule ForcingSchedule::per_step(NodeMask steps_by_nodes) {
  return ForcingSchedule([s = std::move(steps_by_nodes)](Index t, NodeMask& m) {
    if (s.cols() != m.rows())
      throw InvalidArgument(fmt::format("per-step mask: {} columns, the model has {} generative nodes", s.cols(),
                                        m.rows()));
    if (t >= s.rows())
      throw InvalidArgument(fmt::format("per-step mask: {} rows, the run reached step {}", s.rows(), t));
    for (Index b = 0; b < m.cols(); ++b) m.col(b) = s.row(t).transpose();
  });
}

ForcingSchedule ForcingSchedule::per_run(NodeMask nodes_by_runs) {
  return ForcingSchedule([s = std::move(nodes_by_runs)](Index, NodeMask& m) {
    if (s.rows() != m.rows() || s.cols() != m.cols())
      throw InvalidArgument(fmt::format("per-run mask: shape {} x {}, need {} x {} (nodes x runs)", s.rows(),
                                        s.cols(), m.rows(), m.cols()));
    m = s;
  });
}

ForcingSchedule ForcingSchedule::from_callback(Callback fill) {
  if (!fill) throw InvalidArgument("forcing callback: empty function");
  return ForcingSchedule(std::move(fill));
}

void ForcingSchedule::fill(Index step, Index nodes, Index runs, NodeMask& mask) const {
  mask.resize(nodes, runs);
  fill_(step, mask);
  if (mask.rows() != nodes || mask.cols() != runs)
    throw InvalidArgument(fmt::format("forcing callback: resized the mask to {} x {}, need {} x {}", mask.rows(),
                                      mask.cols(), nodes, runs));
}

// --- model ---

Esn make_generative(const ReservoirSpec& spec, Index inputs, Index nodes) {
  if (!spec.feedback)
    throw InvalidArgument("feedback: false, a generative model feeds its nodes back (set feedback = true)");
  if (nodes < 1) throw InvalidArgument(fmt::format("nodes: {} must be >= 1", nodes));
  return Esn::generate(spec, inputs, nodes);
}

Esn inputs_as_nodes(const Esn& rc, ReservoirSpec spec) {
  const auto& op = rc.op();
  if (op.Win.empty()) throw InvalidArgument("rc: the model has no inputs to turn into generative nodes");
  const Index n_r = rc.size(), n_i = rc.inputs(), n_o = rc.outputs();
  MatrixXd fb = MatrixXd::Zero(n_r, n_i + n_o);
  fb.leftCols(n_i) = op.Win.to_dense();
  if (!op.Wfb.empty()) fb.rightCols(n_o) = op.Wfb.to_dense();
  ExternalWeights w;
  w.W = op.W;
  w.Wfb = kernels::ReservoirMatrix<double>::from_dense(fb);
  w.bias = op.bias;
  w.leak = op.leak;
  spec.leak_form = rc.spec().leak_form;
  return Esn::from_weights(std::move(spec), std::move(w), n_i + n_o);
}

// --- training ---

TrainReport train_generative(Esn& model, std::span<const MatrixXd> inputs, std::span<const MatrixXd> teacher,
                             const GrcTrainOptions& options) {
  if (!model.has_feedback()) throw InvalidArgument("model: a generative model needs output feedback (feedback = true)");
  if (teacher.empty()) throw InvalidArgument("teacher: no sequences");
  const Index n_i = model.inputs(), n_o = model.outputs();
  if (!inputs.empty() && inputs.size() != teacher.size())
    throw InvalidArgument(fmt::format("inputs: {} sequences for {} teacher sequences", inputs.size(), teacher.size()));
  if (inputs.empty() && n_i > 0)
    throw InvalidArgument(fmt::format("inputs: none given, the model has {} inputs", n_i));
  std::vector<MatrixXd> no_inputs;
  if (inputs.empty()) {
    for (const auto& y : teacher) no_inputs.emplace_back(y.rows(), 0);
    inputs = no_inputs;
  }
  for (std::size_t s = 0; s < teacher.size(); ++s) {
    if (teacher[s].cols() != n_o || teacher[s].rows() != inputs[s].rows())
      throw InvalidArgument(fmt::format("teacher[{}]: shape {} x {}, need {} x {}", s, teacher[s].rows(),
                                        teacher[s].cols(), inputs[s].rows(), n_o));
    if (inputs[s].cols() != n_i)
      throw InvalidArgument(fmt::format("inputs[{}]: {} columns, the model has {} inputs", s, inputs[s].cols(), n_i));
    if (!teacher[s].allFinite()) throw InvalidArgument(fmt::format("teacher[{}]: contains NaN or Inf", s));
    if (!inputs[s].allFinite()) throw InvalidArgument(fmt::format("inputs[{}]: contains NaN or Inf", s));
  }
  const ReadoutLayout layout = model.layout();
  TrainingSums sums{kernels::GramAccumulator(layout.features(), n_o), VectorXd::Zero(n_o)};
  HarvestOptions ho;
  ho.training = true;
  ho.extended = true;
  ho.inputs_downsampled = true;
  ho.first_sequence = options.first_sequence;
  const Index warmup = model.spec().warmup;
  harvest_blocks(model, inputs, teacher, ho, options.block_rows,
                 [&](Index s, Index first_row, const Eigen::Ref<const MatrixXd>& block) {
                   const Index skip = std::clamp<Index>(warmup - first_row, 0, block.rows());
                   const Index rows = block.rows() - skip;
                   if (rows == 0) return;
                   const auto Y = teacher[static_cast<std::size_t>(s)].middleRows(first_row + skip, rows);
                   sums.gram.add(block.bottomRows(rows), Y);
                   sums.target_sum += Y.colwise().sum().transpose();
                 });
  TrainReport report;
  model.set_readout(solve_readout(model, sums, -1.0, options.allow_singular, &report));
  return report;
}

TrainReport train_generative(Esn& model, const MatrixXd& inputs, const MatrixXd& teacher,
                             const GrcTrainOptions& options) {
  const bool no_inputs = inputs.size() == 0 && model.inputs() == 0;
  return train_generative(model, no_inputs ? std::span<const MatrixXd>() : std::span<const MatrixXd>(&inputs, 1),
                          std::span<const MatrixXd>(&teacher, 1), options);
}

// --- generative runs ---

GenerativeRun generate(const Esn& model, std::span<const MatrixXd> inputs, std::span<const MatrixXd> forced,
                       const ForcingSchedule& schedule, const GenerateOptions& options) {
  if (!model.has_feedback()) throw InvalidArgument("model: a generative model needs output feedback (feedback = true)");
  const Index n_r = model.size(), n_i = model.inputs(), n_o = model.outputs();
  const Index B = std::max<Index>({static_cast<Index>(inputs.size()), static_cast<Index>(forced.size()),
                                   options.start_state.cols(), options.start_feedback.cols(), 1});
  if (n_i > 0 && static_cast<Index>(inputs.size()) != B)
    throw InvalidArgument(fmt::format("inputs: {} sequences for {} runs (the model has {} inputs)", inputs.size(), B,
                                      n_i));
  if (n_i == 0 && !inputs.empty() && static_cast<Index>(inputs.size()) != B)
    throw InvalidArgument(fmt::format("inputs: {} sequences for {} runs", inputs.size(), B));
  if (!forced.empty() && static_cast<Index>(forced.size()) != B)
    throw InvalidArgument(fmt::format("forced: {} sequences for {} runs", forced.size(), B));

  // Run length: from the inputs, else the forced values, else options.steps.
  Index T = -1;
  const char* source = "steps";
  if (!inputs.empty()) {
    T = inputs[0].rows(), source = "inputs[0]";
  } else if (!forced.empty()) {
    T = forced[0].rows(), source = "forced[0]";
  } else {
    T = options.steps;
  }
  if (T < 0) throw InvalidArgument("steps: no inputs or forced values give the run length; set steps >= 0");
  if (options.steps >= 0 && options.steps != T)
    throw InvalidArgument(fmt::format("steps: {} differs from the {} rows of {}", options.steps, T, source));
  for (Index b = 0; b < B; ++b) {
    const auto s = static_cast<std::size_t>(b);
    if (n_i > 0 || !inputs.empty()) {
      if (inputs[s].rows() != T || inputs[s].cols() != n_i)
        throw InvalidArgument(fmt::format("inputs[{}]: shape {} x {}, need {} x {}", b, inputs[s].rows(),
                                          inputs[s].cols(), T, n_i));
      if (!inputs[s].allFinite()) throw InvalidArgument(fmt::format("inputs[{}]: contains NaN or Inf", b));
    }
    if (!forced.empty()) {
      if (forced[s].rows() != T || forced[s].cols() != n_o)
        throw InvalidArgument(fmt::format("forced[{}]: shape {} x {}, need {} x {}", b, forced[s].rows(),
                                          forced[s].cols(), T, n_o));
      if (!forced[s].allFinite()) throw InvalidArgument(fmt::format("forced[{}]: contains NaN or Inf", b));
    }
  }
  if (options.start_state.size() != 0 && (options.start_state.rows() != n_r || options.start_state.cols() != B))
    throw InvalidArgument(fmt::format("start_state: shape {} x {}, need {} x {}", options.start_state.rows(),
                                      options.start_state.cols(), n_r, B));
  if (options.start_feedback.size() != 0 &&
      (options.start_feedback.rows() != n_o || options.start_feedback.cols() != B))
    throw InvalidArgument(fmt::format("start_feedback: shape {} x {}, need {} x {}", options.start_feedback.rows(),
                                      options.start_feedback.cols(), n_o, B));

  EsnRunner runner(model, B);
  if (options.start_state.size() != 0 || options.start_feedback.size() != 0)
    runner.set_state(options.start_state.size() != 0 ? options.start_state : MatrixXd::Zero(n_r, B),
                     options.start_feedback);

  GenerativeRun out;
  out.outputs.assign(static_cast<std::size_t>(B), MatrixXd(T, n_o));
  out.fed_back.assign(static_cast<std::size_t>(B), MatrixXd(T, n_o));
  if (options.keep_states) out.states.assign(static_cast<std::size_t>(B), MatrixXd(T, n_r));

  NodeMask mask(n_o, B);
  MatrixXd u(n_i, B);
  OutputForcing forcing;
  forcing.mask.assign(static_cast<std::size_t>(n_o), false);
  forcing.values = MatrixXd::Zero(n_o, B);
  for (Index t = 0; t < T; ++t) {
    schedule.fill(t, n_o, B, mask);
    if (forced.empty() && mask.any()) {
      Index node = 0, run = 0;
      for (Index b = 0; b < B; ++b)
        for (Index i = 0; i < n_o; ++i)
          if (mask(i, b)) node = i, run = b;
      throw InvalidArgument(
          fmt::format("forced: none given, but the schedule forces node {} of run {} at step {}", node, run, t));
    }
    for (Index b = 0; b < B; ++b) {
      const auto s = static_cast<std::size_t>(b);
      if (n_i > 0) u.col(b) = inputs[s].row(t).transpose();
      if (!forced.empty()) forcing.values.col(b) = forced[s].row(t).transpose();
    }
    bool shared = true;
    for (Index b = 1; b < B && shared; ++b) shared = (mask.col(b) == mask.col(0)).all();
    const MatrixXd* y = nullptr;
    if (shared) {
      // One mask for every run: the engine's OutputForcing writes the forced values.
      for (Index i = 0; i < n_o; ++i) forcing.mask[static_cast<std::size_t>(i)] = mask(i, 0);
      y = &runner.step(u, forcing);
    } else {
      // Masks differ between runs: step free, then write the forced entries into what is fed
      // back (an O(n_r B) copy beside the O(n_r^2 B) step; set_state leaves the outputs).
      y = &runner.step(u);
      MatrixXd fb = *y;
      for (Index b = 0; b < B; ++b)
        for (Index i = 0; i < n_o; ++i)
          if (mask(i, b)) fb(i, b) = forcing.values(i, b);
      runner.set_state(runner.state(), fb);
    }
    const MatrixXd& v = runner.feedback();
    for (Index b = 0; b < B; ++b) {
      const auto s = static_cast<std::size_t>(b);
      out.outputs[s].row(t) = y->col(b).transpose();
      out.fed_back[s].row(t) = v.col(b).transpose();
    }
    if (options.keep_states) {
      const MatrixXd x = runner.state();
      for (Index b = 0; b < B; ++b) out.states[static_cast<std::size_t>(b)].row(t) = x.col(b).transpose();
    }
  }
  out.end_state = runner.state();
  out.end_feedback = runner.feedback();
  return out;
}

GenerativeRun generate(const Esn& model, const MatrixXd& inputs, const MatrixXd& forced,
                       const ForcingSchedule& schedule, const GenerateOptions& options) {
  const std::span<const MatrixXd> in =
      inputs.size() == 0 && model.inputs() == 0 ? std::span<const MatrixXd>() : std::span<const MatrixXd>(&inputs, 1);
  const std::span<const MatrixXd> fv = forced.size() == 0 ? std::span<const MatrixXd>() : std::span<const MatrixXd>(&forced, 1);
  return generate(model, in, fv, schedule, options);
}

SituatedState drive(const Esn& model, const MatrixXd& inputs, const MatrixXd& forced, const GenerateOptions& options) {
  if (forced.size() == 0) throw InvalidArgument("forced: drive needs the environment's values of every node");
  const GenerativeRun r = generate(model, inputs, forced, ForcingSchedule::all_forced(), options);
  return {r.end_state.col(0), r.end_feedback.col(0)};
}

}  // namespace rcnav::engine
