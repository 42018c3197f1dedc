// rtlplan: reactive temporal-logic planning and safe motion control.
//
// The front end: the verbs on formulas, automata and specs run here, linking only
// the light libraries, so that `rtlplan ltl print a` starts in milliseconds. The
// verbs that need the robot (run, serve: MuJoCo, the dashboard) and learning
// (learn, demos, model: libtorch) live in two helper programs next to this one, which the
// front hands the command line to unchanged (exec).
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string_view>

#include "commands.h"

namespace {

// The helper that runs `verb`, or nullptr when the front runs it itself.
const char* HelperFor(std::string_view verb) {
  if (verb == "run" || verb == "serve") return "rtlplan-sim";
  if (verb == "learn" || verb == "demos" || verb == "model") return "rtlplan-learn";
  return nullptr;
}

// Replaces this process with the helper from this program's own directory.
int ExecHelper(const char* helper, char** argv) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path path =
      (ec ? std::filesystem::path(argv[0]).parent_path() : self.parent_path()) / helper;
  execv(path.c_str(), argv);
  std::cerr << "rtlplan: error: cannot start " << path.string() << " (" << std::strerror(errno)
            << "); it is built and installed with rtlplan\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1) {
    if (const char* helper = HelperFor(argv[1])) return ExecHelper(helper, argv);
  }
  CLI::App app{"rtlplan: reactive temporal-logic task planning and safe motion control"};
  app.set_version_flag("--version", "rtlplan 0.1.0");
  app.require_subcommand(1);
  rtlplan::cli::Runner runner;
  rtlplan::cli::AddLtlCommand(app, runner);
  rtlplan::cli::AddTranslateCommand(app, runner);
  rtlplan::cli::AddSpecCommands(app, runner);
  // Listed for --help; selecting one execs its helper above.
  for (const auto& [verb, what] :
       {std::pair{"run", "run a scenario in closed loop: planner, motion, robot, world"},
        std::pair{"serve", "run a scenario live with the web dashboard"},
        std::pair{"learn",
                  "learn a nominal motion from demonstrations (.npy, .csv, .txt drawings)"},
        std::pair{"demos", "write synthetic human-like demonstrations as CSV"},
        std::pair{"model",
                  "import models trained elsewhere (an authors' .eqx), judge models on disk"}}) {
    app.add_subcommand(verb, what)->allow_extras()->prefix_command();
  }
  return rtlplan::cli::Main(app, runner, argc, argv);
}
