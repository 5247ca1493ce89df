// ReservoirSpec checks and derived quantities (leak rates of pools).
#include "rcnav/engine/reservoir_spec.hpp"

#include <unistd.h>

#include <cmath>

#include <fmt/format.h>

#include "rcnav/kernels/error.hpp"

namespace rcnav::engine {
namespace {

void require(bool ok, std::string_view field, double value, std::string_view rule) {
  if (!ok) throw InvalidArgument(fmt::format("{}: {} {}", field, value, rule));
}

void require_fraction(std::string_view field, double v) {
  require(std::isfinite(v) && v >= 0.0 && v <= 1.0, field, v, "must be in [0, 1]");
}

void require_nonnegative(std::string_view field, double v) {
  require(std::isfinite(v) && v >= 0.0, field, v, "must be finite and >= 0");
}

void require_rate(std::string_view field, double v) {
  require(std::isfinite(v) && v > 0.0 && v <= 1.0, field, v, "must be in (0, 1]");
}

// Largest n_r validate() accepts (keeps n_r^2 and 32-bit sparse indices exact; docs/cli.md).
// A spec whose W would need more memory than the machine has is refused too, before anything
// is allocated.
constexpr Index kMaxReservoirSize = 1'000'000;

double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

// Peak bytes of generating W: 16-byte triplets of its nonzeros, then the operator (dense
// 8 n^2 or CSR 12 per nonzero, whichever is smaller, as the density crossover picks).
double weight_bytes(Index size, double fraction) {
  const double n = static_cast<double>(size), nonzeros = n * n * fraction;
  return 16.0 * nonzeros + std::min(8.0 * n * n, 12.0 * nonzeros + 4.0 * n);
}

}  // namespace

std::vector<Index> ReservoirSpec::pool_sizes() const {
  std::vector<Index> sizes;
  sizes.reserve(pools.size());
  Index total = 0, fraction_pools = 0, last_fraction_pool = -1;
  for (std::size_t p = 0; p < pools.size(); ++p) {
    const LeakPool& pool = pools[p];
    Index n = pool.count;
    if (n <= 0) {
      n = static_cast<Index>(std::llround(pool.fraction * static_cast<double>(size)));
      ++fraction_pools;
      last_fraction_pool = static_cast<Index>(p);
    }
    sizes.push_back(n);
    total += n;
  }
  // Rounding of fractions may miss `size` by at most one unit per fraction pool.
  const Index remainder = size - total;
  if (remainder != 0 && last_fraction_pool >= 0 && std::abs(remainder) <= fraction_pools &&
      sizes[static_cast<std::size_t>(last_fraction_pool)] + remainder >= 1) {
    sizes[static_cast<std::size_t>(last_fraction_pool)] += remainder;
    total = size;
  }
  if (!pools.empty() && total != size)
    throw InvalidArgument(
        fmt::format("pools: pool sizes add up to {} units but size is {}", total, size));
  return sizes;
}

VectorXd ReservoirSpec::leak_rates() const {
  if (pools.empty()) return VectorXd::Constant(1, leak);
  const std::vector<Index> sizes = pool_sizes();
  VectorXd rates(size);
  Index offset = 0;
  for (std::size_t p = 0; p < pools.size(); ++p) {
    rates.segment(offset, sizes[p]).setConstant(pools[p].rate);
    offset += sizes[p];
  }
  return rates;
}

void ReservoirSpec::validate() const {
  if (size < 1) throw InvalidArgument(fmt::format("size: {} must be >= 1", size));
  if (size > kMaxReservoirSize)
    throw InvalidArgument(fmt::format("size: {} must be <= {}", size, kMaxReservoirSize));
  require_fraction("reservoir_fraction", reservoir_fraction);
  // Refused before anything is allocated (a bad_alloc or the OOM killer would come later).
  if (const double need = weight_bytes(size, reservoir_fraction), have = physical_memory_bytes();
      have > 0 && need > have)
    throw InvalidArgument(fmt::format(
        "size: {} with reservoir_fraction {} needs about {:.3g} GB for W, more than this machine's {:.3g} GB of memory",
        size, reservoir_fraction, need / 1e9, have / 1e9));
  require_nonnegative("spectral_radius", spectral_radius);
  require_fraction("input_fraction", input_fraction);
  require_nonnegative("input_scaling", input_scaling);
  require_fraction("bias_fraction", bias_fraction);
  require_nonnegative("bias_scaling", bias_scaling);
  require_fraction("feedback_fraction", feedback_fraction);
  require_nonnegative("feedback_scaling", feedback_scaling);
  require_rate("leak", leak);
  if (!pools.empty()) {
    if (leak != 1.0)
      throw InvalidArgument(
          fmt::format("leak: {} given together with pools; give one leak or pools", leak));
    for (std::size_t p = 0; p < pools.size(); ++p) {
      const std::string name = fmt::format("pools[{}]", p);
      require_rate(name + ".rate", pools[p].rate);
      if (pools[p].count < 0)
        throw InvalidArgument(fmt::format("{}.count: {} must be >= 0", name, pools[p].count));
      if (pools[p].count == 0)
        require(std::isfinite(pools[p].fraction) && pools[p].fraction > 0.0 &&
                    pools[p].fraction <= 1.0,
                name + ".fraction", pools[p].fraction,
                "must be in (0, 1] (or give a count)");
    }
    (void)pool_sizes();  // throws when the pools do not add up to size
  }
  require_nonnegative("noise_variance", noise_variance);
  require(std::isfinite(threshold), "threshold", threshold, "must be finite");
  if (warmup < 0) throw InvalidArgument(fmt::format("warmup: {} must be >= 0", warmup));
  if (downsample < 1)
    throw InvalidArgument(fmt::format("downsample: {} must be >= 1", downsample));
  require_nonnegative("ridge", ridge);
}

bool ReservoirSpec::is_valid() const noexcept {
  try {
    validate();
    return true;
  } catch (...) {
    return false;
  }
}

}  // namespace rcnav::engine
