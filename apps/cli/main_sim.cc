// rtlplan-sim: the verbs of `rtlplan` that run the robot (run, serve, bridge, sim-robot), started
// by the `rtlplan` front end with the same command line.
#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{"rtlplan: reactive temporal-logic task planning and safe motion control"};
  app.name("rtlplan");
  app.set_version_flag("--version", "rtlplan 0.1.0");
  app.require_subcommand(1);
  rtlplan::cli::Runner runner;
  rtlplan::cli::AddRunCommand(app, runner);
  rtlplan::cli::AddServeCommand(app, runner);
#ifdef RTLPLAN_HAVE_DDS
  rtlplan::cli::AddBridgeCommands(app, runner);
#endif
  return rtlplan::cli::Main(app, runner, argc, argv);
}
