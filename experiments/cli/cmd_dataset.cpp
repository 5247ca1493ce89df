// rcnav dataset: writes a benchmark series (engine/datasets.hpp) as .npy, for scripts that
// compare rcnav with other RC libraries on the same data.
#include <memory>
#include <string>

#include <fmt/format.h>

#include "common.hpp"
#include "rcnav/engine/datasets.hpp"

namespace rcnav::cli {

namespace {

struct DatasetArgs {
  std::string kind, out, out_target;
  long long samples = 0;
  engine::MackeyGlassOptions mackey_glass;
  engine::NarmaOptions narma;
  unsigned long long seed = 1;
};

// An engine option error (e.g. "mackey_glass.dt: 0.3 must be ...") names the flag instead.
template <class F>
void with_flag_names(F&& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    std::string m = e.what();
    for (const char* prefix : {"mackey_glass.", "narma."})
      if (m.rfind(prefix, 0) == 0) m = "--" + m.substr(std::string(prefix).size());
    throw InvalidArgument(m);
  }
}

void dataset(DatasetArgs a) {
  require_output_folder("--out", a.out);
  if (a.samples < 1 || a.samples > (1LL << 32))
    throw ArgumentError("--samples", std::to_string(a.samples), "must be an integer in [1, 2^32]");
  require_memory("--samples", std::to_string(a.samples), 16.0 * static_cast<double>(a.samples), "the series");
  const Index n = static_cast<Index>(a.samples);
  if (a.kind == "narma") {
    if (a.out_target.empty()) throw ArgumentError("--out-target", "", "narma needs a file for its target y");
    require_output_folder("--out-target", a.out_target);
    a.narma.seed = a.seed;
    engine::NarmaSeries s;
    with_flag_names([&] { s = engine::narma(n, a.narma); });
    save_matrix_argument("--out", a.out, s.u);
    save_matrix_argument("--out-target", a.out_target, s.y);
    return;
  }
  if (!a.out_target.empty()) throw ArgumentError("--out-target", a.out_target, "only narma has a separate target");
  VectorXd x;
  if (a.kind == "mackey-glass")
    with_flag_names([&] { x = engine::mackey_glass(n, a.mackey_glass); });
  else
    x = engine::memory_capacity_input(n, a.seed);
  save_matrix_argument("--out", a.out, x);
}

}  // namespace

Command add_dataset(CLI::App& root) {
  auto args = std::make_shared<DatasetArgs>();
  CLI::App* app = root.add_subcommand("dataset", "write a benchmark series: mackey-glass, narma or memory-capacity");
  app->footer(
      "Output: (samples, 1) float64 .npy, time along rows.\n"
      "  mackey-glass     dx/dt = 0.2 x(t-tau) / (1 + x(t-tau)^10) - 0.1 x, forward Euler of --dt from\n"
      "                   x = --x0 on [-tau, 0], one sample every --subsample steps (docs/engine.md)\n"
      "  narma            NARMA of --order (10): --out gets u ~ U[0, 0.5], --out-target gets y\n"
      "  memory-capacity  u ~ U[-0.8, 0.8] (Jaeger 2002); targets are u delayed by k");
  app->add_option("kind", args->kind, "mackey-glass, narma or memory-capacity")
      ->required()
      ->check(CLI::IsMember({"mackey-glass", "narma", "memory-capacity"}));
  app->add_option("--samples", args->samples, "length of the series")->required();
  app->add_option("--out", args->out, "output .npy (narma: the input u)")->required();
  app->add_option("--out-target", args->out_target, "narma: output .npy for the target y");
  app->add_option("--tau", args->mackey_glass.tau, "mackey-glass delay")->capture_default_str();
  app->add_option("--dt", args->mackey_glass.dt, "mackey-glass Euler step (tau / dt whole)")->capture_default_str();
  app->add_option("--subsample", args->mackey_glass.subsample, "mackey-glass Euler steps per sample")
      ->capture_default_str();
  app->add_option("--x0", args->mackey_glass.x0, "mackey-glass constant history")->capture_default_str();
  app->add_option("--order", args->narma.order, "narma order N")->capture_default_str();
  app->add_option("--seed", args->seed, "seed of the random inputs (narma, memory-capacity)")
      ->check(non_negative_integer())
      ->capture_default_str();
  return {app, [args] { dataset(*args); }};
}

}  // namespace rcnav::cli
