// rtlplan: reactive temporal-logic planning and safe motion control.
#include <iostream>

#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{"rtlplan: reactive temporal-logic task planning and safe motion control"};
  app.set_version_flag("--version", "rtlplan 0.1.0");
  app.require_subcommand(1);
  rtlplan::cli::Runner runner;
  rtlplan::cli::AddLtlCommand(app, runner);
  rtlplan::cli::AddTranslateCommand(app, runner);
  rtlplan::cli::AddSpecCommands(app, runner);
  rtlplan::cli::AddLearnCommands(app, runner);
  rtlplan::cli::AddRunCommand(app, runner);
  rtlplan::cli::AddServeCommand(app, runner);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  rtlplan::cli::Streams streams{std::cout, std::cerr};
  try {
    return runner ? runner(streams) : 0;
  } catch (const std::exception& e) {
    std::cerr << "rtlplan: error: " << e.what() << "\n";
    return 2;
  }
}
