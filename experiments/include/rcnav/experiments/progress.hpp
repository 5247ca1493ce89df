#pragma once
// Progress of long work: a bar with ETA on a terminal, plain periodic lines otherwise.
// Thread-safe: tasks running in parallel call advance().
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace rcnav::experiments {

class Progress {
 public:
  // total = number of units of work; label printed in front ("ch3.recna").
  Progress(std::string label, std::int64_t total, bool quiet = false);
  ~Progress();
  void advance(std::int64_t units = 1);
  void set_total(std::int64_t total);
  // A further stage of `units` units: the total becomes what is done so far plus `units`
  // (the first stage simply sets it), so an experiment that runs its reservoirs twice (e.g.
  // ch7.sfa.S6dyn and its static comparison) never shows more done than announced.
  void add_stage(std::int64_t units);
  void finish();
  std::int64_t done() const noexcept { return done_.load(); }
  std::int64_t total() const noexcept { return total_.load(); }

 private:
  void print(bool final);
  std::string label_;
  std::atomic<std::int64_t> done_{0};
  std::atomic<std::int64_t> total_;
  bool quiet_, tty_, finished_ = false;
  std::chrono::steady_clock::time_point start_, last_print_;
  std::mutex mutex_;
};

}  // namespace rcnav::experiments
