#pragma once
// Colour classes of world objects and their encoding as one sensor number.
//
// SINAR's colour sensors report what the ray of their sensor position hits: a blue obstacle
// (walls, blinking and moving obstacles), a yellow target, the red T-maze sign, or nothing
// within range. The thesis never says how a colour becomes a network input (REPRODUCTION.md
// 12.2 item 15); rcnav uses one number per sensor, evenly spaced in [0, 1]:
//   nothing = 0, blue = 1/3, yellow = 2/3, red = 1.
// Noise on colour sensors is added to this code (and clipped to [0, 1]) like distance noise.
#include <cstdint>
#include <optional>
#include <string_view>

namespace rcnav::sims {

enum class Colour : std::uint8_t { None = 0, Blue = 1, Yellow = 2, Red = 3 };

constexpr double colour_code(Colour c) noexcept { return static_cast<double>(c) / 3.0; }
// Nearest colour class of a (possibly noisy) code.
Colour colour_from_code(double code) noexcept;
std::string_view colour_name(Colour c) noexcept;
// Parses "none", "blue", "yellow", "red"; nullopt for anything else.
std::optional<Colour> parse_colour(std::string_view name) noexcept;

}  // namespace rcnav::sims
