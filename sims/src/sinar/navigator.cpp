#include "rcnav/sims/sinar/navigator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "rcnav/kernels/error.hpp"

namespace rcnav::sims::sinar {
namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
}

void NavigatorOptions::validate() const {
  const auto require = [](bool ok, const char* field, double v, const char* rule) {
    if (!ok) throw InvalidArgument(fmt::format("navigator option {} must be {}, got {}", field, rule, v));
  };
  require(cell > 0 && std::isfinite(cell), "cell", cell, "> 0");
  require(clearance >= 0 && std::isfinite(clearance), "clearance", clearance, ">= 0");
  require(lookahead >= 0 && std::isfinite(lookahead), "lookahead", lookahead, ">= 0");
  require(heading_gain > 0 && heading_gain <= 1, "heading_gain", heading_gain, "in (0, 1]");
  require(noise_deg >= 0 && std::isfinite(noise_deg), "noise_deg", noise_deg, ">= 0");
  reactive.validate();
}

struct NavigationCache::Entry {
  std::vector<std::uint8_t> free;
  std::vector<std::unique_ptr<std::vector<float>>> fields;  // per target, built on demand
};

NavigationCache::NavigationCache(std::shared_ptr<const WorldGeometry> geometry, double radius, const NavigatorOptions& options)
    : geo_(std::move(geometry)), radius_(radius), clearance_(options.clearance), cell_(options.cell) {
  if (!geo_) throw InvalidArgument("NavigationCache: geometry is null");
  if (!(radius > 0)) throw InvalidArgument(fmt::format("navigator: robot radius must be > 0, got {}", radius));
  options.validate();
  const MapSpec& m = geo_->spec();
  nx_ = std::max(1, static_cast<int>(std::ceil(m.width / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(m.height / cell_)));
}

NavigationCache::~NavigationCache() = default;

const std::vector<float>& NavigationCache::field(const std::vector<std::uint8_t>& state, int target) {
  const MapSpec& m = geo_->spec();
  if (target < 0 || target >= static_cast<int>(m.targets.size()))
    throw InvalidArgument(fmt::format("navigator: no target {} in map '{}'", target, m.name));
  const std::lock_guard<std::mutex> lock(mutex_);
  auto& entry = entries_[state];
  if (!entry) {
    // Free cells: the robot (plus clearance) at the cell centre touches no wall and no
    // visible blinker or object. Moving obstacles are left to the reactive terms.
    entry = std::make_unique<Entry>();
    entry->fields.resize(m.targets.size());
    const double r = radius_ + clearance_;
    std::vector<Segment> dyn;
    for (std::size_t i = 0; i < m.blinkers.size(); ++i)
      if (state.at(i))
        for (const auto& s : m.blinkers[i].shape.segments()) dyn.push_back(s);
    for (std::size_t i = 0; i < m.objects.size(); ++i)
      if (state.at(m.blinkers.size() + i))
        for (const auto& s : m.objects[i].shape.segments()) dyn.push_back(s);
    entry->free.assign(static_cast<std::size_t>(nx_) * ny_, 0);
    for (int iy = 0; iy < ny_; ++iy)
      for (int ix = 0; ix < nx_; ++ix) {
        const Vec2 c{(ix + 0.5) * cell_, (iy + 0.5) * cell_};
        bool ok = c.x >= r && c.y >= r && c.x <= m.width - r && c.y <= m.height - r && !geo_->walls().capsule_hits(c, c, r);
        for (std::size_t k = 0; ok && k < dyn.size(); ++k) ok = point_segment_distance(c, dyn[k]) >= r;
        entry->free[static_cast<std::size_t>(iy) * nx_ + ix] = ok;
      }
  }
  auto& slot = entry->fields[static_cast<std::size_t>(target)];
  if (slot) return *slot;
  // Dijkstra from the goal cells (where the robot's centre touches the target) over free
  // cells, 8-connected, without cutting corners past a blocked cell.
  const std::vector<std::uint8_t>& free = entry->free;
  slot = std::make_unique<std::vector<float>>(static_cast<std::size_t>(nx_) * ny_, kInf);
  std::vector<float>& f = *slot;
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  const auto segs = m.targets[static_cast<std::size_t>(target)].shape.segments();
  const double reach = radius_ + 0.5 * cell_;
  const Box b = m.targets[static_cast<std::size_t>(target)].shape.bounds();
  const int x0 = std::max(0, static_cast<int>((b.lo.x - reach) / cell_));
  const int x1 = std::min(nx_ - 1, static_cast<int>((b.hi.x + reach) / cell_));
  const int y0 = std::max(0, static_cast<int>((b.lo.y - reach) / cell_));
  const int y1 = std::min(ny_ - 1, static_cast<int>((b.hi.y + reach) / cell_));
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) {
      const Vec2 c{(ix + 0.5) * cell_, (iy + 0.5) * cell_};
      double d = SegmentGrid::kMiss;
      for (const auto& s : segs) d = std::min(d, point_segment_distance(c, s));
      if (d <= reach && !geo_->walls().capsule_hits(c, c, radius_)) {
        const int k = iy * nx_ + ix;
        f[static_cast<std::size_t>(k)] = 0.0f;
        queue.push({0.0f, k});
      }
    }
  const float h = static_cast<float>(cell_), hd = h * std::sqrt(2.0f);
  while (!queue.empty()) {
    const auto [d, k] = queue.top();
    queue.pop();
    if (d > f[static_cast<std::size_t>(k)]) continue;
    const int ix = k % nx_, iy = k / nx_;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (!dx && !dy) continue;
        const int jx = ix + dx, jy = iy + dy;
        if (jx < 0 || jy < 0 || jx >= nx_ || jy >= ny_) continue;
        const int j = jy * nx_ + jx;
        if (!free[static_cast<std::size_t>(j)]) continue;
        if (dx && dy && (!free[static_cast<std::size_t>(iy * nx_ + jx)] || !free[static_cast<std::size_t>(jy * nx_ + ix)])) continue;
        const float nd = d + (dx && dy ? hd : h);
        if (nd < f[static_cast<std::size_t>(j)]) {
          f[static_cast<std::size_t>(j)] = nd;
          queue.push({nd, j});
        }
      }
  }
  return f;
}

NavigatorController::NavigatorController(const World& world, double radius, const RaySensorArray& sensors,
                                         NavigatorOptions options, std::shared_ptr<NavigationCache> cache)
    : world_(&world), radius_(radius), options_((options.validate(), options)),
      fallback_(sensors, [&] {
        ReactiveOptions r = options.reactive;
        r.seek_targets = true;
        return r;
      }()),
      cache_(cache ? std::move(cache) : std::make_shared<NavigationCache>(world.shared_geometry(), radius, options)) {
  nx_ = cache_->columns();
  ny_ = cache_->rows();
  if (std::abs(cache_->cell() - options_.cell) > 1e-12)
    throw InvalidArgument(fmt::format("navigator: cache cell {} differs from option cell {}", cache_->cell(), options_.cell));
}

void NavigatorController::reset(std::uint64_t seed) {
  rng_ = Rng(derive_seed(seed, {1}));
  fallback_.reset(derive_seed(seed, {2}));
  field_target_ = -1;  // the world may have been reset
  field_ = nullptr;
}

int NavigatorController::cell_of(Vec2 p) const noexcept {
  const int ix = std::clamp(static_cast<int>(p.x / options_.cell), 0, nx_ - 1);
  const int iy = std::clamp(static_cast<int>(p.y / options_.cell), 0, ny_ - 1);
  return iy * nx_ + ix;
}

const std::vector<float>& NavigatorController::field(int target) {
  const MapSpec& m = world_->spec();
  const std::size_t nb = m.blinkers.size(), no = m.objects.size();
  bool same = field_ && field_target_ == target && state_.size() == nb + no;
  for (std::size_t i = 0; same && i < nb; ++i) same = state_[i] == world_->blinker_on(static_cast<int>(i));
  for (std::size_t i = 0; same && i < no; ++i) same = state_[nb + i] == world_->object_visible(static_cast<int>(i));
  if (!same) {
    state_.resize(nb + no);
    for (std::size_t i = 0; i < nb; ++i) state_[i] = world_->blinker_on(static_cast<int>(i));
    for (std::size_t i = 0; i < no; ++i) state_[nb + i] = world_->object_visible(static_cast<int>(i));
    field_ = &cache_->field(state_, target);
    field_target_ = target;
  }
  return *field_;
}

double NavigatorController::path_length(int target, Vec2 p) {
  return field(target)[static_cast<std::size_t>(cell_of(p))];
}

Action NavigatorController::act(const Observation& obs) {
  // The reactive rule runs every step (its filters and escape state stay current); it is
  // also the fallback when no target can be reached.
  const Action reactive = fallback_.act(obs);
  const ReactiveTerms& terms = fallback_.last_terms();
  int target = -1;
  for (std::size_t i = 0; i < world_->spec().targets.size(); ++i)
    if (world_->target_visible(static_cast<int>(i))) {
      target = static_cast<int>(i);
      break;
    }
  if (target < 0 || terms.escaping || terms.target >= 0) return reactive;  // no goal, escaping, or target in sight
  const std::vector<float>& f = field(target);
  const auto at = [&](int cell) { return static_cast<double>(f[static_cast<std::size_t>(cell)]); };

  // Start from the best cell around the robot (its own may be too close to a wall).
  const Vec2 p = obs.pose.position();
  const int c0 = cell_of(p);
  int cur = -1;
  double best = kInf;
  for (int dy = -3; dy <= 3; ++dy)
    for (int dx = -3; dx <= 3; ++dx) {
      const int jx = c0 % nx_ + dx, jy = c0 / nx_ + dy;
      if (jx < 0 || jy < 0 || jx >= nx_ || jy >= ny_) continue;
      const double v0 = at(jy * nx_ + jx);
      if (!(v0 < best)) continue;
      const double v = v0 + options_.cell * std::sqrt(static_cast<double>(dx * dx + dy * dy));
      if (v < best) {
        best = v;
        cur = jy * nx_ + jx;
      }
    }
  if (cur < 0 || !std::isfinite(best)) return reactive;  // unreachable: wander
  // Walk down the field to the aim point.
  const int steps = std::max(1, static_cast<int>(options_.lookahead / options_.cell));
  for (int s = 0; s < steps; ++s) {
    int next = cur;
    double v = at(cur);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int jx = cur % nx_ + dx, jy = cur / nx_ + dy;
        if (jx < 0 || jy < 0 || jx >= nx_ || jy >= ny_) continue;
        const double w = at(jy * nx_ + jx);
        if (w < v) {
          v = w;
          next = jy * nx_ + jx;
        }
      }
    if (next == cur) break;
    cur = next;
  }
  Vec2 aim{(cur % nx_ + 0.5) * options_.cell, (cur / nx_ + 0.5) * options_.cell};
  if (at(cur) == 0.0) aim = world_->spec().targets[static_cast<std::size_t>(target)].shape.bounds().centre();
  const double desired = std::atan2(aim.y - p.y, aim.x - p.x);
  double turn = rad2deg(options_.heading_gain * wrap_angle(desired - obs.pose.heading));
  turn -= options_.reactive.near_gain_deg * terms.near;
  if (options_.noise_deg > 0) turn += options_.noise_deg * rng_.normal();
  return {turn, reactive.speed};
}

}  // namespace rcnav::sims::sinar
