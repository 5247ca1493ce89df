// The benchmark series of datasets.hpp.
#include "rcnav/engine/datasets.hpp"

#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"

namespace rcnav::engine {
namespace {

void require(bool ok, const char* field, double value, const char* rule) {
  if (!ok) throw InvalidArgument(fmt::format("{}: {} must be {}", field, value, rule));
}

void require_samples(Index samples) {
  if (samples < 0) throw InvalidArgument(fmt::format("samples: {} must be >= 0", samples));
}

}  // namespace

void MackeyGlassOptions::validate() const {
  require(std::isfinite(tau) && tau > 0, "mackey_glass.tau", tau, "> 0");
  require(std::isfinite(beta), "mackey_glass.beta", beta, "finite");
  require(std::isfinite(gamma), "mackey_glass.gamma", gamma, "finite");
  require(std::isfinite(exponent) && exponent > 0, "mackey_glass.exponent", exponent, "> 0");
  require(std::isfinite(dt) && dt > 0 && dt <= tau, "mackey_glass.dt", dt, "in (0, tau]");
  const double steps = tau / dt;
  require(std::abs(steps - std::round(steps)) < 1e-9 * steps, "mackey_glass.dt", dt,
          "a whole fraction of tau (tau / dt steps of delay)");
  require(subsample >= 1, "mackey_glass.subsample", subsample, ">= 1");
  require(std::isfinite(x0) && x0 > 0, "mackey_glass.x0", x0, "> 0");
}

VectorXd mackey_glass(Index samples, const MackeyGlassOptions& o) {
  o.validate();
  require_samples(samples);
  const auto delay = static_cast<Index>(std::llround(o.tau / o.dt));
  // A ring of the last delay + 1 values: x(t - tau) is the oldest.
  std::vector<double> ring(static_cast<std::size_t>(delay + 1), o.x0);
  Index head = 0;  // position of x(t)
  VectorXd out(samples);
  for (Index s = 0; s < samples; ++s) {
    out(s) = ring[static_cast<std::size_t>(head)];
    for (int k = 0; k < o.subsample; ++k) {
      const double x = ring[static_cast<std::size_t>(head)];
      const Index oldest = (head + 1) % (delay + 1);
      const double lagged = ring[static_cast<std::size_t>(oldest)];
      const double next = x + o.dt * (o.beta * lagged / (1.0 + std::pow(lagged, o.exponent)) - o.gamma * x);
      ring[static_cast<std::size_t>(oldest)] = next;  // x(t - tau) is no longer needed
      head = oldest;
    }
  }
  return out;
}

void NarmaOptions::validate() const { require(order >= 1 && order <= 1000, "narma.order", order, "in [1, 1000]"); }

NarmaSeries narma(Index samples, const NarmaOptions& o) {
  o.validate();
  require_samples(samples);
  NarmaSeries s{VectorXd(samples), VectorXd::Zero(samples)};
  Rng rng(o.seed);
  for (Index t = 0; t < samples; ++t) s.u(t) = rng.uniform(0.0, 0.5);
  const Index N = o.order;
  for (Index t = N - 1; t + 1 < samples; ++t) {
    double sum = 0.0;
    for (Index i = 0; i < N; ++i) sum += s.y(t - i);
    s.y(t + 1) = 0.3 * s.y(t) + 0.05 * s.y(t) * sum + 1.5 * s.u(t - N + 1) * s.u(t) + 0.1;
  }
  return s;
}

VectorXd memory_capacity_input(Index samples, std::uint64_t seed) {
  require_samples(samples);
  VectorXd u(samples);
  Rng rng(seed);
  for (Index t = 0; t < samples; ++t) u(t) = rng.uniform(-0.8, 0.8);
  return u;
}

}  // namespace rcnav::engine
