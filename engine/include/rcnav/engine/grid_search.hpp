#pragma once
// Hyper-parameter grid search and statistics over random reservoirs.
//
// The thesis reports most numbers as mean and std over 30 random reservoirs; Statistic is
// that result. A grid is any set of ReservoirSpec fields (by name, see set_field) with lists
// of values; the Cartesian product x reservoir index is evaluated in parallel with TBB.
//
// Determinism: grid point p (last axis fastest) and reservoir r get the seed
// derive_seed(base.seed, {p, r}); evaluate_over_reservoirs gives reservoir r the seed
// derive_seed(spec.seed, {r}). Each task writes only its own result slot and runs its
// kernels serially (SerialKernelScope), so results do not depend on thread count or order.
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "rcnav/engine/reservoir_spec.hpp"

namespace rcnav::engine {

struct Statistic {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double std = std::numeric_limits<double>::quiet_NaN();  // sample std (n - 1); NaN for n < 2
  int n = 0;
};
// Of finite values only (NaN entries are skipped and not counted in n).
Statistic make_statistic(const std::vector<double>& values);

// Named scores of one evaluated reservoir, e.g. {"train_cr": 0.95, "test_cr": 0.93}.
using MetricValues = std::map<std::string, double>;
using StatisticSet = std::map<std::string, Statistic>;

// Evaluates one reservoir: `spec` already carries that reservoir's seed. Must be callable
// concurrently from several threads (build models locally; share only read-only data).
using ReservoirEvaluator = std::function<MetricValues(const ReservoirSpec& spec, int reservoir)>;
using ScalarEvaluator = std::function<double(const ReservoirSpec& spec, int reservoir)>;

struct ParallelOptions {
  int threads = 0;  // TBB threads for this call (0 = the calling arena: rcnav::thread_count() at top level)
};

// The parallel loop behind evaluate_over_reservoirs and grid_search, for callers that keep
// richer per-reservoir results than MetricValues: body(r) for r in [0, count) as TBB tasks
// (on options.threads threads; 0 = the calling arena's), each task's kernels serial
// (SerialKernelScope); after_each (may be empty) runs once per finished r, on the worker.
// Results must go to per-r slots, so the outcome does not depend on the schedule. count = 0
// does nothing; count < 0 throws InvalidArgument.
void for_each_reservoir(int count, const std::function<void(int)>& body,
                        const std::function<void()>& after_each = {},
                        const ParallelOptions& options = {});

// Runs fn for n_reservoirs seeds in parallel; statistic per metric name (a metric missing
// from some reservoirs counts only where present).
StatisticSet evaluate_over_reservoirs(const ReservoirSpec& spec, int n_reservoirs,
                                      const ReservoirEvaluator& fn,
                                      const ParallelOptions& options = {});
Statistic evaluate_over_reservoirs(const ReservoirSpec& spec, int n_reservoirs,
                                   const ScalarEvaluator& fn, const ParallelOptions& options = {});

struct GridAxis {
  std::string field;                // a ReservoirSpec field name, e.g. "leak"
  std::vector<std::string> values;  // TOML value texts, e.g. {"0.6", "0.8", "1"}
};

struct GridPoint {
  Index index = 0;                   // p, last axis fastest
  std::vector<std::string> values;   // one per axis
  ReservoirSpec spec;                // base with the values set (seed = base seed)
  std::vector<MetricValues> per_reservoir;
  StatisticSet statistics;
};

struct GridSearchOptions {
  int n_reservoirs = 30;
  int threads = 0;  // 0 = the calling arena: rcnav::thread_count() at top level
};

// The Cartesian product of the axes applied to base; every point is validated before any
// evaluation starts (InvalidArgument naming the field and value). Unknown fields throw.
std::vector<GridPoint> make_grid(const ReservoirSpec& base, const std::vector<GridAxis>& axes);

// Evaluates every point x reservoir in parallel.
std::vector<GridPoint> grid_search(const ReservoirSpec& base, const std::vector<GridAxis>& axes,
                                   const ReservoirEvaluator& fn,
                                   const GridSearchOptions& options = {});

// Index of the point with the best mean of `metric` (NaN means are never best); -1 if none.
Index best_point(const std::vector<GridPoint>& points, const std::string& metric,
                 bool maximize = true);

}  // namespace rcnav::engine
