#include "ch4/kidnap_recovery.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "common/claim_checks.hpp"

namespace rcnav::experiments::ch4 {
namespace {

std::vector<int> compress(const std::vector<int>& v, long begin, long end) {
  std::vector<int> out;
  for (long t = begin; t < end; ++t)
    if (out.empty() || out.back() != v[static_cast<std::size_t>(t)]) out.push_back(v[static_cast<std::size_t>(t)]);
  return out;
}

}  // namespace

Recovery recovery(const std::vector<int>& truth, const std::vector<int>& pred, long from, long until, long confirm) {
  Recovery r;
  long run = 0;
  for (long t = from; t < until; ++t) {
    run = pred[static_cast<std::size_t>(t)] == truth[static_cast<std::size_t>(t)] ? run + 1 : 0;
    if (run >= confirm) {
      r.steps = t - confirm + 1 - from;
      break;
    }
  }
  r.end = r.steps >= 0 ? from + r.steps : until;
  r.passed = compress(truth, from, r.end);
  r.predicted = compress(pred, from, r.end);
  return r;
}

long locations_passed(const Recovery& r) {
  return r.passed.empty() ? 0 : static_cast<long>(r.passed.size()) - 1;
}

std::vector<double> ordinary_recovery_steps(const std::vector<int>& truth, const std::vector<int>& pred,
                                            const std::vector<long>& kidnaps, const std::vector<long>& episode_ends,
                                            long confirm) {
  const long n = static_cast<long>(std::min(truth.size(), pred.size()));
  std::vector<double> out;
  bool was_correct = true;
  for (long t = 0; t < n; ++t) {
    const bool correct = pred[static_cast<std::size_t>(t)] == truth[static_cast<std::size_t>(t)];
    const bool starts_error_run = !correct && was_correct;
    was_correct = correct;
    if (!starts_error_run) continue;
    bool in_episode = false;
    long until = n;
    for (std::size_t i = 0; i < kidnaps.size(); ++i) {
      const long end = i < episode_ends.size() ? episode_ends[i] : n;
      in_episode = in_episode || (t >= kidnaps[i] && t < end);
      if (kidnaps[i] > t) until = std::min(until, kidnaps[i]);
    }
    if (in_episode) continue;
    const Recovery r = recovery(truth, pred, t, until, confirm);
    out.push_back(static_cast<double>(r.steps >= 0 ? r.steps : until - t));
  }
  return out;
}

Claim kidnap_recovery_claim(const std::vector<long>& kidnap_steps, const std::vector<double>& ordinary, long confirm) {
  const double bar = quantile(ordinary, kOrdinaryQuantile);
  bool pass = !kidnap_steps.empty() && ordinary.size() >= kMinOrdinaryRuns;
  std::string each;
  for (std::size_t i = 0; i < kidnap_steps.size(); ++i) {
    pass = pass && kidnap_steps[i] >= 0 && static_cast<double>(kidnap_steps[i]) <= bar;
    each += fmt::format("{}kidnap {}: {}", i ? ", " : "", i + 1,
                        kidnap_steps[i] >= 0 ? fmt::format("{} steps", kidnap_steps[i]) : std::string("never"));
  }
  return {"the detector recovers after every kidnapping without being trained on it (reservoir 0)", pass,
          fmt::format("steps until {} correct in a row: {}; the detector's {} ordinary error runs away from the kidnaps: "
                      "median {:.0f}, {:.0f} % quantile {:.0f} steps (pass: every kidnap recovers within that quantile)",
                      confirm, each, ordinary.size(), quantile(ordinary, 0.5), 100.0 * kOrdinaryQuantile, bar)};
}

}  // namespace rcnav::experiments::ch4
