// rcnav dataset: the files equal the engine's series (datasets.hpp, checked against closed
// forms in tests/engine/test_datasets.cpp), and bad options are one-line errors naming the flag.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <string>
#include <utility>

#include "cli_support.hpp"
#include "rcnav/engine/datasets.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_cli_dataset {

using namespace cli_test;
using rcnav::MatrixXd;

TEST_CASE("rcnav dataset writes the engine's series as (samples, 1) arrays", "[cli][dataset]") {
  TempDir dir;
  Result r = run_rcnav(dir, "dataset mackey-glass --samples 300 --tau 30 --out " + (dir / "mg.npy"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  rcnav::engine::MackeyGlassOptions o;
  o.tau = 30;
  const MatrixXd mg = load(dir / "mg.npy");
  REQUIRE(mg.cols() == 1);
  CHECK(mg.col(0) == rcnav::engine::mackey_glass(300, o));

  r = run_rcnav(dir, "dataset narma --samples 500 --seed 7 --out " + (dir / "u.npy") + " --out-target " + (dir / "y.npy"));
  INFO(r.err);
  REQUIRE(r.code == 0);
  rcnav::engine::NarmaOptions n;
  n.seed = 7;
  const auto s = rcnav::engine::narma(500, n);
  CHECK(load(dir / "u.npy").col(0) == s.u);
  CHECK(load(dir / "y.npy").col(0) == s.y);

  r = run_rcnav(dir, "dataset memory-capacity --samples 200 --seed 3 --out " + (dir / "mc.npy"));
  REQUIRE(r.code == 0);
  CHECK(load(dir / "mc.npy").col(0) == rcnav::engine::memory_capacity_input(200, 3));
}

TEST_CASE("rcnav dataset refuses bad options with one line naming the flag", "[cli][dataset]") {
  TempDir dir;
  const std::string out = " --out " + (dir / "x.npy");
  for (const auto& [args, fragment] :
       {std::pair<std::string, std::string>{"dataset mackey-glass --samples 10 --dt 0.3" + out, "--dt: 0.3"},
        {"dataset mackey-glass --samples 0" + out, "--samples 0"},
        {"dataset narma --samples 10" + out, "--out-target"},
        {"dataset narma --samples 10 --order 0 --out-target " + (dir / "y.npy") + out, "--order: 0"},
        {"dataset lorenz --samples 10" + out, "lorenz"}}) {
    const Result r = run_rcnav(dir, args);
    INFO(args << "\n" << r.err);
    CHECK(r.code == 2);
    CHECK(r.err.find(fragment) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(dir / "x.npy"));
  }
}

}  // namespace rcnav_test_cli_dataset
