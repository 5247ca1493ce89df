#pragma once
// One-line error messages from parts ("leak: ", 1.5, " is outside (0, 1]"); the kernels
// library does not link fmt.
#include <sstream>
#include <string>

namespace rcnav::kernels::detail {

template <class... Parts>
std::string message(const Parts&... parts) {
  std::ostringstream out;
  (out << ... << parts);
  return out.str();
}

}  // namespace rcnav::kernels::detail
