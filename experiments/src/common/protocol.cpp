#include "common/protocol.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/threading.hpp"

namespace rcnav::experiments {

engine::ReservoirSpec reservoir_from_config(const Config& config, std::string_view table,
                                            std::initializer_list<std::string_view> ignore) {
  const auto entries = config.table_entries(table);
  if (!entries)
    throw InvalidArgument(fmt::format("{}: missing [{}] table in the config", config.origin(), table));
  engine::ReservoirSpec spec;
  for (const auto& [key, text] : *entries) {
    if (std::find(ignore.begin(), ignore.end(), key) != ignore.end()) continue;
    try {
      engine::set_field(spec, key, text);
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(fmt::format("{}.{}: {}", table, key, e.what()));
    }
  }
  try {
    spec.validate();
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(fmt::format("[{}] {}", table, e.what()));
  }
  return spec;
}

int reservoir_count(const RunContext& context) {
  if (context.reservoirs > 0) return context.reservoirs;
  return static_cast<int>(context.config.integer_in("protocol.reservoirs", 1, 100000));
}

ResultRow make_row(const std::string& experiment, const std::string& metric, const std::string& unit,
                   const Statistic& stat, const Config& config, std::string_view thesis_key,
                   std::string_view thesis_std_key) {
  ResultRow row;
  row.experiment = experiment;
  row.metric = metric;
  row.unit = unit;
  row.rcnav_mean = stat.mean;
  row.rcnav_std = stat.std;
  row.n = stat.n;
  if (!thesis_key.empty() && config.has(thesis_key)) row.thesis = config.number(thesis_key);
  if (!thesis_std_key.empty() && config.has(thesis_std_key)) row.thesis_std = config.number(thesis_std_key);
  return row;
}

void note_if_notable(ResultRow& row, const std::string& why) {
  if (row.differs_notably()) row.note = why;
}

void for_each_reservoir(int count, Progress* progress, const std::function<void(int)>& body) {
  if (progress != nullptr) progress->add_stage(count);
  engine::for_each_reservoir(count, body, [&] {
    if (progress != nullptr) progress->advance();
  });
}

std::uint64_t data_seed(const RunContext& context, std::initializer_list<std::uint64_t> path) {
  if (context.id.empty()) throw InvalidArgument("data_seed: the run context has no experiment ID");
  std::vector<std::uint64_t> full{hash_name(context.id)};
  full.insert(full.end(), path.begin(), path.end());
  return derive_seed(context.seed, std::span<const std::uint64_t>(full));
}

std::uint64_t reservoir_seed(std::uint64_t base, int r, std::uint64_t purpose) {
  return derive_seed(base, {static_cast<std::uint64_t>(r), purpose});
}

std::string fixed(double v, int digits) { return fmt::format("{:.{}f}", v, digits); }

}  // namespace rcnav::experiments
