#include "ch4/kidnap_recovery.hpp"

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

}  // namespace rcnav::experiments::ch4
