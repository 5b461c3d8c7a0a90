#pragma once
/// @file command.hpp One command line per tool, written once: `uavinspect sim|run|plot|view`
/// (git-style subcommands of one binary with one --help) and the old binaries uavinspect-sim,
/// uavinspect-plot, uavinspect-view, which stay as thin aliases, both call the same Command.
/// A Command adds its options to the CLI11 app it is given and returns what runs it once they are
/// parsed, so no option list or logic exists twice. A later subcommand (e.g. `keys`) is one more
/// Command in the launcher's list.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace uavinspect::process {

struct Command {
  std::string name;     ///< the subcommand: "sim"
  std::string alias;    ///< the binary that runs it alone: "uavinspect-sim" (empty: none)
  std::string summary;  ///< one line for `uavinspect --help`
  /// Adds the command's options (and its longer description) to `app`; returns what runs the
  /// command after a successful parse and gives its exit code.
  std::function<std::function<int()>(CLI::App& app)> define;
};

/// main() of an alias binary: the command's options at the top level, errors named after
/// `c.alias` (exit 2 for a bad command line, as parse() does).
int run_alone(const Command& c, int argc, char** argv);

/// main() of `prog` with `commands` as subcommands: `prog --help` lists them, `prog NAME --help`
/// gives the options of one; exactly one is required.
int run_subcommands(const std::string& prog, const std::string& about,
                    const std::vector<Command>& commands, int argc, char** argv);

}  // namespace uavinspect::process
