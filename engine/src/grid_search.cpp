// Grid search and random-reservoir statistics, evaluated in parallel with TBB.
#include "rcnav/engine/grid_search.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_group.h>
#include <tbb/task_arena.h>

#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/threading.hpp"

namespace rcnav::engine {
namespace {

// Runs task(i) for i in [0, n) as TBB tasks, on `threads` threads (0 = the calling arena's);
// each task's kernels run serially.
template <class Task>
void parallel_tasks(Index n, int threads, const Task& task) {
  auto loop = [&] {
    // A loop nested in a task whose group is cancelled (a failing sibling sweep point) stops
    // early without an exception; its unfilled result slots must never be read, so report it.
    tbb::task_group_context context;
    tbb::parallel_for(
        tbb::blocked_range<Index>(0, n, 1),
        [&](const tbb::blocked_range<Index>& r) {
          for (Index i = r.begin(); i != r.end(); ++i) {
            SerialKernelScope serial;
            task(i);
          }
        },
        context);
    if (context.is_group_execution_cancelled())
      throw std::runtime_error("reservoir loop cancelled before every task ran");
  };
  if (threads <= 0) return loop();
  tbb::task_arena arena(threads);
  arena.execute(loop);
}

StatisticSet statistics_of(const std::vector<MetricValues>& results) {
  std::map<std::string, std::vector<double>> values;
  for (const MetricValues& m : results)
    for (const auto& [name, v] : m) values[name].push_back(v);
  StatisticSet out;
  for (const auto& [name, v] : values) out[name] = make_statistic(v);
  return out;
}

}  // namespace

Statistic make_statistic(const std::vector<double>& values) {
  Statistic s;
  double sum = 0.0;
  int n = 0;
  for (double v : values)
    if (std::isfinite(v)) {
      sum += v;
      ++n;
    }
  s.n = n;
  if (n == 0) return s;
  s.mean = sum / n;
  double squares = 0.0;
  for (double v : values)
    if (std::isfinite(v)) squares += (v - s.mean) * (v - s.mean);
  s.std = n > 1 ? std::sqrt(squares / (n - 1)) : std::numeric_limits<double>::quiet_NaN();
  return s;
}

void for_each_reservoir(int count, const std::function<void(int)>& body,
                        const std::function<void()>& after_each, const ParallelOptions& options) {
  if (count < 0) throw InvalidArgument(fmt::format("reservoirs: {} must be >= 0", count));
  parallel_tasks(count, options.threads, [&](Index r) {
    body(static_cast<int>(r));
    if (after_each) after_each();
  });
}

StatisticSet evaluate_over_reservoirs(const ReservoirSpec& spec, int n_reservoirs,
                                      const ReservoirEvaluator& fn, const ParallelOptions& options) {
  if (n_reservoirs < 1)
    throw InvalidArgument(fmt::format("n_reservoirs: {} must be >= 1", n_reservoirs));
  std::vector<MetricValues> results(static_cast<std::size_t>(n_reservoirs));
  parallel_tasks(n_reservoirs, options.threads, [&](Index r) {
    ReservoirSpec s = spec;
    s.seed = derive_seed(spec.seed, {static_cast<std::uint64_t>(r)});
    results[static_cast<std::size_t>(r)] = fn(s, static_cast<int>(r));
  });
  return statistics_of(results);
}

Statistic evaluate_over_reservoirs(const ReservoirSpec& spec, int n_reservoirs,
                                   const ScalarEvaluator& fn, const ParallelOptions& options) {
  const StatisticSet set = evaluate_over_reservoirs(
      spec, n_reservoirs,
      ReservoirEvaluator([&](const ReservoirSpec& s, int r) { return MetricValues{{"value", fn(s, r)}}; }),
      options);
  return set.at("value");
}

std::vector<GridPoint> make_grid(const ReservoirSpec& base, const std::vector<GridAxis>& axes) {
  Index count = 1;
  for (const GridAxis& axis : axes) {
    if (axis.values.empty())
      throw InvalidArgument(fmt::format("grid: axis '{}' has no values", axis.field));
    count *= static_cast<Index>(axis.values.size());
  }
  std::vector<GridPoint> points(static_cast<std::size_t>(count));
  for (Index p = 0; p < count; ++p) {
    GridPoint& point = points[static_cast<std::size_t>(p)];
    point.index = p;
    point.spec = base;
    point.values.resize(axes.size());
    // Mixed-radix digits of p, last axis fastest.
    Index rest = p;
    for (std::size_t a = axes.size(); a-- > 0;) {
      const auto n = static_cast<Index>(axes[a].values.size());
      point.values[a] = axes[a].values[static_cast<std::size_t>(rest % n)];
      rest /= n;
    }
    try {
      for (std::size_t a = 0; a < axes.size(); ++a)
        set_field(point.spec, axes[a].field, point.values[a]);
      point.spec.validate();
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(fmt::format("grid point {}: {}", p, e.what()));
    }
  }
  return points;
}

std::vector<GridPoint> grid_search(const ReservoirSpec& base, const std::vector<GridAxis>& axes,
                                   const ReservoirEvaluator& fn, const GridSearchOptions& options) {
  if (options.n_reservoirs < 1)
    throw InvalidArgument(fmt::format("n_reservoirs: {} must be >= 1", options.n_reservoirs));
  std::vector<GridPoint> points = make_grid(base, axes);
  const auto R = static_cast<Index>(options.n_reservoirs);
  for (GridPoint& p : points) p.per_reservoir.resize(static_cast<std::size_t>(R));
  parallel_tasks(static_cast<Index>(points.size()) * R, options.threads, [&](Index task) {
    GridPoint& point = points[static_cast<std::size_t>(task / R)];
    const Index r = task % R;
    ReservoirSpec s = point.spec;
    s.seed = derive_seed(base.seed, {static_cast<std::uint64_t>(point.index),
                                     static_cast<std::uint64_t>(r)});
    point.per_reservoir[static_cast<std::size_t>(r)] = fn(s, static_cast<int>(r));
  });
  for (GridPoint& p : points) p.statistics = statistics_of(p.per_reservoir);
  return points;
}

Index best_point(const std::vector<GridPoint>& points, const std::string& metric, bool maximize) {
  Index best = -1;
  double best_value = 0.0;
  for (const GridPoint& p : points) {
    const auto it = p.statistics.find(metric);
    if (it == p.statistics.end() || !std::isfinite(it->second.mean)) continue;
    const double v = it->second.mean;
    if (best < 0 || (maximize ? v > best_value : v < best_value)) {
      best = p.index;
      best_value = v;
    }
  }
  return best;
}

}  // namespace rcnav::engine
