// The grid of Fig. 4.5: test CR of an event task against the downsampling rate d_t and the
// reservoir size n_r. ch4.event.epuck.dtsweep runs it on the thesis's task (the e-puck in E1,
// ch4.event.epuck); ch4.resample-vs-size on the SINAR event task of ch4.event.sinar (S3), the
// stand-in of the sessions before E1 existed, kept as a second world. One dataset for the
// whole grid; reservoir r of size n uses the same seed at every d_t, so curves compare the
// same random reservoirs.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/protocol.hpp"
#include "common/classification_task.hpp"
#include "rcnav/experiments/registry.hpp"
#include "ch4/event_data.hpp"
#include "rcnav/experiments/configs.hpp"
#include "rcnav/experiments/svg_plot.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"

namespace rcnav::experiments::ch4 {
namespace {

struct GridLabels {
  std::string id, title, figure, caption;
};

class ResampleVsSize final : public CatalogueExperiment {
 public:
  explicit ResampleVsSize(GridLabels labels) : CatalogueExperiment(labels.id), l_(std::move(labels)) {}

  ExperimentResult run(const RunContext& c) const override {
    const Config& cfg = c.config;
    const auto spec0 = reservoir_from_config(cfg);
    const auto dts = cfg.integers("grid.downsample");
    const auto sizes = cfg.integers("grid.size");
    if (dts.empty() || sizes.empty()) throw InvalidArgument("grid.downsample and grid.size must not be empty");
    for (auto d : dts)
      if (d < 1) throw InvalidArgument(fmt::format("grid.downsample: {} must be >= 1", d));
    for (auto s : sizes)
      if (s < 1) throw InvalidArgument(fmt::format("grid.size: {} must be >= 1", s));
    const int folds = static_cast<int>(cfg.integer_in("protocol.folds", 2, 1000));
    const int n = reservoir_count(c);
    const EventData ed = record_event_data(cfg, data_seed(c, {kRecording}));
    const ClassData& data = ed.data;

    const std::size_t nd = dts.size(), ns = sizes.size();
    const int tasks = static_cast<int>(nd * ns) * n;
    std::vector<double> cr(static_cast<std::size_t>(tasks), NAN);
    for_each_reservoir(tasks, c.progress, [&](int task) {
      const int r = task % n;
      const std::size_t point = static_cast<std::size_t>(task / n);
      const std::size_t si = point / nd, di = point % nd;
      auto spec = spec0;
      spec.size = sizes[si];
      spec.downsample = static_cast<int>(dts[di]);
      spec.warmup = std::max<Index>(1, spec0.warmup * spec0.downsample / spec.downsample);  // same time span
      spec.seed = reservoir_seed(c.seed, r, static_cast<std::uint64_t>(sizes[si]));
      cr[static_cast<std::size_t>(task)] = run_classification(spec, data, folds, 0).test_cr;
    });

    ExperimentResult res;
    SvgPlot plot(l_.title, "d_t", "test CR (%)");
    nlohmann::json grid = nlohmann::json::array();
    std::vector<std::vector<double>> mean(ns, std::vector<double>(nd, NAN));
    for (std::size_t si = 0; si < ns; ++si) {
      Series s{fmt::format("n_r = {}", sizes[si]), {}, {}, "", false};
      for (std::size_t di = 0; di < nd; ++di) {
        const auto begin = cr.begin() + static_cast<long>((si * nd + di) * static_cast<std::size_t>(n));
        const Statistic st = make_statistic(std::vector<double>(begin, begin + n));
        mean[si][di] = st.mean;
        res.rows.push_back(make_row(id(), fmt::format("test CR, d_t = {}, n_r = {}", dts[di], sizes[si]), "%", st,
                                    cfg, ""));
        s.x.push_back(static_cast<double>(dts[di]));
        s.y.push_back(st.mean);
        grid.push_back({{"downsample", dts[di]}, {"size", sizes[si]}, {"test_cr", st.mean}, {"std", st.std}});
      }
      plot.add(std::move(s));
    }
    plot.save((c.out_dir / l_.figure).string());
    res.figures.push_back({l_.figure, l_.caption});

    // Claims of Sec. 4.3.3 (made there for the e-puck task; checked on both worlds).
    auto avg = [&](std::size_t si) {
      double s = 0;
      for (double v : mean[si]) s += v;
      return s / static_cast<double>(nd);
    };
    const std::size_t small = static_cast<std::size_t>(std::min_element(sizes.begin(), sizes.end()) - sizes.begin());
    const std::size_t large = static_cast<std::size_t>(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
    res.claims.push_back({"larger reservoirs perform better (mean test CR over d_t)", avg(large) > avg(small),
                          fmt::format("n_r = {}: {:.1f} %, n_r = {}: {:.1f} %", sizes[large], avg(large), sizes[small],
                                      avg(small))});
    const std::size_t dmax = static_cast<std::size_t>(std::max_element(dts.begin(), dts.end()) - dts.begin());
    const auto& row = mean[large];
    auto best_index = [&](std::size_t si) {
      return static_cast<std::size_t>(std::max_element(mean[si].begin(), mean[si].end()) - mean[si].begin());
    };
    const std::size_t best = best_index(large);
    if (dts[dmax] > 30)
      res.claims.push_back({"performance deteriorates for d_t beyond 30", row[dmax] < row[best],
                            fmt::format("n_r = {}: best {:.1f} % at d_t = {}, {:.1f} % at d_t = {}", sizes[large],
                                        row[best], dts[best], row[dmax], dts[dmax])});
    // "bigger reservoirs (with more neurons) have more memory (while require less resampling)"
    auto best_dt = [&](std::size_t si) { return dts[best_index(si)]; };
    if (large != small)
      res.claims.push_back({"larger reservoirs need less resampling (best d_t of the largest n_r <= of the smallest)",
                            best_dt(large) <= best_dt(small),
                            fmt::format("best d_t: {} at n_r = {}, {} at n_r = {}", best_dt(large), sizes[large],
                                        best_dt(small), sizes[small])});
    if (cfg.has("thesis.best_downsample"))
      res.rows.push_back(make_row(id(), fmt::format("best d_t (n_r = {})", sizes[large]), "steps",
                                  make_statistic({static_cast<double>(dts[best])}), cfg, "thesis.best_downsample"));
    res.details() = {{"grid", grid}, {"best_downsample_largest_reservoir", dts[best]}, {"steps", ed.steps}};
    return res;
  }

 private:
  GridLabels l_;
};

}  // namespace

std::shared_ptr<const Experiment> make_resample_vs_size() {
  return std::make_shared<ResampleVsSize>(
      GridLabels{"ch4.resample-vs-size", "Fig. 4.5 on the SINAR event task (S3): test CR vs downsampling", "fig4_5_resample_vs_size.svg",
                 "Fig. 4.5 on S3: mean test CR vs d_t per n_r (SINAR events)"});
}

std::shared_ptr<const Experiment> make_event_epuck_dtsweep() {
  return std::make_shared<ResampleVsSize>(
      GridLabels{"ch4.event.epuck.dtsweep", "Fig. 4.5: test CR vs downsampling (e-puck, E1)", "fig4_5_dtsweep_epuck.svg",
                 "Fig. 4.5: mean test CR vs d_t per n_r (e-puck events in E1)"});
}

}  // namespace rcnav::experiments::ch4
