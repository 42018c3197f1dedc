// rtlplan-learn: the verbs of `rtlplan` that learn motions (learn, demos, model), started
// by the `rtlplan` front end with the same command line.
#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{"rtlplan: reactive temporal-logic task planning and safe motion control"};
  app.name("rtlplan");
  app.set_version_flag("--version", "rtlplan 0.1.0");
  app.require_subcommand(1);
  rtlplan::cli::Runner runner;
  rtlplan::cli::AddLearnCommands(app, runner);
  return rtlplan::cli::Main(app, runner, argc, argv);
}
