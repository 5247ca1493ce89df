#pragma once
// Version of the rcnav library, for reports and saved models.
namespace rcnav {
const char* version() noexcept;
}
