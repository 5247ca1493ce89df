#include "rcnav/engine/version.hpp"
namespace rcnav {
const char* version() noexcept { return "0.1.0"; }
}
