#pragma once
// Temporary paths for tests. ctest runs every test case as a process of its own, several at
// once, so a fixed name under /tmp is shared by concurrent cases: one case's remove_all then
// meets another case's files ("cannot remove: Directory not empty"). Every path made here
// carries the process id and a per-process counter, and is removed when the process exits.
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <mutex>
#include <string>
#include <system_error>
#include <vector>

namespace rcnav::test {

namespace detail {
// Removes the registered paths at process exit (best effort: a failed case leaves nothing).
struct TempPathRegistry {
  std::mutex mutex;
  std::vector<std::filesystem::path> paths;
  ~TempPathRegistry() {
    for (const auto& p : paths) {
      std::error_code ignored;
      std::filesystem::remove_all(p, ignored);
    }
  }
};
inline TempPathRegistry& temp_path_registry() {
  static TempPathRegistry registry;
  return registry;
}
}  // namespace detail

// A path under the system's temporary folder, "rcnav_test_<stem>_<pid>_<n>", that exists
// nowhere yet (anything left there by an earlier process with the same id is removed).
inline std::filesystem::path unique_temp_path(const std::string& stem) {
  static std::atomic<int> counter{0};
  const auto p = std::filesystem::temp_directory_path() /
                 ("rcnav_test_" + stem + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  std::filesystem::remove_all(p);
  auto& registry = detail::temp_path_registry();
  const std::lock_guard<std::mutex> lock(registry.mutex);
  registry.paths.push_back(p);
  return p;
}

}  // namespace rcnav::test
