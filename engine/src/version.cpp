#include "rcnav/engine/version.hpp"

#include "rcnav/version.hpp"

namespace rcnav {
const char* version() noexcept { return RCNAV_VERSION_STRING; }
}
