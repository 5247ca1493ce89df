// rcnav info: size, density and spectral radius of a reservoir matrix.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "common.hpp"
#include "rcnav/engine/model_io.hpp"
#include "rcnav/kernels/spectral.hpp"

namespace rcnav::cli {

namespace {

namespace fs = std::filesystem;

struct InfoArgs {
  std::string W;
};

void info(const InfoArgs& a) {
  Index n = 0, nonzeros = 0;
  double rho = 0.0;
  if (fs::path(a.W).extension() == ".mtx") {
    if (!fs::exists(a.W)) throw ArgumentError("--W", a.W, "no such file");
    Eigen::SparseMatrix<double> W;
    try {
      W = engine::load_matrix_market(a.W);
    } catch (const InvalidArgument& e) {
      throw ArgumentError("--W", a.W, e.what());
    } catch (const IoError& e) {
      throw ArgumentError("--W", a.W, e.what());
    }
    if (W.rows() != W.cols()) throw ArgumentError("--W", a.W, fmt::format("must be square, got {} x {}", W.rows(), W.cols()));
    if (W.rows() == 0) throw ArgumentError("--W", a.W, "is empty, 0 x 0");
    W.prune(0.0);
    for (Index k = 0; k < W.outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(W, k); it; ++it)
        if (!std::isfinite(it.value())) throw ArgumentError("--W", a.W, "holds NaN or Inf");
    n = W.rows();
    nonzeros = W.nonZeros();
    rho = kernels::spectral_radius(W);
  } else {
    const npy::Array arr = load_array("--W", a.W);
    const MatrixXd W = matrix_argument("--W", a.W, arr);
    if (W.rows() != W.cols()) throw ArgumentError("--W", a.W, "must be square, got shape " + shape_of(arr));
    if (W.rows() == 0) throw ArgumentError("--W", a.W, "is empty, shape " + shape_of(arr));
    n = W.rows();
    nonzeros = (W.array() != 0.0).count();
    rho = kernels::spectral_radius(W);
  }
  const double density = n == 0 ? 0.0 : static_cast<double>(nonzeros) / (static_cast<double>(n) * static_cast<double>(n));
  std::cout << fmt::format("n_r: {}\nnonzeros: {}\ndensity: {}\nspectral_radius: {}\n", n, nonzeros,
                           number_text(density), number_text(rho));
}

}  // namespace

Command add_info(CLI::App& root) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* app = root.add_subcommand("info", "print size, density and spectral radius of a reservoir matrix");
  app->footer("Output (stdout), one 'key: value' per line: n_r, nonzeros, density, spectral_radius.");
  app->add_option("--W", args->W, "reservoir matrix (n_r, n_r): .npy, or .mtx (Matrix Market)")->required();
  return {app, [args] { info(*args); }};
}

}  // namespace rcnav::cli
