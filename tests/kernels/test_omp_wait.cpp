// The short-spin OpenMP wait policy (kernels/preinit/omp_wait_policy.cpp): every executable
// linking rcnav::kernels starts with GOMP_SPINCOUNT set before libgomp reads it (by
// re-executing itself once), unless the user chose a policy. Checked by running this test executable again in a child with a controlled
// environment; the child case (hidden, tag [.omp_probe]) writes what it saw to a file.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "rcnav/kernels/threading.hpp"
#include "temp_paths.hpp"

namespace rcnav::detail {
extern const bool omp_wait_policy_linked;
}

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_kernels_omp_wait {

namespace {

std::string env_or(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v ? v : fallback;
}

// Runs this executable's probe case with `env` (an `env` prefix) and returns what it saw.
std::string probe(const std::string& env) {
  const std::filesystem::path out = rcnav::test::unique_temp_path("omp_probe");
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  const std::string cmd = "env -u GOMP_SPINCOUNT -u OMP_WAIT_POLICY -u RCNAV_OMP_WAIT " + env + " RCNAV_OMP_PROBE_OUT=" +
                          out.string() + " '" + self + "' '[.omp_probe]' > /dev/null 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  std::ifstream in(out);
  std::stringstream text;
  text << in.rdbuf();
  std::filesystem::remove(out);
  return text.str();
}

}  // namespace

TEST_CASE("probe: the OpenMP environment this process started with", "[.omp_probe]") {
  const char* out = std::getenv("RCNAV_OMP_PROBE_OUT");
  REQUIRE(out != nullptr);
  std::ofstream(out) << env_or("GOMP_SPINCOUNT", "unset") << " " << env_or("OMP_WAIT_POLICY", "unset");
}

TEST_CASE("executables get short-spin OpenMP waits unless the user chose a policy", "[threading]") {
  REQUIRE(rcnav::detail::omp_wait_policy_linked);
  CHECK(probe("") == std::string(rcnav::kDefaultOmpSpinCount) + " unset");
  CHECK(probe("OMP_WAIT_POLICY=active") == "unset active");
  CHECK(probe("GOMP_SPINCOUNT=300000") == "300000 unset");
  CHECK(probe("RCNAV_OMP_WAIT=keep") == "unset unset");
}

}  // namespace rcnav_test_kernels_omp_wait
