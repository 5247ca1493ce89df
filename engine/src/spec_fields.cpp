// The table of ReservoirSpec fields: one getter and one setter per field, on JSON values.
// TOML documents, set_field texts and JSON files all go through this table, so the three
// formats accept exactly the same keys, types and values.
#include "spec_fields.hpp"

#include <array>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "rcnav/kernels/error.hpp"

namespace rcnav::engine {
namespace detail {
namespace {

using nlohmann::json;

[[noreturn]] void wrong_type(std::string_view field, std::string_view expected, const json& v) {
  throw InvalidArgument(fmt::format("{}: expected {}, got {}", field, expected, v.dump()));
}

double as_double(std::string_view field, const json& v) {
  if (!v.is_number()) wrong_type(field, "a number", v);
  return v.get<double>();
}

bool as_bool(std::string_view field, const json& v) {
  if (!v.is_boolean()) wrong_type(field, "true or false", v);
  return v.get<bool>();
}

std::int64_t as_integer(std::string_view field, const json& v) {
  if (v.is_number_integer()) return v.get<std::int64_t>();
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (std::isfinite(d) && d == std::floor(d) && std::abs(d) < 9.0e15)
      return static_cast<std::int64_t>(d);
  }
  wrong_type(field, "an integer", v);
}

template <class E, std::size_t N>
using EnumNames = std::array<std::pair<E, std::string_view>, N>;

constexpr EnumNames<WeightDistribution, 2> kDistributions{
    {{WeightDistribution::Gaussian, "gaussian"}, {WeightDistribution::Binary, "binary"}}};
constexpr EnumNames<DownsampleMode, 2> kDownsampleModes{
    {{DownsampleMode::Resample, "resample"}, {DownsampleMode::Decimate, "decimate"}}};
constexpr EnumNames<Precision, 2> kPrecisions{
    {{Precision::Double, "double"}, {Precision::Float, "float"}}};
constexpr EnumNames<OutputFunction, 3> kOutputFunctions{
    {{OutputFunction::Identity, "identity"},
     {OutputFunction::Wta, "wta"},
     {OutputFunction::ThresholdedWta, "thresholded_wta"}}};
constexpr EnumNames<LeakForm, 2> kLeakForms{{{LeakForm::After, "after"}, {LeakForm::Over, "over"}}};

template <class E, std::size_t N>
std::string enum_name(const EnumNames<E, N>& names, E value) {
  for (const auto& [e, s] : names)
    if (e == value) return std::string(s);
  return "?";
}

template <class E, std::size_t N>
E enum_value(const EnumNames<E, N>& names, std::string_view field, const json& v) {
  if (!v.is_string()) wrong_type(field, "a string", v);
  const std::string s = v.get<std::string>();
  std::string allowed;
  for (const auto& [e, name] : names) {
    if (name == s) return e;
    allowed += (allowed.empty() ? "" : ", ") + std::string(name);
  }
  throw InvalidArgument(fmt::format("{}: \"{}\" is not one of {}", field, s, allowed));
}

template <class M>
Field number_field(std::string_view name, M ReservoirSpec::*member) {
  return {name, [member](const ReservoirSpec& s) { return json(s.*member); },
          [member, name](ReservoirSpec& s, const json& v) { s.*member = as_double(name, v); }};
}

Field bool_field(std::string_view name, bool ReservoirSpec::*member) {
  return {name, [member](const ReservoirSpec& s) { return json(s.*member); },
          [member, name](ReservoirSpec& s, const json& v) { s.*member = as_bool(name, v); }};
}

template <class I>
Field integer_field(std::string_view name, I ReservoirSpec::*member) {
  return {name, [member](const ReservoirSpec& s) { return json(static_cast<std::int64_t>(s.*member)); },
          [member, name](ReservoirSpec& s, const json& v) {
            const std::int64_t i = as_integer(name, v);
            if (i < std::numeric_limits<I>::min() || i > std::numeric_limits<I>::max())
              throw InvalidArgument(fmt::format("{}: {} is out of range", name, i));
            s.*member = static_cast<I>(i);
          }};
}

template <class E, std::size_t N>
Field enum_field(std::string_view name, E ReservoirSpec::*member, const EnumNames<E, N>& names) {
  return {name, [member, &names](const ReservoirSpec& s) { return json(enum_name(names, s.*member)); },
          [member, name, &names](ReservoirSpec& s, const json& v) {
            s.*member = enum_value(names, name, v);
          }};
}

json pools_to_json(const std::vector<LeakPool>& pools) {
  json array = json::array();
  for (const LeakPool& p : pools) {
    json o = json::object();
    if (p.count > 0)
      o["count"] = static_cast<std::int64_t>(p.count);
    else
      o["fraction"] = p.fraction;
    o["rate"] = p.rate;
    array.push_back(std::move(o));
  }
  return array;
}

std::vector<LeakPool> pools_from_json(const json& v) {
  if (!v.is_array()) wrong_type("pools", "an array of {fraction|count, rate} tables", v);
  std::vector<LeakPool> pools;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string name = fmt::format("pools[{}]", i);
    const json& item = v[i];
    if (!item.is_object()) wrong_type(name, "a table {fraction|count, rate}", item);
    LeakPool pool;
    bool has_rate = false, has_size = false;
    for (const auto& [key, value] : item.items()) {
      if (key == "fraction") {
        pool.fraction = as_double(name + ".fraction", value);
        has_size = true;
      } else if (key == "count") {
        const std::int64_t c = as_integer(name + ".count", value);
        if (c < 1) throw InvalidArgument(fmt::format("{}.count: {} must be >= 1", name, c));
        pool.count = static_cast<Index>(c);
        has_size = true;
      } else if (key == "rate") {
        pool.rate = as_double(name + ".rate", value);
        has_rate = true;
      } else {
        throw InvalidArgument(fmt::format("{}: unknown key '{}' (use fraction or count, and rate)",
                                          name, key));
      }
    }
    if (!has_rate) throw InvalidArgument(fmt::format("{}: missing key 'rate'", name));
    if (!has_size)
      throw InvalidArgument(fmt::format("{}: missing key 'fraction' or 'count'", name));
    pools.push_back(pool);
  }
  return pools;
}

std::uint64_t seed_from_json(const json& v) {
  if (v.is_number_unsigned()) return v.get<std::uint64_t>();
  if (v.is_number_integer()) {
    const std::int64_t i = v.get<std::int64_t>();
    if (i < 0) throw InvalidArgument(fmt::format("seed: {} must be >= 0", i));
    return static_cast<std::uint64_t>(i);
  }
  // TOML integers are signed 64-bit: seeds above 2^63 - 1 are written as strings.
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    std::size_t used = 0;
    std::uint64_t seed = 0;
    try {
      seed = std::stoull(s, &used, 10);
    } catch (...) {
      used = 0;
    }
    if (used == s.size() && !s.empty() && s[0] != '-') return seed;
  }
  wrong_type("seed", "a non-negative integer", v);
}

std::vector<Field> make_fields() {
  using S = ReservoirSpec;
  std::vector<Field> f;
  f.push_back(integer_field("size", &S::size));
  f.push_back(number_field("reservoir_fraction", &S::reservoir_fraction));
  f.push_back(number_field("spectral_radius", &S::spectral_radius));
  f.push_back(enum_field("distribution", &S::distribution, kDistributions));
  f.push_back(number_field("input_fraction", &S::input_fraction));
  f.push_back(number_field("input_scaling", &S::input_scaling));
  f.push_back(bool_field("bias", &S::bias));
  f.push_back(number_field("bias_fraction", &S::bias_fraction));
  f.push_back(number_field("bias_scaling", &S::bias_scaling));
  f.push_back(bool_field("feedback", &S::feedback));
  f.push_back(number_field("feedback_fraction", &S::feedback_fraction));
  f.push_back(number_field("feedback_scaling", &S::feedback_scaling));
  f.push_back(number_field("leak", &S::leak));
  f.push_back({"pools", [](const S& s) { return pools_to_json(s.pools); },
               [](S& s, const json& v) { s.pools = pools_from_json(v); }});
  f.push_back(enum_field("leak_form", &S::leak_form, kLeakForms));
  f.push_back(number_field("noise_variance", &S::noise_variance));
  f.push_back(bool_field("readout_state", &S::readout_state));
  f.push_back(bool_field("readout_input", &S::readout_input));
  f.push_back(bool_field("readout_output", &S::readout_output));
  f.push_back(bool_field("readout_bias", &S::readout_bias));
  f.push_back(enum_field("output_function", &S::output_function, kOutputFunctions));
  f.push_back(number_field("threshold", &S::threshold));
  f.push_back(integer_field("warmup", &S::warmup));
  f.push_back(integer_field("downsample", &S::downsample));
  f.push_back(enum_field("downsample_mode", &S::downsample_mode, kDownsampleModes));
  f.push_back(number_field("ridge", &S::ridge));
  f.push_back(enum_field("precision", &S::precision, kPrecisions));
  f.push_back({"seed",
               [](const S& s) {
                 if (s.seed > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
                   return json(std::to_string(s.seed));
                 return json(static_cast<std::int64_t>(s.seed));
               },
               [](S& s, const json& v) { s.seed = seed_from_json(v); }});
  return f;
}

}  // namespace

const std::vector<Field>& fields() {
  static const std::vector<Field> table = make_fields();
  return table;
}

const Field* find_field(std::string_view name) {
  for (const Field& f : fields())
    if (f.name == name) return &f;
  return nullptr;
}

const Field& require_field(std::string_view name) {
  if (const Field* f = find_field(name)) return *f;
  throw InvalidArgument(fmt::format("unknown reservoir field '{}'", name));
}

}  // namespace detail

const std::vector<std::string>& spec_field_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const detail::Field& f : detail::fields()) n.emplace_back(f.name);
    return n;
  }();
  return names;
}

std::string to_string(WeightDistribution v) { return detail::enum_name(detail::kDistributions, v); }
std::string to_string(DownsampleMode v) { return detail::enum_name(detail::kDownsampleModes, v); }
std::string to_string(Precision v) { return detail::enum_name(detail::kPrecisions, v); }
std::string to_string(OutputFunction v) { return detail::enum_name(detail::kOutputFunctions, v); }
std::string to_string(LeakForm v) { return detail::enum_name(detail::kLeakForms, v); }

nlohmann::json to_json(const ReservoirSpec& spec) {
  nlohmann::json j = nlohmann::json::object();
  for (const detail::Field& f : detail::fields()) j[std::string(f.name)] = f.get(spec);
  return j;
}

ReservoirSpec spec_from_json(const nlohmann::json& json, std::string_view source) {
  try {
    if (!json.is_object())
      throw InvalidArgument(fmt::format("expected an object of reservoir fields, got {}",
                                        json.type_name()));
    ReservoirSpec spec;
    for (const auto& [key, value] : json.items()) detail::require_field(key).set(spec, value);
    spec.validate();
    return spec;
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(fmt::format("{}: {}", source, e.what()));
  }
}

}  // namespace rcnav::engine
