// Bayesian place-cell reconstruction (7.16)-(7.18). Independent truths: synthetic Gaussian
// place cells with known centres on a random walk, hand-counted visit histograms and cell
// means on a tiny grid, the Poisson log posterior written out for a two-cell case, and
// selectivity of fields whose extent is known.
// GCC 12 false positive inside its AVX-512 intrinsics (Eigen reductions, -march=native).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "rcnav/engine/metrics.hpp"
#include "rcnav/engine/place_cells.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#pragma GCC diagnostic pop

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_engine_place_cells {

using namespace rcnav;
using namespace rcnav::engine;

namespace {

// A bounded random walk in [0, 100] x [0, 80].
MatrixXd walk(Index T, std::uint64_t seed) {
  Rng rng(seed);
  MatrixXd p(T, 2);
  double x = 50, y = 40;
  for (Index t = 0; t < T; ++t) {
    x = std::clamp(x + 4.0 * rng.normal(), 0.0, 100.0);
    y = std::clamp(y + 4.0 * rng.normal(), 0.0, 80.0);
    p(t, 0) = x;
    p(t, 1) = y;
  }
  return p;
}

// Units with Gaussian fields (width 12) centred on a 6 x 5 lattice, plus noise.
MatrixXd place_cells(const MatrixXd& pos, double noise, std::uint64_t seed) {
  Rng rng(seed);
  MatrixXd Y(pos.rows(), 30);
  for (Index t = 0; t < pos.rows(); ++t)
    for (Index i = 0; i < 30; ++i) {
      const double cx = 100.0 * (static_cast<double>(i % 6) + 0.5) / 6.0;
      const double cy = 80.0 * (static_cast<double>(i / 6) + 0.5) / 5.0;
      const double d2 = std::pow(pos(t, 0) - cx, 2) + std::pow(pos(t, 1) - cy, 2);
      Y(t, i) = 2.0 * std::exp(-d2 / (2.0 * 144.0)) - 1.0 + noise * rng.normal();
    }
  return Y;
}

PlaceGridOptions arena(double cell) {
  PlaceGridOptions o;
  o.x_max = 100;
  o.y_max = 80;
  o.cell_size = cell;
  return o;
}

}  // namespace

TEST_CASE("The decoder recovers positions from synthetic place cells", "[place_cells]") {
  const MatrixXd train_pos = walk(20000, 1), test_pos = walk(2000, 2);
  const MatrixXd train = place_cells(train_pos, 0.05, 3), test = place_cells(test_pos, 0.05, 4);
  const PlaceCellDecoder decoder(train, train_pos, arena(10.0));
  REQUIRE(decoder.cells_x() == 10);
  REQUIRE(decoder.cells_y() == 8);
  const MatrixXd decoded = decoder.decode(test);
  const double error = mean_euclidean_error(test_pos, decoded);
  INFO("mean error " << error);
  CHECK(error < 10.0);  // below one cell size
  // Chance level for comparison: decoding with shuffled activations is far worse.
  MatrixXd shuffled = test;
  for (Index t = 0; t < test.rows(); ++t) shuffled.row(t) = test.row((t * 7919 + 13) % test.rows());
  CHECK(mean_euclidean_error(test_pos, decoder.decode(shuffled)) > 3.0 * error);
  // Gaussian place cells of width 12 in an 100 x 80 arena cover a small fraction of it.
  const VectorXd sel = decoder.place_selectivity();
  CHECK(sel.maxCoeff() < 0.25);
  CHECK(sel.minCoeff() > 0.0);
}

TEST_CASE("The Gaussian likelihood decodes noisy signed activations", "[place_cells]") {
  const MatrixXd train_pos = walk(20000, 5), test_pos = walk(2000, 6);
  // Heavier noise and an offset: activations are signed and continuous, as ICA outputs are.
  const MatrixXd train = place_cells(train_pos, 0.3, 7).array() - 3.0, test = place_cells(test_pos, 0.3, 8).array() - 3.0;
  PlaceGridOptions o = arena(10.0);
  o.likelihood = PlaceGridOptions::Likelihood::Gaussian;
  const PlaceCellDecoder gaussian(train, train_pos, o);
  const double error = mean_euclidean_error(test_pos, gaussian.decode(test));
  INFO("mean error " << error);
  CHECK(error < 10.0);
  // The place fields and prior do not depend on the likelihood.
  const PlaceCellDecoder poisson(train, train_pos, arena(10.0));
  CHECK((gaussian.place_fields() - poisson.place_fields()).cwiseAbs().maxCoeff() == 0.0);
  CHECK(gaussian.prior() == poisson.prior());
}

TEST_CASE("Gaussian decoding on a hand-computed two-cell case", "[place_cells]") {
  // Two cells along x; one unit with mean -1 in cell 0 and +1 in cell 1, within-cell spread
  // +-0.5 (variance 0.25). Equal priors: y decodes to the cell whose mean is nearer.
  MatrixXd act(4, 1), pos(4, 2);
  act << -1.5, -0.5, 0.5, 1.5;
  pos << 1, 1, 2, 1, 11, 1, 12, 1;
  PlaceGridOptions o;
  o.x_max = 20, o.y_max = 10, o.cells_x = 2, o.cells_y = 1;
  o.likelihood = PlaceGridOptions::Likelihood::Gaussian;
  const PlaceCellDecoder d(act, pos, o);
  MatrixXd y(3, 1);
  y << -0.2, 0.1, 3.0;
  const auto cells = d.decode_cells(y);
  CHECK(cells == std::vector<Index>{0, 1, 1});
}

TEST_CASE("Prior, place fields and decoding on a hand-counted two-cell grid", "[place_cells]") {
  // Grid 2 x 1 over [0, 2] x [0, 1]: cell 0 = x < 1, cell 1 = x >= 1.
  PlaceGridOptions o;
  o.x_max = 2;
  o.y_max = 1;
  o.cells_x = 2;
  o.cells_y = 1;
  MatrixXd pos(4, 2), act(4, 2);
  pos << 0.2, 0.5, 0.7, 0.5, 1.5, 0.5, 2.0, 1.0;  // 2 visits each (x = 2 is the last cell)
  act << 1, 0, 3, 0, 0, 4, 0, 2;                 // unit minima 0: shift 0
  const PlaceCellDecoder d(act, pos, o);
  CHECK(d.visits()(0) == 2);
  CHECK(d.visits()(1) == 2);
  CHECK(d.prior()(0) == Approx(0.5));
  CHECK(d.place_fields()(0, 0) == Approx(2.0));  // mean of 1 and 3
  CHECK(d.place_fields()(1, 1) == Approx(3.0));  // mean of 4 and 2
  CHECK(d.place_fields()(1, 0) == Approx(2.0 * 1e-6));  // floored at rate_floor x peak
  CHECK(d.cell_centre(1).x() == Approx(1.5));
  // log P(cell | y) = log prior + sum_i (y_i log f_i - f_i), written out for y = (1, 1):
  // the terms differ by exactly 1 in favour of cell 0 (the f-sums are 2 vs 3).
  MatrixXd y(2, 2);
  y << 1, 1, 3, 0;
  const std::vector<Index> cells = d.decode_cells(y);
  const double s0 = std::log(0.5) + std::log(2.0) + std::log(3e-6) - 2.0 - 3e-6;
  const double s1 = std::log(0.5) + std::log(2e-6) + std::log(3.0) - 2e-6 - 3.0;
  REQUIRE(s0 - s1 == Approx(1.0));
  CHECK(cells[0] == 0);
  CHECK(cells[1] == 0);
  CHECK(d.decode(y).row(1).x() == Approx(0.5));
  // Selectivity: each unit is high in one of the two visited cells.
  CHECK(d.place_selectivity()(0) == Approx(0.5));
}

TEST_CASE("Unvisited cells are never decoded", "[place_cells]") {
  PlaceGridOptions o;
  o.x_max = 3;
  o.y_max = 1;
  o.cells_x = 3;
  o.cells_y = 1;
  MatrixXd pos(2, 2), act(2, 1);
  pos << 0.5, 0.5, 2.5, 0.5;
  act << 0, 1;
  const PlaceCellDecoder d(act, pos, o);
  CHECK(d.visits()(1) == 0);
  MatrixXd y(3, 1);
  y << 0, 0.5, 10;
  for (Index c : d.decode_cells(y)) CHECK(c != 1);
}

TEST_CASE("Place-cell decoder rejects bad input", "[place_cells][errors]") {
  const MatrixXd pos = walk(50, 5), act = place_cells(pos, 0.0, 6);
  PlaceGridOptions o = arena(10.0);
  CHECK_NOTHROW(o.validate());
  PlaceGridOptions bad = o;
  bad.x_max = -1;
  CHECK_THROWS_AS(bad.validate(), InvalidArgument);
  bad = o;
  bad.cell_size = 0;
  bad.cells_x = 0;
  CHECK_THROWS_AS(bad.validate(), InvalidArgument);
  bad = o;
  bad.rate_floor = 0;
  CHECK_THROWS_AS(bad.validate(), InvalidArgument);
  CHECK_THROWS_AS(PlaceCellDecoder(act, pos.leftCols(1), o), InvalidArgument);
  CHECK_THROWS_AS(PlaceCellDecoder(act.topRows(10), pos, o), InvalidArgument);
  MatrixXd outside = pos;
  outside(7, 0) = 101;
  CHECK_THROWS_WITH(PlaceCellDecoder(act, outside, o), Catch::Contains("row 7"));
  MatrixXd nan = act;
  nan(2, 3) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(PlaceCellDecoder(nan, pos, o), InvalidArgument);
  const PlaceCellDecoder d(act, pos, o);
  CHECK_THROWS_AS(d.decode(MatrixXd::Zero(3, 2)), InvalidArgument);
  CHECK_THROWS_AS(mean_euclidean_error(pos, pos.topRows(3)), InvalidArgument);
  CHECK(mean_euclidean_error(pos, pos) == 0.0);
}

}  // namespace rcnav_test_engine_place_cells
