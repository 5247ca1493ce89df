#pragma once
// Seeded random numbers that are identical on every platform and thread schedule.
//
// Why not <random>'s distributions: std::normal_distribution and friends are
// implementation-defined, so the same seed gives different numbers with another standard
// library. rcnav fixes the algorithms: SplitMix64 for seed derivation, xoshiro256** for the
// stream, Box-Muller for Gaussians.
//
// Seed-derivation rule (see ARCHITECTURE.md): every random stream is addressed by a path of
// integers, e.g. derive_seed(base, {experiment_hash, point, reservoir, purpose}). A task
// never draws from another task's stream, so results do not depend on thread count or order.
#include <cstdint>
#include <initializer_list>
#include <span>
#include <string_view>

namespace rcnav {

// SplitMix64 finaliser: a bijective 64-bit mix.
std::uint64_t mix64(std::uint64_t x) noexcept;

// Seed of a sub-stream: folds each element of `path` into `base` with mix64.
std::uint64_t derive_seed(std::uint64_t base, std::initializer_list<std::uint64_t> path) noexcept;
// The same for a path built at run time.
std::uint64_t derive_seed(std::uint64_t base, std::span<const std::uint64_t> path) noexcept;

// Stable 64-bit hash of a name (FNV-1a), e.g. to put an experiment ID in a seed path.
std::uint64_t hash_name(std::string_view name) noexcept;

// xoshiro256** generator seeded through SplitMix64. Cheap to copy; one per task.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) noexcept;
  std::uint64_t next_u64() noexcept;
  // Uniform in [0, 1) with 53 random bits.
  double uniform() noexcept;
  // Uniform in [lo, hi).
  double uniform(double lo, double hi) noexcept;
  // Uniform integer in [0, n), n > 0 (Lemire's method, no modulo bias).
  std::uint64_t below(std::uint64_t n) noexcept;
  // Standard normal N(0, 1) by Box-Muller (the second value is cached).
  double normal() noexcept;
  // +1 or -1 with equal probability.
  double sign() noexcept;

 private:
  std::uint64_t s_[4];
  double cached_normal_ = 0.0;
  bool has_cached_normal_ = false;
};

}  // namespace rcnav
