#include <catch2/catch.hpp>

#include <cmath>

#include "rcnav/kernels/random.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_kernels_random {

using rcnav::Rng;

TEST_CASE("same seed gives the same stream, different seeds differ", "[random]") {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const auto va = a.next_u64();
    REQUIRE(va == b.next_u64());
    (void)c;
  }
  Rng d(42);
  int equal = 0;
  for (int i = 0; i < 100; ++i) equal += d.next_u64() == c.next_u64();
  REQUIRE(equal == 0);
}

TEST_CASE("normal draws have mean 0 and variance 1", "[random]") {
  Rng r(7);
  const int n = 200000;
  double s = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const double v = r.normal();
    s += v;
    s2 += v * v;
  }
  const double mean = s / n, var = s2 / n - mean * mean;
  REQUIRE(std::abs(mean) < 5.0 / std::sqrt(n));
  REQUIRE(std::abs(var - 1.0) < 0.02);
}

TEST_CASE("uniform and bounded integers stay in range and cover it", "[random]") {
  Rng r(3);
  int counts[7] = {};
  for (int i = 0; i < 70000; ++i) {
    const double u = r.uniform();
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    const auto k = r.below(7);
    REQUIRE(k < 7);
    ++counts[k];
  }
  for (int c : counts) REQUIRE(std::abs(c - 10000) < 500);
}

TEST_CASE("derived seeds depend on every path element and its order", "[random]") {
  using rcnav::derive_seed;
  REQUIRE(derive_seed(1, {2, 3}) != derive_seed(1, {3, 2}));
  REQUIRE(derive_seed(1, {2, 3}) != derive_seed(1, {2, 4}));
  REQUIRE(derive_seed(1, {2, 3}) != derive_seed(2, {2, 3}));
  REQUIRE(derive_seed(1, {2, 3}) == derive_seed(1, {2, 3}));
  REQUIRE(rcnav::hash_name("ch3.recna") != rcnav::hash_name("ch3.tmaze"));
}

}  // namespace rcnav_test_kernels_random
