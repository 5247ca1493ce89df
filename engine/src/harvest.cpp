// Harvesting reservoir states (teacher-forced, optionally noisy) in streamed blocks of rows.
#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "rcnav/engine/esn.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/resample.hpp"
#include "stepper.hpp"

namespace rcnav::engine {
namespace {

// Sequences of equal length run as one batch of at most this many columns.
constexpr std::size_t kMaxBatch = 32;
// Block buffers of one batch hold at most this many values (32 MiB): rows per block shrink
// for wide batches.
constexpr Index kBlockBudget = Index{1} << 22;

// One sequence at the reservoir rate: the caller's matrices when no conversion is needed
// (no copy of a long series), else owned downsampled copies.
struct Sequence {
  Index index = 0;  // position in the caller's span
  const MatrixXd* inputs = nullptr;
  const MatrixXd* teacher = nullptr;  // nullptr = no teacher forcing
  MatrixXd own_inputs, own_teacher;
};

// Rows of a sequence at the reservoir rate: ceil(rows / d_t) for resample and decimate.
Index reservoir_rows(const ReservoirSpec& spec, Index rows, bool already_downsampled) {
  if (already_downsampled || spec.downsample <= 1) return rows;
  return (rows + spec.downsample - 1) / spec.downsample;
}

template <class T>
void drive_batch(const Esn& esn, const kernels::ReservoirOperator<T>& op,
                 const std::vector<const Sequence*>& batch, const HarvestOptions& options,
                 Index block_rows, const StateSink& sink) {
  const Index B = static_cast<Index>(batch.size());
  const Index length = batch.front()->inputs->rows();
  const ReadoutLayout layout = esn.layout();
  const Index n_z = options.extended ? layout.features() : esn.size();
  const Index n_r = esn.size(), n_i = esn.inputs(), n_o = esn.outputs();
  const bool teacher = batch.front()->teacher != nullptr;

  detail::Stepper<T> stepper(op, n_i, n_o, B);
  if (options.training && esn.spec().noise_variance > 0.0) {
    std::vector<Index> ids;
    for (const Sequence* s : batch) ids.push_back(options.first_sequence + s->index);
    stepper.enable_noise(std::sqrt(esn.spec().noise_variance), noise_seed(esn.spec()), ids);
  }
  const Index rows =
      std::min({block_rows, length, std::max<Index>(1, kBlockBudget / (B * std::max<Index>(1, n_z)))});
  std::vector<MatrixXd> blocks(static_cast<std::size_t>(B), MatrixXd(rows, n_z));
  Index block_start = 0;
  for (Index t = 0; t < length; ++t) {
    for (Index b = 0; b < B; ++b) {
      const Sequence& s = *batch[static_cast<std::size_t>(b)];
      if (n_i > 0) stepper.u.col(b) = s.inputs->row(t).transpose().template cast<T>();
      if (teacher) {
        if (t > 0)
          stepper.y.col(b) = s.teacher->row(t - 1).transpose().template cast<T>();
        else
          stepper.y.col(b).setZero();
      }
    }
    stepper.step();
    const Index r = t - block_start;
    for (Index b = 0; b < B; ++b) {
      const Sequence& s = *batch[static_cast<std::size_t>(b)];
      auto z = blocks[static_cast<std::size_t>(b)].row(r);
      if (!options.extended) {
        z = stepper.x.col(b).transpose().template cast<double>();
        continue;
      }
      if (layout.parts.state) z.head(n_r) = stepper.x.col(b).transpose().template cast<double>();
      if (layout.parts.input) z.segment(layout.input_offset(), n_i) = s.inputs->row(t);
      if (layout.parts.output) {
        if (t > 0)
          z.segment(layout.output_offset(), n_o) = s.teacher->row(t - 1);
        else
          z.segment(layout.output_offset(), n_o).setZero();
      }
      if (layout.parts.bias) z(layout.bias_offset()) = 1.0;
    }
    if (r + 1 == rows || t + 1 == length) {
      for (Index b = 0; b < B; ++b)
        sink(batch[static_cast<std::size_t>(b)]->index, block_start,
             blocks[static_cast<std::size_t>(b)].topRows(r + 1));
      block_start = t + 1;
    }
  }
}

void check_sequences(const Esn& esn, std::span<const MatrixXd> inputs,
                     std::span<const MatrixXd> teacher) {
  if (!teacher.empty() && teacher.size() != inputs.size())
    throw InvalidArgument(fmt::format("teacher: {} sequences for {} input sequences",
                                      teacher.size(), inputs.size()));
  if (teacher.empty() && esn.needs_teacher() && !inputs.empty())
    throw InvalidArgument(
        "teacher: required to harvest a model with output feedback or readout_output");
  for (std::size_t s = 0; s < inputs.size(); ++s) {
    if (inputs[s].cols() != esn.inputs())
      throw InvalidArgument(fmt::format("inputs[{}]: {} columns, the model has {} inputs", s,
                                        inputs[s].cols(), esn.inputs()));
    if (!inputs[s].allFinite())
      throw InvalidArgument(fmt::format("inputs[{}]: contains NaN or Inf", s));
    if (teacher.empty()) continue;
    if (teacher[s].rows() != inputs[s].rows() || teacher[s].cols() != esn.outputs())
      throw InvalidArgument(fmt::format("teacher[{}]: shape {} x {}, need {} x {}", s,
                                        teacher[s].rows(), teacher[s].cols(), inputs[s].rows(),
                                        esn.outputs()));
    if (!teacher[s].allFinite())
      throw InvalidArgument(fmt::format("teacher[{}]: contains NaN or Inf", s));
  }
}

}  // namespace

MatrixXd downsample(const ReservoirSpec& spec, const Eigen::Ref<const MatrixXd>& x) {
  if (spec.downsample <= 1 || x.rows() == 0) return x;
  if (spec.downsample_mode == DownsampleMode::Decimate)
    return kernels::decimate(x, spec.downsample, 0);
  if (x.cols() == 0) return MatrixXd((x.rows() + spec.downsample - 1) / spec.downsample, 0);
  return kernels::resample(x, 1, spec.downsample);
}

MatrixXd upsample(const ReservoirSpec& spec, const Eigen::Ref<const MatrixXd>& y, Index length) {
  if (spec.downsample <= 1 && y.rows() == length) return y;
  return kernels::upsample_nearest(y, spec.downsample, length);
}

void harvest_blocks(const Esn& esn, std::span<const MatrixXd> inputs,
                    std::span<const MatrixXd> teacher, const HarvestOptions& options,
                    Index block_rows, const StateSink& sink) {
  if (block_rows < 1) throw InvalidArgument(fmt::format("block_rows: {} must be >= 1", block_rows));
  check_sequences(esn, inputs, teacher);
  const bool use_teacher = !teacher.empty() && esn.needs_teacher();
  // Group sequences by length (at the reservoir rate), converting one group at a time.
  std::map<Index, std::vector<Index>> by_length;
  for (std::size_t s = 0; s < inputs.size(); ++s) {
    const Index rows = reservoir_rows(esn.spec(), inputs[s].rows(), options.inputs_downsampled);
    by_length[rows].push_back(static_cast<Index>(s));
  }
  for (const auto& [length, members] : by_length) {
    if (length == 0) continue;
    for (std::size_t first = 0; first < members.size(); first += kMaxBatch) {
      const std::size_t count = std::min(kMaxBatch, members.size() - first);
      std::vector<Sequence> sequences(count);
      std::vector<const Sequence*> batch;
      for (std::size_t k = 0; k < count; ++k) {
        const auto s = static_cast<std::size_t>(members[first + k]);
        Sequence& q = sequences[k];
        q.index = members[first + k];
        const bool convert = !options.inputs_downsampled && esn.spec().downsample > 1;
        if (convert) {
          q.own_inputs = downsample(esn.spec(), inputs[s]);
          if (use_teacher) q.own_teacher = downsample(esn.spec(), teacher[s]);
        }
        q.inputs = convert ? &q.own_inputs : &inputs[s];
        if (use_teacher) q.teacher = convert ? &q.own_teacher : &teacher[s];
        if (q.inputs->rows() != length || (use_teacher && q.teacher->rows() != length))
          throw InvalidArgument(fmt::format("inputs[{}]: downsampled to {} rows, expected {}", s,
                                            q.inputs->rows(), length));
        batch.push_back(&q);
      }
      detail::with_operator(esn, [&](const auto& op) {
        drive_batch(esn, op, batch, options, block_rows, sink);
      });
    }
  }
}

std::vector<MatrixXd> harvest(const Esn& esn, std::span<const MatrixXd> inputs,
                              std::span<const MatrixXd> teacher, const HarvestOptions& options) {
  std::vector<MatrixXd> states(inputs.size());
  const Index n_z = options.extended ? esn.layout().features() : esn.size();
  constexpr Index kBlockRows = 4096;
  harvest_blocks(esn, inputs, teacher, options, kBlockRows,
                 [&](Index s, Index first_row, const Eigen::Ref<const MatrixXd>& block) {
                   MatrixXd& out = states[static_cast<std::size_t>(s)];
                   if (first_row == 0) {
                     out.resize(reservoir_rows(esn.spec(),
                                               inputs[static_cast<std::size_t>(s)].rows(),
                                               options.inputs_downsampled),
                                n_z);
                   }
                   out.middleRows(first_row, block.rows()) = block;
                 });
  for (std::size_t s = 0; s < inputs.size(); ++s) {
    if (states[s].cols() != n_z) states[s].resize(0, n_z);  // empty sequences
    if (options.drop_warmup) {
      const Index keep = std::max<Index>(0, states[s].rows() - esn.spec().warmup);
      states[s] = MatrixXd(states[s].bottomRows(keep));
    }
  }
  return states;
}

MatrixXd harvest(const Esn& esn, const MatrixXd& inputs, const MatrixXd& teacher,
                 const HarvestOptions& options) {
  std::vector<MatrixXd> teachers;
  if (teacher.rows() > 0) teachers.push_back(teacher);
  return std::move(harvest(esn, std::span<const MatrixXd>(&inputs, 1), teachers, options)[0]);
}

}  // namespace rcnav::engine
