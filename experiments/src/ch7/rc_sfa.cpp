#include "ch7/rc_sfa.hpp"

#include <algorithm>
#include <vector>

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

}  // namespace

RcSfaOutcome run_rc_sfa(const RcSfaSettings& s, const MatrixXd& inputs, const MatrixXd& positions,
                        std::uint64_t seed) {
  if (inputs.rows() != positions.rows() || positions.cols() != 2)
    throw InvalidArgument("run_rc_sfa: inputs and positions need the same rows and positions 2 columns");
  engine::ReservoirSpec spec = s.reservoir;
  spec.seed = seed;
  const Index T = inputs.rows();
  const Index dt = spec.downsample;

  // Reservoir-rate inputs and states; SFA sees [u; x] (7.6), standardised inside fit_sfa.
  const MatrixXd u = engine::downsample(spec, inputs);
  const auto esn = engine::Esn::generate(spec, u.cols(), 0);
  engine::HarvestOptions h;
  h.inputs_downsampled = true;
  const MatrixXd x = engine::harvest(esn, u, MatrixXd(), h);
  MatrixXd ux(u.rows(), u.cols() + x.cols());
  ux << u, x;

  const Index ns = ux.rows();
  const Index warm = spec.warmup;
  const auto n_train = static_cast<Index>(s.train_fraction * static_cast<double>(ns));
  if (n_train - warm < 2 || n_train >= ns)
    throw InvalidArgument("run_rc_sfa: too few samples for the split (" + std::to_string(ns) +
                          " after downsampling, warm-up " + std::to_string(warm) + ")");

  const kernels::SfaModel sfa = kernels::fit_sfa(ux.middleRows(warm, n_train - warm), s.sfa);
  const MatrixXd y_sfa = sfa.transform(ux);
  kernels::FastIcaOptions ica_options = s.ica;
  ica_options.seed = derive_seed(seed, {7});
  const kernels::FastIcaModel ica = kernels::fit_fastica(y_sfa.middleRows(warm, n_train - warm), ica_options);
  const MatrixXd y_ica = ica.transform(y_sfa);

  // Step 5 of Sec. 9.2: outputs brought back to the original rate (each row the nearest
  // reservoir-rate sample, engine::upsample); the decoder is built from the original-rate
  // rows of the training samples. Test rows decode to the same cell within each sample's
  // block of rows, so they are decoded once per reservoir-rate sample and spread the same way
  // (the same numbers, d_t times fewer decodes).
  const Index first = kernels::nearest_row_begin(warm, static_cast<int>(dt), ns, T);
  const Index split = kernels::nearest_row_begin(n_train, static_cast<int>(dt), ns, T);
  const MatrixXd ica_up = engine::upsample(spec, y_ica, T), sfa_up = engine::upsample(spec, y_sfa, T);
  const engine::PlaceCellDecoder ica_dec(ica_up.middleRows(first, split - first),
                                         positions.middleRows(first, split - first), s.grid);
  const engine::PlaceCellDecoder sfa_dec(sfa_up.middleRows(first, split - first),
                                         positions.middleRows(first, split - first), s.grid);
  const Index test_rows = T - split;
  auto decode_held = [&](const engine::PlaceCellDecoder& dec, const MatrixXd& y) {
    const MatrixXd coarse = dec.decode(y.middleRows(n_train, ns - n_train));
    MatrixXd held(test_rows, 2);
    for (Index t = 0; t < test_rows; ++t)
      held.row(t) =
          coarse.row(std::min(kernels::nearest_row(split + t, static_cast<int>(dt)) - n_train, coarse.rows() - 1));
    return held;
  };
  const MatrixXd truth = positions.bottomRows(test_rows);

  RcSfaOutcome o;
  o.train_rows = split - first;
  o.decoded = decode_held(ica_dec, y_ica);
  o.ica_error = engine::mean_euclidean_error(o.decoded, truth);
  o.sfa_error = engine::mean_euclidean_error(decode_held(sfa_dec, y_sfa), truth);
  o.ica_selectivity_all = ica_dec.place_selectivity();
  o.ica_selectivity = median(o.ica_selectivity_all);
  o.sfa_selectivity = median(sfa_dec.place_selectivity());
  o.sfa_test = sfa_up.bottomRows(test_rows);
  o.ica_test = ica_up.bottomRows(test_rows);
  o.ica_fields = ica_dec.place_fields();
  o.grid_x = ica_dec.cells_x();
  o.grid_y = ica_dec.cells_y();
  o.sfa_dropped = sfa.dropped_dimensions();
  o.ica_iterations = ica.iterations();
  o.ica_converged = ica.converged();
  return o;
}

}  // namespace rcnav::experiments::ch7
