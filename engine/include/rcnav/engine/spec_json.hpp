#pragma once
// JSON form of a ReservoirSpec (spec.json of model folders, readable from Python). Kept out of
// reservoir_spec.hpp so that code using the engine needs nlohmann-json only where it includes
// this header (which only declares the JSON type: include <nlohmann/json.hpp> to use the
// values). Same keys and rules as the TOML form.
#include <string_view>

#include <nlohmann/json_fwd.hpp>

#include "rcnav/engine/reservoir_spec.hpp"

namespace rcnav::engine {

nlohmann::json to_json(const ReservoirSpec& spec);
// Same rules as TOML: unknown keys and wrong types are errors; validates.
ReservoirSpec spec_from_json(const nlohmann::json& json, std::string_view source = "spec");

}  // namespace rcnav::engine
