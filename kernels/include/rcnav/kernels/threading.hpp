#pragma once
// Threading policy (see ARCHITECTURE.md):
//  - TBB runs many independent tasks (sweep points, reservoirs, rollouts).
//  - OpenMP parallelises inside one large kernel (rows of a reservoir step, Gram blocks).
//  - The two never oversubscribe: a TBB task body opens a SerialKernelScope, and kernels
//    ask kernel_threads(), which is 1 inside such a scope and the configured count outside.
//    The scope also sets the thread's OpenMP team size to 1, so that library code which
//    asks OpenMP itself (Eigen's parallel matrix products) stays serial there too: TBB
//    worker threads otherwise start with OpenMP's default of one thread per core, and two
//    such teams spinning on two cores made ch6.faulttol.S5 2.7 times slower.
//  - Results never depend on the thread count: every kernel's reduction order is fixed by
//    its block structure, not by the number of threads, and random streams are per task.

namespace rcnav {

// Sets the number of threads for both TBB and OpenMP (0 = all hardware threads).
// Returns the count in force. Call once from main, before any parallel work.
int set_thread_count(int threads);

// Threads configured by set_thread_count (or the hardware count if never called).
int thread_count() noexcept;

// Threads an OpenMP kernel may use right now: 1 inside a SerialKernelScope.
int kernel_threads() noexcept;

// RAII: marks the current thread as running inside a TBB task (kernels and OpenMP regions
// started from this thread go serial).
class SerialKernelScope {
 public:
  SerialKernelScope() noexcept;
  ~SerialKernelScope();
  SerialKernelScope(const SerialKernelScope&) = delete;
  SerialKernelScope& operator=(const SerialKernelScope&) = delete;

 private:
  int previous_;
  int previous_omp_;  // the thread's OpenMP team size before the scope
};

}  // namespace rcnav
