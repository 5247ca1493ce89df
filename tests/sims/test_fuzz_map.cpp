// Deterministic mutation fuzzing of the map TOML reader (issue 15): every mutated map is either
// read or refused with InvalidArgument carrying a one-line message; any other exception, a
// crash or a hang fails. The seeds are rcnav's own worlds. RCNAV_FUZZ_INPUTS fuzzes longer.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../cli/fuzz_mutator.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/sims/map.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_sims_fuzz_map {

TEST_CASE("fuzzed map TOML is read or refused with a one-line message", "[sims][fuzz]") {
  std::vector<std::string> seeds;
  for (const char* name : {"S3", "S4", "E2"}) {
    std::ifstream in(std::filesystem::path(RCNAV_SOURCE_DIR) / "sims" / "worlds" / (std::string(name) + ".toml"));
    std::ostringstream s;
    s << in.rdbuf();
    REQUIRE(!s.str().empty());
    seeds.push_back(s.str());
  }
  fuzz::Mutator m(15004);
  const int count = fuzz::input_count(3000);
  int accepted = 0, refused = 0;
  for (int i = 0; i < count; ++i) {
    const std::string text = m.mutate(seeds[m.below(seeds.size())]);
    try {
      (void)rcnav::sims::parse_map(text, "fuzz.toml");
      ++accepted;
    } catch (const rcnav::InvalidArgument& e) {
      ++refused;
      if (!fuzz::one_printable_line(e.what())) FAIL_CHECK("map input " << i << ": message not one line: " << e.what());
    } catch (const std::exception& e) {
      FAIL_CHECK("map input " << i << ": " << e.what());
    }
  }
  std::printf("fuzz map TOML: %d inputs, %d accepted, %d refused\n", count, accepted, refused);
  CHECK(refused > 0);
  CHECK(accepted > 0);
}

}  // namespace rcnav_test_sims_fuzz_map
