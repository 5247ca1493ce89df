// ReservoirSpec <-> TOML, and the text form of single fields (set_field / get_field).
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "rcnav/engine/reservoir_spec.hpp"
#include "rcnav/kernels/atomic_file.hpp"
#include "rcnav/kernels/error.hpp"
#include "spec_fields.hpp"

namespace rcnav::engine {
namespace {

using nlohmann::json;

json toml_to_json(const toml::node& node, std::string_view field) {
  if (const toml::table* t = node.as_table()) {
    json o = json::object();
    for (auto&& [key, value] : *t) o[std::string(key.str())] = toml_to_json(value, field);
    return o;
  }
  if (const toml::array* a = node.as_array()) {
    json arr = json::array();
    for (const toml::node& item : *a) arr.push_back(toml_to_json(item, field));
    return arr;
  }
  if (const auto* s = node.as_string()) return json(s->get());
  if (const auto* i = node.as_integer()) return json(i->get());
  if (const auto* d = node.as_floating_point()) return json(d->get());
  if (const auto* b = node.as_boolean()) return json(b->get());
  throw InvalidArgument(fmt::format("{}: dates and times are not accepted", field));
}

// Shortest text that parses back to the same double, as a TOML float.
std::string toml_float(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  std::string s(buffer, result.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string json_to_toml_text(const json& v) {
  switch (v.type()) {
    case json::value_t::boolean: return v.get<bool>() ? "true" : "false";
    case json::value_t::number_integer: return std::to_string(v.get<std::int64_t>());
    case json::value_t::number_unsigned: return std::to_string(v.get<std::uint64_t>());
    case json::value_t::number_float: return toml_float(v.get<double>());
    case json::value_t::string: return v.dump();  // JSON escapes are valid TOML escapes
    case json::value_t::array: {
      std::string s = "[";
      for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + json_to_toml_text(v[i]);
      return s + "]";
    }
    case json::value_t::object: {
      std::string s = "{";
      bool first = true;
      for (const auto& [key, value] : v.items()) {
        s += (first ? "" : ", ") + key + " = " + json_to_toml_text(value);
        first = false;
      }
      return s + "}";
    }
    default: throw InvalidArgument("internal: value has no TOML form");
  }
}

void apply_table(ReservoirSpec& spec, const toml::table& table) {
  for (auto&& [key, node] : table) {
    const std::string name(key.str());
    const detail::Field& field = detail::require_field(name);
    field.set(spec, toml_to_json(node, name));
  }
}

}  // namespace

void set_field(ReservoirSpec& spec, std::string_view name, std::string_view value) {
  const detail::Field& field = detail::require_field(name);
  json parsed;
  bool have = false;
  try {
    const std::string doc = "v = " + std::string(value);
    const toml::table t = toml::parse(doc);
    if (t.size() == 1 && t.contains("v")) {
      parsed = toml_to_json(*t.get("v"), name);
      have = true;
    }
  } catch (const toml::parse_error&) {
    // Not a TOML value: take the text as a bare string (e.g. binary, resample).
  }
  if (!have) parsed = json(std::string(value));
  field.set(spec, parsed);
}

std::string get_field(const ReservoirSpec& spec, std::string_view name) {
  return json_to_toml_text(detail::require_field(name).get(spec));
}

// Messages are one line whatever the input holds: control bytes become \xNN.
static std::string printable(std::string_view text) {
  std::string out;
  for (unsigned char c : text) {
    if (c < 0x20 || c == 0x7f) out += fmt::format("\\x{:02x}", c);
    else out += static_cast<char>(c);
  }
  return out;
}

ReservoirSpec parse_spec_toml(std::string_view text, std::string_view source) {
  toml::table table;
  try {
    table = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw InvalidArgument(fmt::format("{}: TOML syntax error at line {}: {}", source,
                                      e.source().begin.line, printable(e.description())));
  }
  try {
    ReservoirSpec spec;
    apply_table(spec, table);
    spec.validate();
    return spec;
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(fmt::format("{}: {}", source, printable(e.what())));
  }
}

ReservoirSpec load_spec_toml(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(fmt::format("{}: cannot open for reading", path.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_spec_toml(text.str(), path.string());
}

std::string to_toml(const ReservoirSpec& spec) {
  std::string out = "# rcnav reservoir spec (field reference: docs/engine.md)\n";
  for (const detail::Field& f : detail::fields())
    out += std::string(f.name) + " = " + json_to_toml_text(f.get(spec)) + "\n";
  return out;
}

void save_spec_toml(const std::filesystem::path& path, const ReservoirSpec& spec) {
  write_file_atomically(path, to_toml(spec));
}

}  // namespace rcnav::engine
