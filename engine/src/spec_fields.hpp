#pragma once
// Internal: the table of ReservoirSpec fields shared by the TOML, JSON and set_field paths.
#include <functional>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "rcnav/engine/reservoir_spec.hpp"
#include "rcnav/engine/spec_json.hpp"

namespace rcnav::engine::detail {

struct Field {
  std::string_view name;
  std::function<nlohmann::json(const ReservoirSpec&)> get;
  // Throws InvalidArgument "name: expected ..., got ..." for a value of the wrong type.
  std::function<void(ReservoirSpec&, const nlohmann::json&)> set;
};

const std::vector<Field>& fields();
const Field* find_field(std::string_view name);
const Field& require_field(std::string_view name);  // InvalidArgument for unknown names

}  // namespace rcnav::engine::detail
