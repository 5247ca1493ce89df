#pragma once
// Default configs of the experiments (experiments/configs/<id>.toml), compiled into the library
// so `rcnav run` works from any folder.
#include <string>
#include <string_view>
#include <vector>

namespace rcnav::experiments {

// Text of configs/<id>.toml; InvalidArgument if there is none.
std::string_view embedded_config(std::string_view id);
std::vector<std::string> embedded_config_ids();

}  // namespace rcnav::experiments
