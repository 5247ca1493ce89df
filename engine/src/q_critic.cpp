// QCritic (reservoir + Q readout) and CriticState (the frozen-state look-ahead of (A.6)).
#include "rcnav/engine/q_critic.hpp"

#include <cmath>

#include <fmt/format.h>

#include "rcnav/kernels/error.hpp"

namespace rcnav::engine {

ReservoirSpec table_a1_spec() {
  ReservoirSpec s;
  s.size = 400;
  s.reservoir_fraction = 0.1;
  s.spectral_radius = 0.9;
  s.input_fraction = 0.5;
  s.input_scaling = 0.14;
  s.bias = true;
  s.bias_fraction = 1.0;
  s.bias_scaling = 0.2;
  s.feedback = false;
  s.leak = 0.1;
  s.leak_form = LeakForm::After;
  s.readout_state = true;
  s.readout_input = true;
  s.readout_output = false;
  s.readout_bias = true;
  s.warmup = 0;
  s.downsample = 1;
  s.ridge = 1e-6;
  return s;
}

void QCriticOptions::validate() const {
  reservoir.validate();
  if (reservoir.feedback)
    throw InvalidArgument("reservoir.feedback: true, but the Q-critic has no output feedback");
  if (reservoir.readout_output)
    throw InvalidArgument("reservoir.readout_output: true, but the Q-critic's readout has no y");
  if (!reservoir.readout_state)
    throw InvalidArgument("reservoir.readout_state: false, but the look-ahead scores the state");
  if (actions.size() < 2)
    throw InvalidArgument(fmt::format("actions: {} values, need at least 2", actions.size()));
  for (std::size_t i = 0; i < actions.size(); ++i)
    if (!std::isfinite(actions[i]))
      throw InvalidArgument(fmt::format("actions[{}]: {} is not finite", i, actions[i]));
}

namespace {

Esn make_reservoir(const QCriticOptions& options, Index n_inputs) {
  ReservoirSpec spec = options.reservoir;
  if (options.memory == CriticMemory::Reservoir) return Esn::generate(spec, n_inputs, 1);
  // rho = 0 makes Esn::generate return Wrr = 0; Wir and the bias come from their own seed
  // paths, so they equal the reservoir kind's.
  spec.spectral_radius = 0.0;
  if (options.memory == CriticMemory::Feedforward) {
    spec.pools.clear();
    spec.leak = 1.0;
  }
  return Esn::generate(spec, n_inputs, 1);
}

}  // namespace

QCritic::QCritic(const QCriticOptions& options, Index sensors, Index cues) : options_(options) {
  options_.validate();
  if (sensors < 0) throw InvalidArgument(fmt::format("sensors: {} must be >= 0", sensors));
  if (cues < 0) throw InvalidArgument(fmt::format("cues: {} must be >= 0", cues));
  sensors_ = sensors;
  cues_ = cues;
  esn_ = make_reservoir(options_, inputs());
  weights_ = VectorXd::Zero(features());
}

void QCritic::set_weights(VectorXd weights) {
  if (weights.size() != features())
    throw InvalidArgument(fmt::format("Q readout: {} weights, the critic has {} features",
                                      weights.size(), features()));
  if (!weights.allFinite()) throw InvalidArgument("Q readout: weights are not finite");
  weights_ = std::move(weights);
}

void QCritic::write_input(const Eigen::Ref<const VectorXd>& sensors, Index action,
                          const Eigen::Ref<const VectorXd>& cues, Eigen::Ref<VectorXd> u) const {
  if (sensors.size() != sensors_)
    throw InvalidArgument(fmt::format("sensors: {} values, the critic takes {}", sensors.size(),
                                      sensors_));
  if (cues.size() != cues_)
    throw InvalidArgument(fmt::format("cues: {} values, the critic takes {}", cues.size(), cues_));
  if (action < 0 || action >= action_count())
    throw InvalidArgument(fmt::format("action: {} must be in [0, {})", action, action_count()));
  if (u.size() != inputs())
    throw InvalidArgument(fmt::format("u: {} values, the critic has {} inputs", u.size(), inputs()));
  u.head(sensors_) = sensors;
  u(sensors_) = options_.actions[static_cast<std::size_t>(action)];
  u.tail(cues_) = cues;
}

CriticState::CriticState(const QCritic& critic) : critic_(&critic) {
  const Index n = critic.state_size(), A = critic.action_count();
  x_ = VectorXd::Zero(n);
  z_last_ = VectorXd::Zero(critic.features());
  q_ = VectorXd::Zero(A);
  x_rep_.resize(n, A);
  u_ = MatrixXd::Zero(critic.inputs(), A);
  y_.resize(0, A);
  x_next_.resize(n, A);
  z_ = MatrixXd::Zero(critic.features(), A);
  ws_.reserve(n, A);
}

void CriticState::reset() {
  x_.setZero();
  looked_ = false;
}

void CriticState::set_state(const Eigen::Ref<const VectorXd>& x) {
  if (x.size() != x_.size())
    throw InvalidArgument(fmt::format("state: {} values, the reservoir has {} units", x.size(),
                                      x_.size()));
  x_ = x;
  looked_ = false;
}

const VectorXd& CriticState::look_ahead(const Eigen::Ref<const VectorXd>& sensors,
                                        const Eigen::Ref<const VectorXd>& cues) {
  const QCritic& c = *critic_;
  for (Index a = 0; a < c.action_count(); ++a) {
    c.write_input(sensors, a, cues, u_.col(a));
    x_rep_.col(a) = x_;
  }
  kernels::reservoir_step<double>(c.esn().op(), x_rep_, u_, y_, x_next_, ws_);
  const ReadoutLayout l = c.layout();
  z_.topRows(l.n_r) = x_next_;
  if (l.parts.input) z_.middleRows(l.input_offset(), l.n_i) = u_;
  if (l.parts.bias) z_.row(l.bias_offset()).setOnes();
  q_.noalias() = z_.transpose() * c.weights();
  looked_ = true;
  return q_;
}

void CriticState::advance(Index action) {
  if (!looked_) throw InvalidArgument("CriticState::advance: no look-ahead since the last step");
  if (action < 0 || action >= critic_->action_count())
    throw InvalidArgument(fmt::format("action: {} must be in [0, {})", action,
                                      critic_->action_count()));
  x_ = x_next_.col(action);
  z_last_ = z_.col(action);
  looked_ = false;
}

}  // namespace rcnav::engine
