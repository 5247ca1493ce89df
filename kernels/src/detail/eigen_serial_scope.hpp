#pragma once
// Keeps Eigen's own OpenMP parallelism out of rcnav kernels.
//
// Eigen parallelises large dense products with OpenMP using omp_get_max_threads() threads,
// and its block sizes depend on that count, so the same product can round differently with
// 1 and 2 threads, and would spawn threads inside a TBB task. rcnav kernels split their work
// themselves (fixed blocks, see threading.hpp), so every Eigen call inside them must run
// serially. omp_set_num_threads changes only the calling thread's setting (an OpenMP ICV of
// the current task), so this guard affects no other thread.
#include <omp.h>

namespace rcnav::kernels::detail {

class EigenSerialScope {
 public:
  EigenSerialScope() noexcept : saved_(omp_get_max_threads()) { omp_set_num_threads(1); }
  ~EigenSerialScope() { omp_set_num_threads(saved_); }
  EigenSerialScope(const EigenSerialScope&) = delete;
  EigenSerialScope& operator=(const EigenSerialScope&) = delete;

 private:
  int saved_;
};

}  // namespace rcnav::kernels::detail
