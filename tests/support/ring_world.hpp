#pragma once
// A small SINAR test world shared by the experiment tests: a 300 x 200 d.u. ring corridor around
// a central block with 8 locations, 2 events and 2 targets, so the tests do not depend on the
// thesis maps.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace rcnav::test {

inline const char* kRingWorld = R"(
[map]
name = "ch4-test-ring"
unit = "du"
size = [300, 200]
[start]
at = [40, 100]
heading_deg = 90
[targets]
policy = "one_random"
[[wall]]
rect = [0, 0, 300, 200]
[[wall]]
rect = [80, 70, 220, 130]
[[target]]
name = "bottom"
rect = [145, 8, 155, 18]
[[target]]
name = "top"
rect = [145, 182, 155, 192]
[[location]]
label = 1
at = [40, 35]
[[location]]
label = 2
at = [150, 35]
[[location]]
label = 3
at = [260, 35]
[[location]]
label = 4
at = [260, 100]
[[location]]
label = 5
at = [260, 165]
[[location]]
label = 6
at = [150, 165]
[[location]]
label = 7
at = [40, 165]
[[location]]
label = 8
at = [40, 100]
[[event]]
label = 1
name = "left"
rect = [0, 70, 80, 130]
duration = 40
[[event]]
label = 2
name = "right"
rect = [220, 70, 300, 130]
duration = 40
)";

// Writes the ring world into a temporary folder of its own (`tag` keeps parallel test
// executables apart) and returns the file's path. ctest runs the test cases of one executable
// as parallel processes, so the file is written under a per-process name and renamed into
// place: a reader sees the whole file, never one truncated by another writer.
inline std::filesystem::path ring_world_file(const std::string& tag) {
  const auto dir = std::filesystem::temp_directory_path() / ("rcnav_test_" + tag);
  std::filesystem::create_directories(dir);
  const auto p = dir / "ring.toml";
  const auto tmp = dir / ("ring.toml." + std::to_string(::getpid()));
  {
    std::ofstream out(tmp);
    out << kRingWorld;
  }
  std::filesystem::rename(tmp, p);
  return p;
}

}  // namespace rcnav::test
