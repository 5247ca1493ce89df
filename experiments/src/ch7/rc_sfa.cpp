#include "ch7/rc_sfa.hpp"

#include "ch7/sfa_claims.hpp"

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "rcnav/engine/cross_validation.hpp"
#include "rcnav/engine/esn.hpp"
#include "rcnav/engine/metrics.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/random.hpp"
#include "rcnav/kernels/resample.hpp"

namespace rcnav::experiments::ch7 {
namespace {

double median(VectorXd v) {
  if (v.size() == 0) return 0.0;
  std::sort(v.data(), v.data() + v.size());
  const Index n = v.size();
  return n % 2 == 1 ? v(n / 2) : 0.5 * (v(n / 2 - 1) + v(n / 2));
}

const std::uint64_t kShuffle = hash_name("ch7.rc_sfa/shuffled test activity");

// Mean error of guessing the same position at every step.
double constant_guess_error(const Eigen::Vector2d& guess, const MatrixXd& truth) {
  MatrixXd guesses(truth.rows(), 2);
  guesses.col(0).setConstant(guess(0));
  guesses.col(1).setConstant(guess(1));
  return engine::mean_euclidean_error(guesses, truth);
}

// The decoder without activity: the centre of its most visited training cell.
double prior_only_error(const engine::PlaceCellDecoder& dec, const MatrixXd& truth) {
  Index best = 0;
  dec.prior().maxCoeff(&best);
  return constant_guess_error(dec.cell_centre(best), truth);
}

// A copy of y with rows [begin, end) in a random order (Fisher-Yates): the activity keeps its
// values and statistics but no longer belongs to the time, and so the place, it was recorded at.
MatrixXd shuffle_rows(const MatrixXd& y, Index begin, Index end, std::uint64_t seed) {
  MatrixXd out = y;
  Rng rng(seed);
  for (Index i = end - 1; i > begin; --i) {
    const auto j = begin + static_cast<Index>(rng.below(static_cast<std::uint64_t>(i - begin + 1)));
    out.row(i).swap(out.row(j));
  }
  return out;
}

}  // namespace

std::vector<MatrixXd> rc_sfa_features(const RcSfaSettings& s, std::span<const MatrixXd> inputs, std::uint64_t seed) {
  engine::ReservoirSpec spec = s.reservoir;
  spec.seed = seed;
  std::vector<MatrixXd> u, ux;
  for (const auto& in : inputs) u.push_back(engine::downsample(spec, in));
  if (u.empty()) return ux;
  // Reservoir-rate inputs and states; SFA sees [u; x] (7.6), standardised inside fit_sfa.
  const Index ni = u.front().cols();
  const auto esn = engine::Esn::generate(spec, ni, 0);
  for (const auto& v : u) {
    if (v.cols() != ni) throw InvalidArgument("rc_sfa_features: every input sequence needs the same columns");
    ux.emplace_back(v.rows(), ni + spec.size);
    ux.back().leftCols(ni) = v;
  }
  engine::HarvestOptions h;
  h.inputs_downsampled = true;
  // The states are written straight into [u; x]: no second copy of them is held.
  engine::harvest_blocks(esn, u, {}, h, 4096, [&](Index seq, Index first, const Eigen::Ref<const MatrixXd>& block) {
    ux[static_cast<std::size_t>(seq)].block(first, ni, block.rows(), block.cols()) = block;
  });
  return ux;
}

MatrixXd rc_sfa_features(const RcSfaSettings& s, const MatrixXd& inputs, std::uint64_t seed) {
  const std::vector<MatrixXd> one{inputs};
  return std::move(rc_sfa_features(s, one, seed).front());
}

RcSfaOutcome run_rc_sfa(const RcSfaSettings& s, const MatrixXd& inputs, const MatrixXd& positions,
                        std::uint64_t seed, TestFold fold) {
  if (inputs.rows() != positions.rows() || positions.cols() != 2)
    throw InvalidArgument("run_rc_sfa: inputs and positions need the same rows and positions 2 columns");
  return run_rc_sfa_on(s, rc_sfa_features(s, inputs, seed), positions, seed, fold);
}

RcSfaOutcome run_rc_sfa_on(const RcSfaSettings& s, const MatrixXd& ux, const MatrixXd& positions,
                           std::uint64_t seed, TestFold fold, std::optional<RcSfaModels>* models) {
  engine::ReservoirSpec spec = s.reservoir;
  const Index T = positions.rows();
  const Index dt = spec.downsample;
  if (positions.cols() != 2 || ux.rows() != (T + dt - 1) / dt)
    throw InvalidArgument("run_rc_sfa: features need ceil(T / d_t) rows and positions 2 columns");

  const Index ns = ux.rows();
  const Index warm = spec.warmup;
  engine::Block block{static_cast<Index>(s.train_fraction * static_cast<double>(ns)), ns};
  if (fold.folds != 0) {
    const auto blocks = engine::holdout_tail_blocks(ns, s.train_fraction, fold.folds);
    if (fold.index < 0 || fold.index >= fold.folds)
      throw InvalidArgument("run_rc_sfa: fold " + std::to_string(fold.index) + " of " + std::to_string(fold.folds));
    block = blocks[static_cast<std::size_t>(fold.index)];
  }
  // Training samples: [warm, a_end) before the test block and [b_begin, ns) after it; the test
  // samples [a_end, block.end) (test rows inside the warm-up are not scored).
  const Index a_end = std::max(block.begin, warm), b_begin = std::max(block.end, warm);
  const Index test_begin = a_end;
  const Index n_fit = (a_end - warm) + (ns - b_begin);
  if (test_begin >= block.end || n_fit < 2)
    throw InvalidArgument("run_rc_sfa: test block [" + std::to_string(block.begin) + ", " +
                          std::to_string(block.end) + ") does not fit " + std::to_string(ns) +
                          " samples after downsampling with warm-up " + std::to_string(warm));
  // Rows [a0, a1) and [b0, b1) of M stacked (the training rows of a fold).
  auto training_rows = [](const MatrixXd& M, Index a0, Index a1, Index b0, Index b1) {
    MatrixXd out(a1 - a0 + b1 - b0, M.cols());
    out << M.middleRows(a0, a1 - a0), M.middleRows(b0, b1 - b0);
    return out;
  };

  using Clock = std::chrono::steady_clock;
  auto lap = [t = Clock::now()]() mutable {
    const auto now = Clock::now();
    const double sec = std::chrono::duration<double>(now - t).count();
    t = now;
    return sec;
  };
  double sfa_s = 0.0, ica_s = 0.0;
  kernels::SfaAccumulator acc(ux.cols());
  acc.add(ux.middleRows(warm, a_end - warm));
  acc.start_segment();
  acc.add(ux.middleRows(b_begin, ns - b_begin));
  const kernels::SfaModel sfa = acc.fit(s.sfa);
  const MatrixXd y_sfa = sfa.transform(ux);
  sfa_s = lap();
  kernels::FastIcaOptions ica_options = s.ica;
  ica_options.seed = derive_seed(seed, {7});
  // (FastICA depends on the values only, so the stacked copy gives what a view would.)
  const kernels::FastIcaModel ica = kernels::fit_fastica(training_rows(y_sfa, warm, a_end, b_begin, ns), ica_options);
  const MatrixXd y_ica = ica.transform(y_sfa);
  ica_s = lap();

  // Step 5 of Sec. 9.2: outputs brought back to the original rate (each row the nearest
  // reservoir-rate sample, engine::upsample); the decoder is built from the original-rate
  // rows of the training samples. Test rows decode to the same cell within each sample's
  // block of rows, so they are decoded once per reservoir-rate sample and spread the same way
  // (the same numbers, d_t times fewer decodes).
  auto row_of = [&](Index k) { return kernels::nearest_row_begin(k, static_cast<int>(dt), ns, T); };
  const Index first = row_of(warm), a_rows_end = row_of(a_end), b_rows_begin = row_of(b_begin);
  const Index test_first = row_of(test_begin), test_end = row_of(block.end);
  const MatrixXd ica_up = engine::upsample(spec, y_ica, T), sfa_up = engine::upsample(spec, y_sfa, T);
  auto decoder = [&](const MatrixXd& up) {
    if (b_rows_begin == T)  // the default split: a view, not a copy of ~150 MB
      return engine::PlaceCellDecoder(up.middleRows(first, a_rows_end - first),
                                      positions.middleRows(first, a_rows_end - first), s.grid);
    return engine::PlaceCellDecoder(training_rows(up, first, a_rows_end, b_rows_begin, T),
                                    training_rows(positions, first, a_rows_end, b_rows_begin, T), s.grid);
  };
  const engine::PlaceCellDecoder ica_dec = decoder(ica_up), sfa_dec = decoder(sfa_up);
  const Index test_rows = test_end - test_first;
  auto decode_held = [&](const engine::PlaceCellDecoder& dec, const MatrixXd& y) {
    const MatrixXd coarse = dec.decode(y.middleRows(test_begin, block.end - test_begin));
    MatrixXd held(test_rows, 2);
    for (Index t = 0; t < test_rows; ++t)
      held.row(t) = coarse.row(std::clamp<Index>(
          kernels::nearest_row(test_first + t, static_cast<int>(dt)) - test_begin, 0, coarse.rows() - 1));
    return held;
  };
  const MatrixXd truth = positions.middleRows(test_first, test_rows);

  RcSfaOutcome o;
  o.test_first_row = test_first;
  o.train_rows = (a_rows_end - first) + (T - b_rows_begin);
  o.decoded = decode_held(ica_dec, y_ica);
  o.ica_error = engine::mean_euclidean_error(o.decoded, truth);
  // Cells with no training visit have prior 0 and are never decoded: test rows there cannot be
  // decoded in place (docs/ch7.md: this share explains most of the spread between blocks).
  Index unvisited = 0;
  for (Index t = 0; t < test_rows; ++t)
    unvisited += ica_dec.visits()(ica_dec.cell_of(truth(t, 0), truth(t, 1))) == 0 ? 1 : 0;
  o.test_unvisited = test_rows > 0 ? static_cast<double>(unvisited) / static_cast<double>(test_rows) : 0.0;
  o.sfa_error = engine::mean_euclidean_error(decode_held(sfa_dec, y_sfa), truth);
  o.prior_only_error = prior_only_error(ica_dec, truth);
  const Index train_rows_a = a_rows_end - first, train_rows_b = T - b_rows_begin;
  const Eigen::Vector2d mean_position =
      ((positions.middleRows(first, train_rows_a).colwise().sum() + positions.middleRows(b_rows_begin, train_rows_b).colwise().sum()) /
       static_cast<double>(train_rows_a + train_rows_b)).transpose();
  o.mean_position_error = constant_guess_error(mean_position, truth);
  o.shuffled_error = engine::mean_euclidean_error(
      decode_held(ica_dec, shuffle_rows(y_ica, test_begin, block.end, derive_seed(seed, {kShuffle}))), truth);
  o.ica_selectivity_all = ica_dec.place_selectivity();
  o.ica_selectivity = median(o.ica_selectivity_all);
  o.sfa_selectivity = median(sfa_dec.place_selectivity());
  const auto sparsity = [&](const MatrixXd& up) {
    std::vector<Index> cells;
    const auto add_cells = [&](Index a, Index b) {
      for (Index t = a; t < b; ++t) cells.push_back(ica_dec.cell_of(positions(t, 0), positions(t, 1)));
    };
    add_cells(first, a_rows_end);
    add_cells(b_rows_begin, T);
    if (b_rows_begin == T) return median(spatial_sparsity(up.middleRows(first, a_rows_end - first), cells, ica_dec.cells()));
    return median(spatial_sparsity(training_rows(up, first, a_rows_end, b_rows_begin, T), cells, ica_dec.cells()));
  };
  o.ica_sparsity = sparsity(ica_up);
  o.sfa_sparsity = sparsity(sfa_up);
  o.sfa_test = sfa_up.middleRows(test_first, test_rows);
  o.ica_test = ica_up.middleRows(test_first, test_rows);
  o.ica_fields = ica_dec.place_fields();
  o.grid_x = ica_dec.cells_x();
  o.grid_y = ica_dec.cells_y();
  o.sfa_dropped = sfa.dropped_dimensions();
  o.ica_iterations = ica.iterations();
  o.ica_converged = ica.converged();
  o.seconds_sfa = sfa_s;
  o.seconds_ica = ica_s;
  o.seconds_decode = lap();
  if (models != nullptr) models->emplace(RcSfaModels{sfa, ica, ica_dec});
  return o;
}

}  // namespace rcnav::experiments::ch7
