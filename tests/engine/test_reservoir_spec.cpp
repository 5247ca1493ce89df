// ReservoirSpec: defaults, validation messages, string-keyed fields, TOML and JSON.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>
#include "rcnav/engine/reservoir_spec.hpp"
#include "rcnav/engine/spec_json.hpp"
#include "rcnav/kernels/error.hpp"
#include "temp_paths.hpp"

// Each test file in its own namespace: the suite is compiled in unity batches (tests/CMakeLists.txt).
namespace rcnav_test_engine_reservoir_spec {

using namespace rcnav;
using namespace rcnav::engine;

namespace {

// The message of the InvalidArgument thrown by f (empty if none was thrown).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST_CASE("defaults follow Table 2.2 and are valid", "[spec]") {
  const ReservoirSpec s;
  REQUIRE(s.is_valid());
  CHECK(s.spectral_radius == 0.99);
  CHECK(s.reservoir_fraction == 1.0);
  CHECK(s.leak == 1.0);
  CHECK(s.input_fraction >= 0.05);
  CHECK(s.input_fraction <= 0.5);
  CHECK(s.leak_rates().size() == 1);
}

TEST_CASE("validate names the field and the value", "[spec]") {
  ReservoirSpec s;
  s.spectral_radius = -1;
  const std::string m = error_of([&] { s.validate(); });
  CHECK(m.find("spectral_radius") != std::string::npos);
  CHECK(m.find("-1") != std::string::npos);

  ReservoirSpec t;
  t.leak = 0.0;
  CHECK(error_of([&] { t.validate(); }).find("leak") != std::string::npos);
  ReservoirSpec u;
  u.input_fraction = 1.5;
  CHECK(error_of([&] { u.validate(); }).find("input_fraction: 1.5") != std::string::npos);
  ReservoirSpec v;
  v.downsample = 0;
  CHECK(error_of([&] { v.validate(); }).find("downsample") != std::string::npos);
  CHECK_FALSE(v.is_valid());
}

TEST_CASE("pools: fractions are rounded, the last fraction pool takes the remainder", "[spec]") {
  ReservoirSpec s;
  s.size = 100;
  s.pools = {{1.0 / 3, 0, 0.05}, {1.0 / 3, 0, 0.8}, {1.0 / 3, 0, 1.0}};
  REQUIRE(s.is_valid());
  const auto sizes = s.pool_sizes();
  REQUIRE(sizes == std::vector<Index>{33, 33, 34});
  const VectorXd rates = s.leak_rates();
  REQUIRE(rates.size() == 100);
  CHECK(rates(0) == 0.05);
  CHECK(rates(32) == 0.05);
  CHECK(rates(33) == 0.8);
  CHECK(rates(66) == 1.0);
  CHECK(rates(99) == 1.0);

  s.pools = {{0.0, 10, 0.1}, {0.0, 90, 0.5}};
  CHECK(s.pool_sizes() == std::vector<Index>{10, 90});
  s.pools = {{0.5, 0, 0.1}, {0.7, 0, 0.5}};
  CHECK(error_of([&] { s.validate(); }).find("pools") != std::string::npos);
  s.pools = {{0.5, 0, 0.1}, {0.5, 0, 0.5}};
  s.leak = 0.5;  // both a scalar leak and pools
  CHECK(error_of([&] { s.validate(); }).find("leak") != std::string::npos);
}

TEST_CASE("set_field parses TOML value texts, and get_field is its inverse", "[spec]") {
  ReservoirSpec s;
  set_field(s, "leak", "0.6");
  set_field(s, "size", "800");
  set_field(s, "bias", "true");
  set_field(s, "distribution", "binary");          // bare string
  set_field(s, "output_function", "\"thresholded_wta\"");  // quoted string
  set_field(s, "pools", "[{fraction = 0.5, rate = 0.1}, {count = 400, rate = 1.0}]");
  CHECK(s.leak == 0.6);
  CHECK(s.size == 800);
  CHECK(s.bias);
  CHECK(s.distribution == WeightDistribution::Binary);
  CHECK(s.output_function == OutputFunction::ThresholdedWta);
  REQUIRE(s.pools.size() == 2);
  CHECK(s.pools[1].count == 400);

  for (const std::string& name : spec_field_names()) {
    ReservoirSpec copy;
    set_field(copy, name, get_field(s, name));
    INFO(name << " = " << get_field(s, name));
    CHECK(get_field(copy, name) == get_field(s, name));
  }
  CHECK(error_of([&] { set_field(s, "lek", "0.5"); }).find("lek") != std::string::npos);
  CHECK(error_of([&] { set_field(s, "size", "4.5"); }).find("size") != std::string::npos);
  CHECK(error_of([&] { set_field(s, "leak", "fast"); }).find("leak") != std::string::npos);
  CHECK(error_of([&] { set_field(s, "precision", "half"); }).find("half") != std::string::npos);
}

TEST_CASE("TOML round trip is exact", "[spec][toml]") {
  ReservoirSpec s;
  s.size = 123;
  s.input_scaling = 0.1 + 0.2;  // not exactly representable as a short decimal
  s.spectral_radius = 0.9;
  s.pools = {{0.25, 0, 0.005}, {0.0, 50, 0.01}, {0.0, 0, 0.2}};
  s.pools[2].fraction = 0.35;
  s.leak_form = LeakForm::Over;
  s.downsample = 15;
  s.downsample_mode = DownsampleMode::Decimate;
  s.seed = 18446744073709551615ull;  // above the TOML integer range: written as a string
  s.precision = Precision::Float;
  REQUIRE(s.is_valid());
  const ReservoirSpec back = parse_spec_toml(to_toml(s));
  CHECK(back == s);
}

TEST_CASE("bad TOML throws InvalidArgument naming the field", "[spec][toml]") {
  CHECK(error_of([] { parse_spec_toml("lek = 0.5\n", "cfg.toml"); }).find("lek") != std::string::npos);
  CHECK(error_of([] { parse_spec_toml("size = \"big\"\n"); }).find("size") != std::string::npos);
  CHECK(error_of([] { parse_spec_toml("spectral_radius = -0.5\n"); })
            .find("spectral_radius") != std::string::npos);
  CHECK(error_of([] { parse_spec_toml("bias = 1\n"); }).find("bias") != std::string::npos);
  CHECK(error_of([] { parse_spec_toml("[[pools]]\nrate = 0.5\nwidth = 3\n"); })
            .find("width") != std::string::npos);
  const std::string syntax = error_of([] { parse_spec_toml("size = = 3\n", "cfg.toml"); });
  CHECK(syntax.find("cfg.toml") != std::string::npos);
  // Absent keys keep their defaults; arrays of tables work for pools.
  const ReservoirSpec p = parse_spec_toml(
      "size = 30\n[[pools]]\nfraction = 0.5\nrate = 0.1\n[[pools]]\nfraction = 0.5\nrate = 1.0\n");
  CHECK(p.size == 30);
  CHECK(p.pool_sizes() == std::vector<Index>{15, 15});
  CHECK(p.spectral_radius == ReservoirSpec{}.spectral_radius);
}

TEST_CASE("JSON round trip and errors", "[spec][json]") {
  ReservoirSpec s;
  s.feedback = true;
  s.noise_variance = 0.001;
  s.threshold = -0.25;
  const nlohmann::json j = to_json(s);
  CHECK(j.at("noise_variance") == 0.001);
  CHECK(spec_from_json(j) == s);
  nlohmann::json bad = j;
  bad["unknown_thing"] = 1;
  CHECK(error_of([&] { spec_from_json(bad, "spec.json"); }).find("unknown_thing") != std::string::npos);
  bad = j;
  bad["ridge"] = "small";
  CHECK(error_of([&] { spec_from_json(bad); }).find("ridge") != std::string::npos);
}

TEST_CASE("save and load TOML files", "[spec][toml]") {
  const auto dir = rcnav::test::unique_temp_path("spec");
  std::filesystem::create_directories(dir);
  const auto path = dir / "spec.toml";
  ReservoirSpec s;
  s.leak = 0.25;
  save_spec_toml(path, s);
  CHECK(load_spec_toml(path) == s);
  std::filesystem::remove(path);
  CHECK_THROWS_AS(load_spec_toml(path), IoError);
}

}  // namespace rcnav_test_engine_reservoir_spec
