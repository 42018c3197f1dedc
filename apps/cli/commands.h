#pragma once
// The verbs of the `rtlplan` program. Each adds its subcommand to the app and
// runs it when selected; a verb returns the process exit code.

#include <CLI/CLI.hpp>

#include <functional>
#include <iosfwd>

namespace rtlplan::cli {

/// Where a verb writes: normal output and diagnostics.
struct Streams {
  std::ostream& out;
  std::ostream& err;
};

/// A verb, once its options are parsed.
using Runner = std::function<int(Streams&)>;

/// `rtlplan ltl print|simplify|random|eval`.
void AddLtlCommand(CLI::App& app, Runner& runner);

/// `rtlplan translate` and `rtlplan hoa`.
void AddTranslateCommand(CLI::App& app, Runner& runner);

/// `rtlplan check` and `rtlplan plan`.
void AddSpecCommands(CLI::App& app, Runner& runner);

/// `rtlplan serve`.
void AddServeCommand(CLI::App& app, Runner& runner);

/// `rtlplan run`.
void AddRunCommand(CLI::App& app, Runner& runner);

/// `rtlplan bridge` and `rtlplan sim-robot` (builds with Cyclone DDS).
void AddBridgeCommands(CLI::App& app, Runner& runner);

/// `rtlplan learn`, `rtlplan demos` and `rtlplan model import|eval`.
void AddLearnCommands(CLI::App& app, Runner& runner);

/// Parses the command line and runs the selected verb: its exit code, 2 for a
/// command line CLI11 refuses, 2 for an unexpected exception (printed).
int Main(CLI::App& app, Runner& runner, int argc, char** argv);

}  // namespace rtlplan::cli
