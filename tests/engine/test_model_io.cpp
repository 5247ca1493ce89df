// Model folders: round trips give identical predictions; Matrix Market reading and writing;
// errors name the file.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "rcnav/engine/model_io.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/npy.hpp"
#include "rcnav/kernels/random.hpp"
#include "random_data.hpp"
#include "temp_paths.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_engine_model_io {

using namespace rcnav;
using namespace rcnav::engine;
using rcnav::test::random_matrix;
namespace fs = std::filesystem;

namespace {

fs::path fresh_folder(const std::string& name) { return rcnav::test::unique_temp_path("model_io_" + name); }

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

// Trains, saves, loads and checks that the loaded model predicts exactly the same.
void check_round_trip(const ReservoirSpec& spec, Index n_i, Index n_o, const std::string& name) {
  Esn esn = Esn::generate(spec, n_i, n_o);
  const MatrixXd U = random_matrix(200, n_i, 1), Y = random_matrix(200, n_o, 2);
  train(esn, U, Y);
  const fs::path folder = fresh_folder(name);
  save_model(esn, folder);
  const Esn back = load_model(folder);
  CHECK(back.spec() == esn.spec());
  CHECK(back.op().W.to_dense() == esn.op().W.to_dense());
  CHECK(back.readout().weights == esn.readout().weights);
  const MatrixXd V = random_matrix(80, n_i, 3);
  CHECK(predict(back, V) == predict(esn, V));
  fs::remove_all(folder);
}

}  // namespace

TEST_CASE("dense model with feedback, bias, pools and WTA round-trips exactly", "[model_io]") {
  ReservoirSpec s;
  s.size = 30;
  s.bias = true;
  s.feedback = true;
  s.readout_output = true;
  s.pools = {{0.5, 0, 0.2}, {0.5, 0, 1.0}};
  s.output_function = OutputFunction::ThresholdedWta;
  s.threshold = 0.1;
  s.warmup = 10;
  check_round_trip(s, 3, 2, "dense");
  const fs::path folder = fresh_folder("files");
  Esn esn = Esn::generate(s, 3, 2);
  save_model(esn, folder);  // untrained
  CHECK(fs::exists(folder / "W.npy"));
  CHECK(fs::exists(folder / "Wfb.npy"));
  CHECK(fs::exists(folder / "bias.npy"));
  CHECK(fs::exists(folder / "spec.toml"));
  CHECK_FALSE(fs::exists(folder / "Wout.npy"));
  CHECK_FALSE(load_model(folder).trained());
  // numpy-readable shapes: Win is n_r x n_i, leak has one rate per unit.
  CHECK(npy::load(folder / "Win.npy").shape == std::vector<std::size_t>{30, 3});
  CHECK(npy::load(folder / "leak.npy").shape == std::vector<std::size_t>{30});
  fs::remove_all(folder);
}

TEST_CASE("sparse model is saved as W.mtx and round-trips exactly", "[model_io]") {
  ReservoirSpec s;
  s.size = 300;
  s.reservoir_fraction = 0.01;
  s.warmup = 10;
  const Esn esn = Esn::generate(s, 2, 1);
  REQUIRE(esn.op().W.is_sparse());  // 1 % is far below the dense/CSR crossover
  check_round_trip(s, 2, 1, "sparse");
  const fs::path folder = fresh_folder("sparse_files");
  save_model(esn, folder);
  CHECK(fs::exists(folder / "W.mtx"));
  CHECK_FALSE(fs::exists(folder / "W.npy"));
  fs::remove_all(folder);
}

TEST_CASE("float model round-trips exactly", "[model_io]") {
  ReservoirSpec s;
  s.size = 25;
  s.precision = Precision::Float;
  s.warmup = 10;
  check_round_trip(s, 2, 2, "float");
}

TEST_CASE("Matrix Market: write/read, symmetric, pattern and array forms", "[model_io]") {
  const fs::path dir = fresh_folder("mtx");
  fs::create_directories(dir);
  Eigen::SparseMatrix<double> m(3, 4);
  m.insert(0, 1) = 0.1 + 0.2;
  m.insert(2, 3) = -1e-300;
  m.insert(1, 0) = 12345.678901234567;
  save_matrix_market(dir / "a.mtx", m);
  const Eigen::SparseMatrix<double> back = load_matrix_market(dir / "a.mtx");
  CHECK(MatrixXd(back) == MatrixXd(m));

  write_text(dir / "sym.mtx",
             "%%MatrixMarket matrix coordinate real symmetric\n% comment\n3 3 2\n2 1 5.0\n3 3 1\n");
  MatrixXd sym = MatrixXd(load_matrix_market(dir / "sym.mtx"));
  CHECK(sym(1, 0) == 5.0);
  CHECK(sym(0, 1) == 5.0);
  CHECK(sym(2, 2) == 1.0);
  write_text(dir / "pat.mtx", "%%MatrixMarket matrix coordinate pattern general\n2 2 1\n1 2\n");
  CHECK(MatrixXd(load_matrix_market(dir / "pat.mtx"))(0, 1) == 1.0);
  write_text(dir / "arr.mtx", "%%MatrixMarket matrix array real general\n2 2\n1\n2\n3\n4\n");
  const MatrixXd arr = MatrixXd(load_matrix_market(dir / "arr.mtx"));
  CHECK(arr(1, 0) == 2.0);  // column-major
  CHECK(arr(0, 1) == 3.0);

  write_text(dir / "bad.mtx", "%%MatrixMarket matrix coordinate real general\n2 2 2\n1 1 1\n3 1 2\n");
  try {
    load_matrix_market(dir / "bad.mtx");
    FAIL("expected an error");
  } catch (const InvalidArgument& e) {
    CHECK(std::string(e.what()).find("bad.mtx") != std::string::npos);
  }
  write_text(dir / "complex.mtx", "%%MatrixMarket matrix coordinate complex general\n1 1 1\n1 1 1 0\n");
  CHECK_THROWS_AS(load_matrix_market(dir / "complex.mtx"), InvalidArgument);
  CHECK_THROWS_AS(load_matrix_market(dir / "missing.mtx"), IoError);
  CHECK_THROWS_AS(load_weight_matrix(dir / "a.txt"), InvalidArgument);
  fs::remove_all(dir);
}

TEST_CASE("external weights from .npy and .mtx files build a model", "[model_io]") {
  const fs::path dir = fresh_folder("external");
  fs::create_directories(dir);
  Eigen::SparseMatrix<double> W(4, 4);
  W.insert(0, 1) = 0.5;
  W.insert(1, 2) = -0.5;
  W.insert(3, 0) = 0.25;
  save_matrix_market(dir / "W.mtx", W);
  npy::save_matrix(dir / "Win.npy", random_matrix(4, 2, 1));
  ExternalWeights w;
  w.W = load_weight_matrix(dir / "W.mtx");
  w.Win = load_weight_matrix(dir / "Win.npy");
  const Esn esn = Esn::from_weights(ReservoirSpec{}, w, 1);
  CHECK(esn.op().W.to_dense() == MatrixXd(W));
  CHECK(esn.op().Win.to_dense() == random_matrix(4, 2, 1));
  fs::remove_all(dir);
}

TEST_CASE("damaged model folders give errors naming the file", "[model_io]") {
  ReservoirSpec s;
  s.size = 10;
  s.warmup = 5;
  Esn esn = Esn::generate(s, 2, 1);
  train(esn, random_matrix(50, 2, 1), random_matrix(50, 1, 2));
  const fs::path folder = fresh_folder("damaged");
  save_model(esn, folder);
  npy::save_matrix(folder / "Wout.npy", MatrixXd::Zero(1, 3));
  try {
    load_model(folder);
    FAIL("expected an error");
  } catch (const InvalidArgument& e) {
    CHECK(std::string(e.what()).find("Wout.npy") != std::string::npos);
  }
  fs::remove(folder / "model.json");
  CHECK_THROWS_AS(load_model(folder), IoError);
  fs::remove_all(folder);
}

}  // namespace rcnav_test_engine_model_io
