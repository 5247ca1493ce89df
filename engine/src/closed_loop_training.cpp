// Closed-loop training passes: free runs over the training inputs added to the training sums.
#include "rcnav/engine/closed_loop_training.hpp"

#include <fmt/format.h>

#include "rcnav/kernels/error.hpp"

namespace rcnav::engine {

void ClosedLoopOptions::validate() const {
  if (passes < 1 || passes > 10'000)
    throw InvalidArgument(fmt::format("closed_loop.passes: {} is outside [1, 10000]", passes));
  if (noise_stream < 0) throw InvalidArgument(fmt::format("closed_loop.noise_stream: {} is negative", noise_stream));
}

TrainReport train_closed_loop(Esn& esn, TrainingSums& sums, const Eigen::Ref<const MatrixXd>& inputs,
                              const Eigen::Ref<const MatrixXd>& targets, const ClosedLoopOptions& options) {
  options.validate();
  if (!esn.trained()) throw InvalidArgument("esn: closed-loop training needs a trained readout to start from");
  if (!esn.has_feedback()) throw InvalidArgument("esn: closed-loop training needs output feedback");
  if (inputs.cols() != esn.inputs())
    throw InvalidArgument(fmt::format("inputs: {} columns, the model has {} inputs", inputs.cols(), esn.inputs()));
  if (targets.rows() != inputs.rows() || targets.cols() != esn.outputs())
    throw InvalidArgument(fmt::format("targets: shape {} x {}, need {} x {}", targets.rows(), targets.cols(),
                                      inputs.rows(), esn.outputs()));
  if (!inputs.allFinite()) throw InvalidArgument("inputs: contains NaN or Inf");
  if (!targets.allFinite()) throw InvalidArgument("targets: contains NaN or Inf");
  const Index warmup = esn.spec().warmup, T = inputs.rows();
  if (T <= warmup)
    throw InvalidArgument(fmt::format("inputs: {} rows, need more than spec.warmup ({})", T, warmup));

  const auto used_targets = targets.bottomRows(T - warmup);
  const VectorXd target_sum = used_targets.colwise().sum().transpose();
  MatrixXd z(T - warmup, esn.layout().features());  // reused by every pass
  TrainReport report;
  // The warm-up rows are teacher-forced (the true outputs are fed back), so each free run
  // starts from a situated state: from the zero state with zero feedback the loop would
  // carry a wrong output that no input corrects, and fitting those states to the true
  // targets only teaches the readout to shrink towards the mean.
  OutputForcing forcing{std::vector<bool>(static_cast<std::size_t>(esn.outputs()), true),
                        MatrixXd(esn.outputs(), 1)};
  for (int pass = 0; pass < options.passes; ++pass) {
    EsnRunner loop(esn, 1);
    if (options.state_noise) loop.enable_state_noise({options.noise_stream + pass});
    for (Index t = 0; t < T; ++t) {
      if (t < warmup) {
        forcing.values = targets.row(t).transpose();
        loop.step(inputs.row(t).transpose(), forcing);
        continue;
      }
      loop.step(inputs.row(t).transpose());
      z.row(t - warmup) = loop.extended_state().col(0).transpose();
    }
    if (!z.allFinite())
      throw NumericalError(fmt::format("closed-loop pass {}: the free run diverged (non-finite state)", pass + 1));
    sums.gram.add(z, used_targets);
    sums.target_sum += target_sum;
    esn.set_readout(solve_readout(esn, sums, -1.0, options.allow_singular, &report));
  }
  return report;
}

}  // namespace rcnav::engine
