// rcnav: the command-line toolbox (docs/cli.md). Parses with CLI11, runs one subcommand, and
// turns every error into one line on stderr with a documented exit code.
#include <CLI/CLI.hpp>

#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "common.hpp"
#include "experiment_commands.hpp"
#include "rcnav/engine/version.hpp"
#include "rcnav/kernels/error.hpp"
#include "rcnav/kernels/threading.hpp"

namespace {

// "rcnav harvest: " for errors of a subcommand, "rcnav: " otherwise. The subcommand is found
// by name in argv, since a failed parse may not have selected it.
std::string message_prefix(int argc, char** argv, const std::vector<rcnav::cli::Command>& commands) {
  for (int i = 1; i < argc; ++i)
    for (const auto& c : commands)
      if (c.app->get_name() == argv[i]) return "rcnav " + c.app->get_name() + ": ";
  return "rcnav: ";
}

// The first word that is neither an option nor the value of --threads, when it names no
// subcommand (CLI11 would only say that a subcommand is required).
std::string unknown_command(int argc, char** argv, const std::vector<rcnav::cli::Command>& commands) {
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word == "--threads") {
      ++i;
      continue;
    }
    if (word.empty() || word[0] == '-') continue;
    for (const auto& c : commands)
      if (c.app->get_name() == word) return "";
    return word;
  }
  return "";
}

// One line, whatever the library put in the message.
std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rcnav::cli;
  CLI::App app{
      "rcnav: reservoir computing (echo state networks) for robot navigation.\n"
      "Arrays are .npy files, time along rows: (T, n), or (B, T, n) for B sequences.\n"
      "Exit codes: 0 success, 2 bad arguments or files, 3 numerical failure, 1 internal error.",
      "rcnav"};
  // A repeated option takes its last value (later flags override earlier ones, as in most
  // tools); subcommands inherit this default.
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.set_version_flag("--version", std::string("rcnav ") + rcnav::version());
  int threads = 0;
  app.add_option("--threads", threads, "threads for parallel kernels (0 = all cores)")->capture_default_str();
  app.require_subcommand(1);
  app.fallthrough();  // --threads may also follow the subcommand name

  const std::vector<Command> commands = {add_harvest(app), add_train(app),   add_sfa(app), add_ica(app), add_predict(app),
                                         add_resample(app), add_info(app), add_demo(app), add_dataset(app),
                                         add_list(app),     add_run(app),  add_sweep(app),
                                         add_merge(app),    add_reproduce(app)};
  const std::string prefix = message_prefix(argc, argv, commands);

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --version
  } catch (const CLI::ParseError& e) {
    if (const std::string word = unknown_command(argc, argv, commands); !word.empty()) {
      std::string names;
      for (const auto& c : commands) names += (names.empty() ? "" : ", ") + c.app->get_name();
      std::cerr << "rcnav: error: unknown command '" << word << "' (commands: " << names << ")\n";
      return kExitUsage;
    }
    std::cerr << prefix << "error: " << one_line(e.what()) << " (see --help)\n";
    return kExitUsage;
  }

  try {
    if (threads < 0) throw ArgumentError("--threads", std::to_string(threads), "must be >= 0");
    rcnav::set_thread_count(threads);
    for (const Command& c : commands)
      if (c.app->parsed()) c.run();
    return kExitOk;
  } catch (const rcnav::InvalidArgument& e) {
    std::cerr << prefix << "error: " << one_line(e.what()) << '\n';
    return kExitUsage;
  } catch (const rcnav::IoError& e) {
    std::cerr << prefix << "error: " << one_line(e.what()) << '\n';
    return kExitUsage;
  } catch (const std::filesystem::filesystem_error& e) {
    // A folder or file the user named cannot be made or read (no permission, read-only, full).
    std::cerr << prefix << "error: " << one_line(e.what()) << '\n';
    return kExitUsage;
  } catch (const rcnav::NumericalError& e) {
    std::cerr << prefix << "error: " << one_line(e.what()) << '\n';
    return kExitNumerical;
  } catch (const std::exception& e) {
    std::cerr << prefix << "internal error: " << one_line(e.what()) << '\n';
    return kExitInternal;
  }
}
