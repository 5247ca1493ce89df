#include "rcnav/experiments/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>

namespace rcnav::experiments {

Progress::Progress(std::string label, std::int64_t total, bool quiet)
    : label_(std::move(label)), total_(total), quiet_(quiet), tty_(isatty(fileno(stderr)) != 0),
      start_(std::chrono::steady_clock::now()), last_print_(start_) {}

Progress::~Progress() { finish(); }

void Progress::set_total(std::int64_t total) { total_.store(total); }

void Progress::add_stage(std::int64_t units) { total_.store(done_.load() + units); }

void Progress::advance(std::int64_t units) {
  done_.fetch_add(units);
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  // Terminals redraw often; logs get a line every 10 s at most.
  const auto every = tty_ ? std::chrono::milliseconds(200) : std::chrono::milliseconds(10000);
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || now - last_print_ < every) return;
  last_print_ = now;
  print(false);
}

void Progress::finish() {
  std::lock_guard lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (!quiet_ && done_.load() > 0) print(true);
}

void Progress::print(bool final) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const auto done = done_.load();
  const auto total = std::max<std::int64_t>(total_.load(), 1);
  const double frac = std::min(1.0, static_cast<double>(done) / static_cast<double>(total));
  const double eta = frac > 0 ? elapsed * (1 - frac) / frac : 0;
  if (tty_) {
    const int width = 30, filled = static_cast<int>(frac * width);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(width, '.');
    std::fprintf(stderr, "\r%s [%s] %3.0f%% %lld/%lld  %.0fs elapsed, ETA %.0fs   %s", label_.c_str(),
                 bar.c_str(), 100 * frac, static_cast<long long>(done), static_cast<long long>(total),
                 elapsed, eta, final ? "\n" : "");
  } else {
    std::fprintf(stderr, "%s: %lld/%lld (%.0f%%), %.0fs elapsed, ETA %.0fs\n", label_.c_str(),
                 static_cast<long long>(done), static_cast<long long>(total), 100 * frac, elapsed, eta);
  }
  std::fflush(stderr);
}

}  // namespace rcnav::experiments
