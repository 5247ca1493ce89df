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
//  - OpenMP waits spin briefly, then sleep: an executable linking rcnav::kernels starts with
//    GOMP_SPINCOUNT=kDefaultOmpSpinCount unless the user set OMP_WAIT_POLICY or
//    GOMP_SPINCOUNT (or RCNAV_OMP_WAIT=keep to leave libgomp's default): it re-executes
//    itself once, before any initialisation, with the variable added, since libgomp reads it
//    only at load time (kernels/preinit/omp_wait_policy.cpp). libgomp's own default (300,000
//    spins) made 2 threads 3-5x slower than 1 on a loaded machine. Shared objects (Python
//    modules) do not get this: set the variable before the interpreter starts.
//  - Results never depend on the thread count: every kernel's reduction order is fixed by
//    its block structure, not by the number of threads, and random streams are per task.

namespace rcnav {

// Spins of an OpenMP wait before the thread sleeps, set as GOMP_SPINCOUNT at program start
// when the user set neither OMP_WAIT_POLICY nor GOMP_SPINCOUNT (libgomp's throttled value).
inline constexpr const char* kDefaultOmpSpinCount = "1000";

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
