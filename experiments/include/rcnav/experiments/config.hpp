#pragma once
// Experiment configuration: a TOML table holding the thesis's parameter table and the
// statistics protocol, with command-line overrides (`--set reservoir.size=400`).
//
// Every experiment ships a default config (experiments/configs/<id>.toml, compiled into the
// binary). Overrides may only name keys that exist in it, so a typo is an error, not a silently
// ignored setting. A `[quick]` table in the file lists the overrides applied by the quick
// protocol (fewer reservoirs, shorter data); the full protocol is the file as it is.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <optional>
#include <vector>

namespace rcnav::experiments {

enum class Protocol { Quick, Full };
const char* to_string(Protocol p) noexcept;

class Config {
 public:
  Config();  // an empty table
  ~Config();
  Config(const Config& other);
  Config& operator=(const Config& other);
  Config(Config&& other) noexcept;
  Config& operator=(Config&& other) noexcept;

  // Parses TOML text; `origin` names it in error messages (e.g. "ch3.recna.toml").
  static Config parse(std::string_view toml_text, std::string origin);

  // Applies "dotted.key=value" (value parsed as a TOML value; bare words become strings).
  // Throws InvalidArgument naming the key if it does not exist or the type differs.
  void set(std::string_view assignment);
  void set(std::string_view key, std::string_view value);
  // Applies the [quick] table's overrides (no-op if absent).
  void apply_protocol(Protocol protocol);

  // Typed getters; throw InvalidArgument naming the key on absence or wrong type.
  double number(std::string_view key) const;
  std::int64_t integer(std::string_view key) const;
  bool boolean(std::string_view key) const;
  std::string string(std::string_view key) const;
  std::vector<double> numbers(std::string_view key) const;
  std::vector<std::int64_t> integers(std::string_view key) const;
  std::vector<std::string> strings(std::string_view key) const;
  bool has(std::string_view key) const;

  // Range helpers: throw InvalidArgument "key: value is outside [lo, hi]".
  double number_in(std::string_view key, double lo, double hi) const;
  std::int64_t integer_in(std::string_view key, std::int64_t lo, std::int64_t hi) const;

  // The entries of the table `key` (e.g. "reservoir") as (name, value text) pairs, in the text
  // form `--set` and engine::set_field take (strings unquoted); nullopt when there is no such
  // table.
  using Entries = std::vector<std::pair<std::string, std::string>>;
  std::optional<Entries> table_entries(std::string_view key) const;

  // Throws InvalidArgument "key: value is not a finite number" for the first NaN or infinity
  // anywhere in the table (TOML allows nan and inf; no experiment parameter does).
  void require_finite_numbers() const;

  std::string to_toml() const;  // canonical text, for results.json provenance
  const std::string& origin() const noexcept { return origin_; }

 private:
  struct Document;  // the parsed TOML table; toml++ stays out of this header
  std::unique_ptr<Document> doc_;
  std::string origin_;
};

}  // namespace rcnav::experiments
