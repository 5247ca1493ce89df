// rcnav demo: the quick job of the README learns both of its tasks.
#include <catch2/catch.hpp>

#include "cli_support.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_cli_demo {

using namespace cli_test;

namespace {

double after(const std::string& text, const std::string& key) {
  const auto at = text.find(key);
  REQUIRE(at != std::string::npos);
  return std::stod(text.substr(at + key.size()));
}

}  // namespace

TEST_CASE("demo predicts Mackey-Glass and sines one step ahead with a small test error", "[cli][demo]") {
  TempDir dir;
  for (const char* task : {"mackey-glass", "sines"}) {
    const Result r = run_rcnav(dir, std::string("demo --task ") + task + " --size 60 --train 800 --test 300");
    INFO(task << "\n" << r.out << r.err);
    REQUIRE(r.code == 0);
    const double test_nmse = after(r.out, "test NMSE");
    CHECK(test_nmse >= 0.0);
    CHECK(test_nmse < 0.05);
    CHECK(after(r.out, "train NMSE") < 0.05);
  }
}

TEST_CASE("demo is reproducible and its seed matters", "[cli][demo]") {
  TempDir dir;
  auto nmse = [&](int seed) {
    const Result r = run_rcnav(dir, "demo --size 30 --train 400 --test 100 --seed " + std::to_string(seed));
    REQUIRE(r.code == 0);
    return after(r.out, "test NMSE");
  };
  const double a = nmse(1);
  CHECK(nmse(1) == a);
  CHECK(nmse(2) != a);
}

TEST_CASE("demo rejects bad sizes", "[cli][demo]") {
  TempDir dir;
  const Result r = run_rcnav(dir, "demo --task narma --size 10");
  CHECK(r.code == 2);
  CHECK(contains(r.err, "rcnav demo: error: --task narma"));
}

}  // namespace rcnav_test_cli_demo
