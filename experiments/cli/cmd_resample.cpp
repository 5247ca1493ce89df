// rcnav resample: changes the sampling rate of time series by P/Q, column by column, as
// Matlab's resample(x, P, Q) (kernels::resample; used for the thesis's downsampling d_t).
#include <memory>
#include <string>
#include <vector>

#include "common.hpp"
#include "rcnav/kernels/resample.hpp"

namespace rcnav::cli {

namespace {

struct ResampleArgs {
  std::string in, out;
  long long up = 1, down = 1;
};

void resample(const ResampleArgs& a) {
  require_output_folder("--out", a.out);
  constexpr long long kMaxFactor = 1 << 16;  // keeps the FIR (20 max(P, Q) + 1 taps) small
  if (a.up < 1 || a.up > kMaxFactor)
    throw ArgumentError("--up", std::to_string(a.up), "must be an integer in [1, 65536]");
  if (a.down < 1 || a.down > kMaxFactor)
    throw ArgumentError("--down", std::to_string(a.down), "must be an integer in [1, 65536]");
  const npy::Array x = load_array("--in", a.in);
  const Sequences s = sequences_argument("--in", a.in, x);
  if (s.length() == 0) throw ArgumentError("--in", a.in, "has no rows (time steps)");
  std::vector<MatrixXd> out;
  out.reserve(s.items.size());
  for (const MatrixXd& m : s.items) out.push_back(kernels::resample(m, static_cast<int>(a.up), static_cast<int>(a.down)));
  npy::Array y = sequences_to_array(out, s.batched);
  if (x.shape.size() == 1) y.shape = {y.shape[0]};  // 1-D in, 1-D out
  save_array("--out", a.out, y);
}

}  // namespace

Command add_resample(CLI::App& root) {
  auto args = std::make_shared<ResampleArgs>();
  CLI::App* app = root.add_subcommand("resample", "resample time series by P/Q along time (Matlab resample)");
  app->footer("Output: ceil(T * P / Q) rows per sequence; 1-D, 2-D and 3-D (B, T, n) inputs keep their rank.");
  app->add_option("--in", args->in, "input series (T,), (T, n) or (B, T, n)")->required();
  app->add_option("--up", args->up, "upsampling factor P >= 1")->required();
  app->add_option("--down", args->down, "downsampling factor Q >= 1")->required();
  app->add_option("--out", args->out, "output series (.npy)")->required();
  return {app, [args] { resample(*args); }};
}

}  // namespace rcnav::cli
