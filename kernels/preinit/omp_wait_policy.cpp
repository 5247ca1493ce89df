// Short-spin OpenMP waits, chosen before libgomp reads its environment.
//
// libgomp parses OMP_WAIT_POLICY and GOMP_SPINCOUNT once, in its constructor, and by default
// spins 300,000 times (milliseconds) in every barrier and idle worker before it sleeps. On a
// loaded machine a spinning thread burns the core its descheduled partner needs: the same
// harvest took 12.8-21.4 s with 2 threads on a busy 2-core machine against 3-4 s with 1
// (issue 21). No library constructor runs before libgomp's, and a setenv() from
// .preinit_array is lost (libc's own initialisation, which runs later, resets environ to the
// original array). So the one entry of .preinit_array here, when the user set neither
// variable, re-executes the program once with GOMP_SPINCOUNT added to its environment; if the
// exec fails the program simply goes on with libgomp's default. Only executables may have a
// .preinit_array: rcnav::kernels links this object into executables only
// (kernels/CMakeLists.txt), never into shared objects such as Python modules.
#include <unistd.h>

#include <cstring>

#include "rcnav/kernels/threading.hpp"

namespace rcnav::detail {
namespace {

bool starts_with(const char* s, const char* prefix) {
  return std::strncmp(s, prefix, std::strlen(prefix)) == 0;
}

// Runs before libc's initialisation: only the arguments and raw system calls are used.
void short_spin_openmp_waits(int, char** argv, char** envp) {
  if (argv == nullptr || envp == nullptr) return;
  constexpr int kMaxEnv = 4096;
  static char entry[64] = "GOMP_SPINCOUNT=";
  static char* env[kMaxEnv + 2];
  int n = 0;
  for (; envp[n] != nullptr; ++n) {
    if (starts_with(envp[n], "OMP_WAIT_POLICY=") || starts_with(envp[n], "GOMP_SPINCOUNT=") ||
        starts_with(envp[n], "RCNAV_OMP_WAIT=keep"))
      return;  // the user's (or an earlier pass's) choice stands
    if (n >= kMaxEnv) return;
    env[n] = envp[n];
  }
  std::strncat(entry, kDefaultOmpSpinCount, sizeof entry - std::strlen(entry) - 1);
  env[n] = entry;
  env[n + 1] = nullptr;
  ::execve("/proc/self/exe", argv, env);  // returns only on failure: keep going as we are
}

}  // namespace

// Defined here so that tests can see that this object was linked in.
extern const bool omp_wait_policy_linked = true;

}  // namespace rcnav::detail

__attribute__((section(".preinit_array"), used)) static void (*rcnav_preinit_omp_wait)(
    int, char**, char**) = &rcnav::detail::short_spin_openmp_waits;
