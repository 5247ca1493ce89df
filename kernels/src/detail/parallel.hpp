#pragma once
// One OpenMP parallel region with a fixed thread-to-work mapping.
#include <omp.h>

namespace rcnav::kernels::detail {

// Calls f(t, nt) on nt threads (t = 0..nt-1), or f(0, 1) directly when nt <= 1 (no region:
// inside a SerialKernelScope no OpenMP team is started at all). nt may come out smaller than
// asked (nested regions); f must partition its work by the nt it is given.
template <class F>
inline void parallel_run(int nt, F&& f) {
  if (nt <= 1) {
    f(0, 1);
    return;
  }
#pragma omp parallel num_threads(nt)
  { f(omp_get_thread_num(), omp_get_num_threads()); }
}

}  // namespace rcnav::kernels::detail
