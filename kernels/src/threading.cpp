#include "rcnav/kernels/threading.hpp"

#include <omp.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <atomic>
#include <memory>
#include <mutex>
#include <thread>

namespace rcnav {
namespace {
std::atomic<int> g_threads{0};
thread_local int t_serial_depth = 0;
std::mutex g_control_mutex;
std::unique_ptr<tbb::global_control> g_tbb_control;  // lives until exit

// Read once: std::thread::hardware_concurrency() opens and parses a sysfs file on every call
// (glibc), which cost about 10 us per product when kernel_threads() asked it each time.
int hardware_threads() noexcept {
  static const int n = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  return n;
}
}  // namespace

int set_thread_count(int threads) {
  const int n = threads > 0 ? threads : hardware_threads();
  g_threads.store(n);
  omp_set_num_threads(n);
  std::lock_guard lock(g_control_mutex);
  g_tbb_control = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, n);
  return n;
}

int thread_count() noexcept {
  const int n = g_threads.load();
  return n > 0 ? n : hardware_threads();
}

int kernel_threads() noexcept { return t_serial_depth > 0 ? 1 : thread_count(); }

SerialKernelScope::SerialKernelScope() noexcept : previous_(t_serial_depth), previous_omp_(omp_get_max_threads()) {
  ++t_serial_depth;
  omp_set_num_threads(1);  // per-thread ICV: Eigen's products ask omp_get_max_threads()
}
SerialKernelScope::~SerialKernelScope() {
  t_serial_depth = previous_;
  omp_set_num_threads(previous_omp_);
}

}  // namespace rcnav
