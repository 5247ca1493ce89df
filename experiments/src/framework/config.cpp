#include "rcnav/experiments/config.hpp"

#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <sstream>
#include <utility>

#include <toml++/toml.h>

#include "rcnav/kernels/error.hpp"

namespace rcnav::experiments {

const char* to_string(Protocol p) noexcept { return p == Protocol::Quick ? "quick" : "full"; }

struct Config::Document {
  toml::table table;
  // The node at a dotted key; throws InvalidArgument naming `origin` and the key.
  const toml::node& at(std::string_view key, const std::string& origin) const;
};

Config::Config() : doc_(std::make_unique<Document>()) {}
Config::~Config() = default;
Config::Config(const Config& other) : doc_(std::make_unique<Document>(*other.doc_)), origin_(other.origin_) {}
Config& Config::operator=(const Config& other) {
  if (this != &other) {
    doc_ = std::make_unique<Document>(*other.doc_);
    origin_ = other.origin_;
  }
  return *this;
}
// A moved-from Config keeps an empty table, so every member stays callable.
Config::Config(Config&& other) noexcept
    : doc_(std::exchange(other.doc_, std::make_unique<Document>())), origin_(std::move(other.origin_)) {}
Config& Config::operator=(Config&& other) noexcept {
  doc_.swap(other.doc_);
  origin_.swap(other.origin_);
  return *this;
}

Config Config::parse(std::string_view toml_text, std::string origin) {
  Config c;
  c.origin_ = std::move(origin);
  try {
    c.doc_->table = toml::parse(toml_text, c.origin_);
  } catch (const toml::parse_error& e) {
    const auto& src = e.source();
    throw InvalidArgument(fmt::format("{}:{}:{}: {}", c.origin_, src.begin.line, src.begin.column,
                                      e.description()));
  }
  return c;
}

namespace {

// A value given on the command line: parsed as TOML, or taken as a string when it is a bare
// word (so `--set world=S2` works without quotes).
toml::table parse_value(std::string_view key, std::string_view value) {
  try {
    return toml::parse(fmt::format("v = {}", value));
  } catch (const toml::parse_error&) {
    toml::table t;
    t.insert("v", std::string(value));
    return t;
  }
}

std::string text_of(const toml::node& n) {
  std::ostringstream o;
  n.visit([&](auto&& v) { o << v; });
  return o.str();
}

const char* type_name(const toml::node& n) {
  if (n.is_integer()) return "an integer";
  if (n.is_floating_point()) return "a number";
  if (n.is_boolean()) return "true or false";
  if (n.is_string()) return "a string";
  if (n.is_array()) return "an array";
  if (n.is_table()) return "a table";
  return "a value";
}

bool same_kind(const toml::node& a, const toml::node& b) {
  if (a.type() == b.type()) return true;
  // An integer may stand where a float is expected.
  return a.is_floating_point() && b.is_integer();
}

}  // namespace

void Config::set(std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw InvalidArgument(fmt::format("--set {}: expected key=value", assignment));
  set(assignment.substr(0, eq), assignment.substr(eq + 1));
}

void Config::set(std::string_view key, std::string_view value) {
  auto path = toml::path(key);
  toml::node_view<toml::node> target = doc_->table.at_path(path);
  if (!target)
    throw InvalidArgument(fmt::format("--set {}: unknown parameter '{}' for {}", key, key, origin_));
  toml::table parsed = parse_value(key, value);
  toml::node& v = *parsed.get("v");
  if (!same_kind(*target.node(), v))
    throw InvalidArgument(fmt::format("--set {}={}: expected {} (default is {})", key, value,
                                      type_name(*target.node()), text_of(*target.node())));
  // Replace the node in its parent table.
  const auto dot = key.rfind('.');
  toml::table* parent = &doc_->table;
  if (dot != std::string_view::npos) parent = doc_->table.at_path(key.substr(0, dot)).as_table();
  if (!parent) throw InvalidArgument(fmt::format("--set {}: '{}' is not a table", key, key.substr(0, dot)));
  const std::string leaf(dot == std::string_view::npos ? key : key.substr(dot + 1));
  if (target.node()->is_floating_point() && v.is_integer())
    parent->insert_or_assign(leaf, static_cast<double>(v.as_integer()->get()));
  else
    v.visit([&](auto&& n) { parent->insert_or_assign(leaf, n); });
}

void Config::apply_protocol(Protocol protocol) {
  if (protocol != Protocol::Quick) return;
  const toml::table* quick = doc_->table.get_as<toml::table>("quick");
  if (!quick) return;
  // Flatten [quick] into dotted keys and apply them as overrides.
  std::vector<std::pair<std::string, std::string>> sets;
  std::function<void(const toml::table&, const std::string&)> walk =
      [&](const toml::table& t, const std::string& prefix) {
        for (auto&& [k, node] : t) {
          const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
          if (auto* sub = node.as_table()) {
            walk(*sub, key);
          } else {
            sets.emplace_back(key, text_of(node));
          }
        }
      };
  walk(*quick, "");
  for (auto& [k, v] : sets) set(k, v);
}

const toml::node& Config::Document::at(std::string_view key, const std::string& origin) const {
  auto view = table.at_path(key);
  if (!view) throw InvalidArgument(fmt::format("{}: missing parameter '{}'", origin, key));
  return *view.node();
}

bool Config::has(std::string_view key) const { return static_cast<bool>(doc_->table.at_path(key)); }

double Config::number(std::string_view key) const {
  const auto& n = doc_->at(key, origin_);
  if (auto v = n.value<double>(); v && (n.is_floating_point() || n.is_integer())) return *v;
  throw InvalidArgument(fmt::format("{}: parameter '{}' must be a number", origin_, key));
}

std::int64_t Config::integer(std::string_view key) const {
  const auto& n = doc_->at(key, origin_);
  if (n.is_integer()) return n.as_integer()->get();
  throw InvalidArgument(fmt::format("{}: parameter '{}' must be an integer", origin_, key));
}

bool Config::boolean(std::string_view key) const {
  const auto& n = doc_->at(key, origin_);
  if (n.is_boolean()) return n.as_boolean()->get();
  throw InvalidArgument(fmt::format("{}: parameter '{}' must be true or false", origin_, key));
}

std::string Config::string(std::string_view key) const {
  const auto& n = doc_->at(key, origin_);
  if (n.is_string()) return n.as_string()->get();
  throw InvalidArgument(fmt::format("{}: parameter '{}' must be a string", origin_, key));
}

namespace {
template <class T, class F>
std::vector<T> array_of(const toml::node& n, const std::string& origin, std::string_view key,
                        const char* what, F get) {
  const auto* arr = n.as_array();
  if (!arr) throw InvalidArgument(fmt::format("{}: parameter '{}' must be an array of {}", origin, key, what));
  std::vector<T> out;
  for (auto&& e : *arr) {
    auto v = get(e);
    if (!v) throw InvalidArgument(fmt::format("{}: parameter '{}' must be an array of {}", origin, key, what));
    out.push_back(*v);
  }
  return out;
}
}  // namespace

std::vector<double> Config::numbers(std::string_view key) const {
  return array_of<double>(doc_->at(key, origin_), origin_, key, "numbers", [](const toml::node& e) {
    return (e.is_floating_point() || e.is_integer()) ? e.value<double>() : std::optional<double>{};
  });
}
std::vector<std::int64_t> Config::integers(std::string_view key) const {
  return array_of<std::int64_t>(doc_->at(key, origin_), origin_, key, "integers", [](const toml::node& e) {
    return e.is_integer() ? e.value<std::int64_t>() : std::optional<std::int64_t>{};
  });
}
std::vector<std::string> Config::strings(std::string_view key) const {
  return array_of<std::string>(doc_->at(key, origin_), origin_, key, "strings", [](const toml::node& e) {
    return e.is_string() ? e.value<std::string>() : std::optional<std::string>{};
  });
}

double Config::number_in(std::string_view key, double lo, double hi) const {
  const double v = number(key);
  if (!(v >= lo && v <= hi))
    throw InvalidArgument(fmt::format("{}: parameter '{}' = {} is outside [{}, {}]", origin_, key, v, lo, hi));
  return v;
}

std::int64_t Config::integer_in(std::string_view key, std::int64_t lo, std::int64_t hi) const {
  const auto v = integer(key);
  if (v < lo || v > hi)
    throw InvalidArgument(fmt::format("{}: parameter '{}' = {} is outside [{}, {}]", origin_, key, v, lo, hi));
  return v;
}

std::optional<Config::Entries> Config::table_entries(std::string_view key) const {
  const toml::node* n = doc_->table.at_path(key).node();
  if (n == nullptr || !n->is_table()) return std::nullopt;
  Entries out;
  for (const auto& [name, value] : *n->as_table()) {
    std::string text;
    if (const auto* s = value.as_string()) {
      text = s->get();
    } else {
      std::ostringstream os;
      value.visit([&](auto&& v) { os << v; });
      text = os.str();
    }
    out.emplace_back(std::string(name.str()), std::move(text));
  }
  return out;
}

namespace {
void require_finite(const toml::node& node, const std::string& key) {
  if (const auto* t = node.as_table()) {
    for (const auto& [k, v] : *t) require_finite(v, key.empty() ? std::string(k.str()) : key + "." + std::string(k.str()));
  } else if (const auto* a = node.as_array()) {
    for (std::size_t i = 0; i < a->size(); ++i) require_finite(*a->get(i), fmt::format("{}[{}]", key, i));
  } else if (const auto* f = node.as_floating_point()) {
    if (!std::isfinite(f->get())) throw InvalidArgument(fmt::format("{}: {} is not a finite number", key, f->get()));
  }
}
}  // namespace

void Config::require_finite_numbers() const { require_finite(doc_->table, ""); }

std::string Config::to_toml() const {
  std::ostringstream o;
  o << doc_->table;
  return o.str();
}

}  // namespace rcnav::experiments
