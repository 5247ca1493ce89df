// Readout training: known linear answers, streaming equals one block, unpenalised bias,
// training errors from the Gram sums, prediction paths.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "rcnav/engine/esn.hpp"
#include "rcnav/engine/metrics.hpp"
#include "rcnav/engine/model_io.hpp"
#include "rcnav/engine/readout.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "random_data.hpp"
#include "temp_paths.hpp"
#include "rcnav/kernels/npy.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_engine_readout {

using namespace rcnav;
using namespace rcnav::engine;
using rcnav::test::random_matrix;

namespace {

ReservoirSpec small_spec() {
  ReservoirSpec s;
  s.size = 25;
  s.spectral_radius = 0.8;
  s.input_scaling = 0.5;
  s.input_fraction = 0.5;
  s.warmup = 20;
  s.ridge = 0.0;
  return s;
}

}  // namespace

TEST_CASE("least squares recovers a target that is a linear function of z", "[readout]") {
  const Esn esn = Esn::generate(small_spec(), 2, 2);
  const MatrixXd U = random_matrix(400, 2, 1);
  HarvestOptions h;
  h.extended = true;
  const MatrixXd Z = harvest(esn, U, MatrixXd(), h);  // [x | u | 1]
  REQUIRE(Z.cols() == 25 + 2 + 1);
  const MatrixXd Wtrue = random_matrix(2, Z.cols(), 7);
  const MatrixXd targets = Z * Wtrue.transpose();
  TrainReport report;
  const Readout r = train_readout(esn, std::span<const MatrixXd>(&U, 1),
                                  std::span<const MatrixXd>(&targets, 1), {}, &report);
  CHECK(r.weights.isApprox(Wtrue, 1e-6));
  CHECK(report.samples == 400 - 20);
  CHECK(report.train_nmse.maxCoeff() < 1e-10);
}

TEST_CASE("streaming in small blocks gives the same readout as one block", "[readout]") {
  ReservoirSpec s = small_spec();
  s.ridge = 1e-3;
  const Esn esn = Esn::generate(s, 2, 1);
  const std::vector<MatrixXd> U{random_matrix(300, 2, 2), random_matrix(150, 2, 3)};
  const std::vector<MatrixXd> Y{random_matrix(300, 1, 4), random_matrix(150, 1, 5)};
  TrainOptions one, many;
  one.block_rows = 100000;
  many.block_rows = 13;
  const Readout a = train_readout(esn, U, Y, one), b = train_readout(esn, U, Y, many);
  CHECK(a.weights.isApprox(b.weights, 1e-10));
}

TEST_CASE("the readout bias is not penalised by ridge", "[readout]") {
  ReservoirSpec s = small_spec();
  s.ridge = 1e6;  // crushes every penalised weight
  const Esn esn = Esn::generate(s, 1, 1);
  const MatrixXd U = random_matrix(200, 1, 3);
  const MatrixXd Y = MatrixXd::Constant(200, 1, 3.5);
  const Readout r = train_readout(esn, std::span<const MatrixXd>(&U, 1), std::span<const MatrixXd>(&Y, 1));
  const Index bias = r.layout.bias_offset();
  CHECK(r.weights(0, bias) == Approx(3.5).epsilon(1e-3));
  CHECK(r.weights.leftCols(bias).cwiseAbs().maxCoeff() < 1e-3);
}

TEST_CASE("training NMSE from the Gram sums equals the NMSE of the predictions", "[readout]") {
  ReservoirSpec s = small_spec();
  s.ridge = 1e-2;
  Esn esn = Esn::generate(s, 2, 2);
  const MatrixXd U = random_matrix(500, 2, 8);
  MatrixXd Y(500, 2);
  Y.col(0) = U.col(0);
  for (Index t = 0; t < 500; ++t) Y(t, 1) = t >= 3 ? U(t - 3, 1) * U(t - 1, 0) : 0.0;
  const TrainReport report = train(esn, U, Y);
  const MatrixXd P = predict(esn, U);
  const VectorXd direct = nmse(P.bottomRows(480), Y.bottomRows(480));
  CHECK(report.train_nmse(0) == Approx(direct(0)).epsilon(1e-6));
  CHECK(report.train_nmse(1) == Approx(direct(1)).epsilon(1e-6));
  CHECK(report.train_nmse(0) < 0.01);  // the input itself is in z
}

TEST_CASE("predict_rows of harvested z equals the step-by-step free run without feedback", "[readout]") {
  ReservoirSpec s = small_spec();
  s.output_function = OutputFunction::Wta;
  Esn esn = Esn::generate(s, 2, 3);
  const MatrixXd U = random_matrix(120, 2, 9);
  train(esn, U, random_matrix(120, 3, 10));
  HarvestOptions h;
  h.extended = true;
  const MatrixXd by_rows = esn.readout().predict_rows(harvest(esn, U, MatrixXd(), h));
  const MatrixXd stepped = predict(esn, U);
  CHECK(by_rows == stepped);
  CHECK((by_rows.array().abs() == 1.0).all());
  CHECK(((by_rows.array() == 1.0).rowwise().count() == 1).all());
}

TEST_CASE("readout layouts switch parts of z", "[readout]") {
  ReadoutLayout l{{true, false, true, true}, 10, 3, 2};
  CHECK(l.features() == 13);
  CHECK(l.output_offset() == 10);
  CHECK(l.bias_offset() == 12);
  CHECK(l.column_name(0) == "state 0");
  CHECK(l.column_name(9) == "state 9");
  CHECK(l.column_name(10) == "output feedback 0");
  CHECK(l.column_name(11) == "output feedback 1");
  CHECK(l.column_name(12) == "bias");
  ReadoutLayout with_u{{true, true, false, true}, 4, 2, 1};
  CHECK(with_u.column_name(5) == "input 1");
  CHECK(with_u.column_name(6) == "bias");
  ReadoutLayout only_x{{true, false, false, false}, 10, 3, 2};
  CHECK(only_x.features() == 10);
  ReservoirSpec s = small_spec();
  s.readout_input = false;
  s.readout_bias = false;
  Esn esn = Esn::generate(s, 2, 1);
  const MatrixXd U = random_matrix(100, 2, 1);
  train(esn, U, random_matrix(100, 1, 2));
  CHECK(esn.readout().weights.cols() == 25);
}

TEST_CASE("training errors: shapes, no rows after warm-up", "[readout]") {
  Esn esn = Esn::generate(small_spec(), 2, 1);
  const MatrixXd U = random_matrix(10, 2, 1);  // 10 rows < warm-up 20
  CHECK_THROWS_AS(train(esn, U, random_matrix(10, 1, 2)), InvalidArgument);
  CHECK_THROWS_AS(train(esn, random_matrix(50, 2, 1), random_matrix(49, 1, 2)), InvalidArgument);
  CHECK_FALSE(esn.trained());
  CHECK_THROWS_AS(esn.readout(), InvalidArgument);
}

TEST_CASE("least squares on a rank-deficient z names the column, and any ridge lambda > 0 solves it",
          "[readout][singular]") {
  ReservoirSpec s = small_spec();  // ridge 0: least squares
  Esn esn = Esn::generate(s, 2, 1);
  MatrixXd U = random_matrix(200, 2, 11);
  U.col(1).setOnes();  // input 1 is constant: the bias column depends on it
  const MatrixXd Y = random_matrix(200, 1, 12);
  try {
    train(esn, U, Y);
    FAIL("no exception");
  } catch (const NumericalError& e) {
    CHECK(std::string(e.what()).find("column 27, bias, depends on the ones before it") !=
          std::string::npos);
  }
  s.ridge = 1e-10;  // below the old solver's reach, well-posed: the bias is the unpenalised column
  esn = Esn::generate(s, 2, 1);
  const TrainReport report = train(esn, U, Y);
  CHECK(esn.readout().weights.allFinite());
  CHECK(report.condition > 1.0);
  CHECK(std::isfinite(report.condition));
}

TEST_CASE("model folders store Wout as (features, outputs), like rcnav train, and format 1 still loads",
          "[readout][model_io]") {
  ReservoirSpec s = small_spec();
  s.ridge = 1e-4;
  Esn esn = Esn::generate(s, 2, 3);
  const MatrixXd U = random_matrix(120, 2, 21);
  train(esn, U, random_matrix(120, 3, 22));
  const MatrixXd expected = predict(esn, U);
  const std::filesystem::path folder = rcnav::test::unique_temp_path("readout_orientation");
  save_model(esn, folder);
  // On disk: n_z x n_o = the transpose of Readout::weights (the thesis's n_o x n_z Wout).
  const MatrixXd on_disk = npy::load_matrix(folder / "Wout.npy");
  REQUIRE(on_disk.rows() == 25 + 2 + 1);
  REQUIRE(on_disk.cols() == 3);
  CHECK(on_disk == esn.readout().weights.transpose());
  CHECK(predict(load_model(folder), U) == expected);

  // The same model written by format 1: (outputs, features), format_version 1.
  npy::save_matrix(folder / "Wout.npy", esn.readout().weights);
  std::stringstream text;
  text << std::ifstream(folder / "model.json").rdbuf();
  std::string json = text.str();
  const auto at = json.find("\"format_version\": 2");
  REQUIRE(at != std::string::npos);
  json.replace(at, std::string("\"format_version\": 2").size(), "\"format_version\": 1");
  std::ofstream(folder / "model.json") << json;
  CHECK(predict(load_model(folder), U) == expected);
  std::filesystem::remove_all(folder);
}

}  // namespace rcnav_test_engine_readout
