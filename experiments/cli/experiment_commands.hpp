#pragma once
// The experiment verbs of rcnav (cmd_experiments.cpp).
#include "common.hpp"

namespace rcnav::cli {

Command add_list(CLI::App& root);
Command add_run(CLI::App& root);
Command add_sweep(CLI::App& root);
Command add_merge(CLI::App& root);
Command add_reproduce(CLI::App& root);

}  // namespace rcnav::cli
