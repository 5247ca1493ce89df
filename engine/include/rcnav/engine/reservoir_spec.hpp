#pragma once
// ReservoirSpec: every hyper-parameter of an echo state network (thesis ch. 2, Table 2.2),
// as a plain struct with defaults, a validate() check, string-keyed field access (for grid
// searches and command lines) and TOML conversion. JSON conversion (to_json, spec_from_json)
// is declared in rcnav/engine/spec_json.hpp, which needs nlohmann-json; this header does not.
//
// Field names are the keys of the TOML and JSON files, e.g.
//
//   size = 400              spectral_radius = 0.9     input_scaling = 0.2
//   leak = 0.6              downsample = 15           output_function = "thresholded_wta"
//   [[pools]]               # instead of `leak`: neural pools with their own leak rates
//   fraction = 0.3333
//   rate = 0.05
//
// Unknown keys, wrong types and out-of-range values throw rcnav::InvalidArgument with a
// one-line message naming the field and the value ("spectral_radius: -1 must be >= 0").
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "rcnav/kernels/reservoir_step.hpp"
#include "rcnav/kernels/types.hpp"

namespace rcnav::engine {

using kernels::LeakForm;

// Distribution of the non-trained weights before scaling (Section 2.3).
enum class WeightDistribution {
  Gaussian,  // N(0, 1)  (engine default; the thesis does not say which one each table used)
  Binary,    // uniform on {-1, +1}
};

// How inputs (and teachers) are brought to the reservoir rate 1/d_t (Section 2.4).
enum class DownsampleMode {
  Resample,  // Matlab resample(x, 1, d_t): anti-aliasing FIR then rate reduction (default)
  Decimate,  // keep every d_t-th row, starting with the first (chapter 6 maps)
};

// Arithmetic of the reservoir update. Readouts are always trained in double.
enum class Precision { Double, Float };

// Readout post-processing g of (2.2).
enum class OutputFunction {
  Identity,        // regression
  Wta,             // winner-take-all (2.21)
  ThresholdedWta,  // winner-take-all above a threshold theta (2.22)
};

// One neural pool: a contiguous block of reservoir units sharing a leak rate (chapter 4).
// Give either `count` (units) or `fraction` (share of n_r); count > 0 takes precedence.
struct LeakPool {
  double fraction = 0.0;
  Index count = 0;
  double rate = 1.0;  // leak rate alpha in (0, 1]
  bool operator==(const LeakPool&) const = default;
};

struct ReservoirSpec {
  // --- reservoir Wrr ---
  Index size = 400;                  // n_r (Table 2.2: the larger, the better)
  double reservoir_fraction = 1.0;   // c_r^r, fraction of nonzero weights (Table 2.2 default 1)
  double spectral_radius = 0.99;     // rho(Wrr) after rescaling (Table 2.2)
  WeightDistribution distribution = WeightDistribution::Gaussian;

  // --- input Wir ---
  double input_fraction = 0.3;       // c_i^r, Table 2.2 range [0.05, 0.5] (Table 4.2 value)
  double input_scaling = 0.2;        // v_i^r, "optimize" (Table 4.2 value)

  // --- bias Wbr (most thesis tables: "No bias") ---
  bool bias = false;
  double bias_fraction = 0.3;        // c_b^r, range [0.05, 0.5]
  double bias_scaling = 0.2;         // v_b^r

  // --- output feedback Wor (teacher-forced while harvesting for training) ---
  bool feedback = false;
  double feedback_fraction = 0.4;    // c_o^r, range [0.05, 0.5] (Table 4.4 S4 value)
  double feedback_scaling = 0.4;     // v_o^r (Table 4.4 S4 value)

  // --- leaky integration (2.9)/(2.10), per-unit rates (2.14)/(2.15) ---
  double leak = 1.0;                 // alpha in (0, 1]; 1 = no leak. Ignored when pools given.
  std::vector<LeakPool> pools;       // neural pools (consecutive units); empty = scalar leak
  LeakForm leak_form = LeakForm::After;  // (2.9), as chapters 5 and 7 state
  double noise_variance = 0.0;       // sigma_nu^2 of state noise (2.20), training only

  // --- readout z = (x, u, y, 1) of (2.4); each part can be switched off ---
  bool readout_state = true;         // x[n+1]
  bool readout_input = true;         // u[n]: "input to output connections: yes"
  bool readout_output = false;       // y[n]: output-to-output connections Woo
  bool readout_bias = true;          // constant 1: Wbo (never penalised by ridge)
  OutputFunction output_function = OutputFunction::Identity;
  double threshold = 0.0;            // theta of (2.22); the thesis never gives it

  // --- training protocol ---
  Index warmup = 100;                // n_wd rows dropped (at the reservoir rate) per sequence
  int downsample = 1;                // d_t >= 1
  DownsampleMode downsample_mode = DownsampleMode::Resample;
  double ridge = 1e-6;               // lambda of (2.19); 0 = least squares (2.17)

  Precision precision = Precision::Double;
  std::uint64_t seed = 1;            // all random weights derive from it

  // Throws InvalidArgument naming the first bad field and its value.
  void validate() const;
  bool is_valid() const noexcept;

  // Leak rate of every unit (n_r values, pools expanded) or one value without pools.
  VectorXd leak_rates() const;
  // Units in each pool: counts as given, fractions rounded, the last fraction-pool taking the
  // rounding remainder. Throws InvalidArgument if they cannot add up to `size`.
  std::vector<Index> pool_sizes() const;

  bool operator==(const ReservoirSpec&) const = default;
};

// --- string-keyed access (grid searches, --set name=value on command lines) ---

// Names of all fields, in declaration order.
const std::vector<std::string>& spec_field_names();
// Sets one field from text written as a TOML value: "0.6", "true", "400", "binary" (quotes
// optional for strings), pools as "[{fraction = 0.5, rate = 0.1}, {fraction = 0.5, rate = 1}]".
// Unknown field or unparsable value -> InvalidArgument naming the field. Does not validate().
void set_field(ReservoirSpec& spec, std::string_view name, std::string_view value);
// The field's value as TOML value text (inverse of set_field).
std::string get_field(const ReservoirSpec& spec, std::string_view name);

// --- enum names used in files ---
std::string to_string(WeightDistribution v);
std::string to_string(DownsampleMode v);
std::string to_string(Precision v);
std::string to_string(OutputFunction v);
std::string to_string(LeakForm v);

// --- TOML (config files) ---

// Parses a TOML document whose top-level keys are spec fields (absent keys keep defaults),
// then validates. `source` names the document in messages (a path or "[reservoir]").
ReservoirSpec parse_spec_toml(std::string_view text, std::string_view source = "spec");
ReservoirSpec load_spec_toml(const std::filesystem::path& path);
std::string to_toml(const ReservoirSpec& spec);       // every field, round-trips exactly
void save_spec_toml(const std::filesystem::path& path, const ReservoirSpec& spec);  // atomic

}  // namespace rcnav::engine
