// Test fixture of the Python tests (python/tests/test_model_io.py): trains two models with the
// C++ engine alone and saves them as model folders, with the engine's states and predictions
// as .npy files beside them, so that Python can check it loads what C++ wrote.
//
//   rcnav_python_fixture OUT
//     OUT/plain/     2 inputs, 2 outputs, bias, sparse W; OUT/plain_U.npy, _X.npy, _Y.npy
//     OUT/feedback/  no inputs, 1 output fed back (a sine generator); OUT/feedback_Y.npy: the
//                    free run of 150 steps from x = 0
//   rcnav_python_fixture load DIR U.npy OUT.npy
//     loads the model folder DIR (e.g. written by Python) and writes its predictions over U
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include "rcnav/engine/esn.hpp"
#include "rcnav/engine/model_io.hpp"
#include "rcnav/engine/readout.hpp"
#include "rcnav/kernels/npy.hpp"

namespace rcnav_test_python_save_models {

using rcnav::MatrixXd;
using namespace rcnav::engine;
namespace npy = rcnav::npy;

int run(const std::filesystem::path& out) {
  std::filesystem::create_directories(out);
  {
    ReservoirSpec spec;
    spec.size = 120;
    spec.reservoir_fraction = 0.05;
    spec.spectral_radius = 0.9;
    spec.leak = 0.7;
    spec.bias = true;
    spec.input_scaling = 0.5;
    spec.warmup = 50;
    spec.ridge = 1e-4;
    spec.seed = 11;
    const int T = 600;
    MatrixXd u(T, 2), y(T, 2);
    for (int t = 0; t < T; ++t) {
      u(t, 0) = std::sin(0.13 * t);
      u(t, 1) = std::cos(0.05 * t) * 0.5;
      y(t, 0) = std::sin(0.13 * (t + 2));
      y(t, 1) = u(t, 0) * u(t, 1);
    }
    Esn esn = Esn::generate(spec, 2, 2);
    train(esn, u, y);
    save_model(esn, out / "plain");
    npy::save_matrix(out / "plain_U.npy", u);
    npy::save_matrix(out / "plain_X.npy", harvest(esn, u));
    npy::save_matrix(out / "plain_Y.npy", predict(esn, u));
  }
  {
    ReservoirSpec spec;
    spec.size = 60;
    spec.spectral_radius = 0.8;
    spec.feedback = true;
    spec.feedback_scaling = 0.5;
    spec.warmup = 50;
    spec.ridge = 1e-6;
    spec.seed = 5;
    const int T = 800;
    MatrixXd y(T, 1);
    for (int t = 0; t < T; ++t) y(t, 0) = 0.8 * std::sin(0.2 * t);
    Esn esn = Esn::generate(spec, 0, 1);
    train(esn, MatrixXd(T, 0), y);
    save_model(esn, out / "feedback");
    RunOptions free;
    free.steps = 150;
    npy::save_matrix(out / "feedback_Y.npy", predict(esn, MatrixXd(150, 0), free));
  }
  return 0;
}

int load(const std::filesystem::path& dir, const std::filesystem::path& u, const std::filesystem::path& out) {
  const Esn esn = load_model(dir);
  npy::save_matrix(out, predict(esn, npy::load_matrix(u)));
  return 0;
}

}  // namespace rcnav_test_python_save_models

int main(int argc, char** argv) {
  const bool load = argc == 5 && std::string(argv[1]) == "load";
  if (argc != 2 && !load) {
    std::fprintf(stderr, "usage: rcnav_python_fixture OUT | rcnav_python_fixture load DIR U.npy OUT.npy\n");
    return 2;
  }
  try {
    if (load) return rcnav_test_python_save_models::load(argv[2], argv[3], argv[4]);
    return rcnav_test_python_save_models::run(argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rcnav_python_fixture: %s\n", e.what());
    return 1;
  }
}
