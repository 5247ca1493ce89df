#include "rcnav/sims/colour.hpp"

#include <algorithm>
#include <cmath>

namespace rcnav::sims {

Colour colour_from_code(double code) noexcept {
  const double k = std::clamp(std::round(code * 3.0), 0.0, 3.0);
  return static_cast<Colour>(static_cast<int>(k));
}

std::string_view colour_name(Colour c) noexcept {
  switch (c) {
    case Colour::None: return "none";
    case Colour::Blue: return "blue";
    case Colour::Yellow: return "yellow";
    case Colour::Red: return "red";
  }
  return "none";
}

std::optional<Colour> parse_colour(std::string_view name) noexcept {
  for (Colour c : {Colour::None, Colour::Blue, Colour::Yellow, Colour::Red})
    if (name == colour_name(c)) return c;
  return std::nullopt;
}

}  // namespace rcnav::sims
