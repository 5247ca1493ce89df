#pragma once
// Stand-in maps of the chapter 4 SINAR worlds (S3, S4, S5, S6, S6mov, S7), used only while
// sims/worlds has no map file of that name. They follow the facts of REPRODUCTION.md
// section 4 (sizes, counts, symmetry) with rcnav's own layout; the maps shipped by sims/
// take precedence as soon as they exist. Their text is the map format of sims/map.hpp.
#include <optional>
#include <string>
#include <string_view>

namespace rcnav::experiments::ch4 {

// TOML map text of a stand-in world, or nullopt for a name without one.
std::optional<std::string> fallback_world_toml(std::string_view name);

}  // namespace rcnav::experiments::ch4
