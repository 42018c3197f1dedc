// rtlplan: reactive temporal-logic planning and safe motion control.
//
// The front end: the verbs on formulas, automata and specs run here, linking only
// the light libraries, so that `rtlplan ltl print a` starts in milliseconds. The
// verbs that need the robot (run, serve: MuJoCo, the dashboard) and learning
// (learn, demos, model: libtorch) live in two helper programs next to this one, which the
// front hands the command line to unchanged (exec).
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <string_view>
#include <vector>

#include "commands.h"

namespace {

// The helper that runs `verb`, or nullptr when the front runs it itself.
const char* HelperFor(std::string_view verb) {
  if (verb == "run" || verb == "serve" || verb == "bridge" || verb == "sim-robot")
    return "rtlplan-sim";
  if (verb == "learn" || verb == "demos" || verb == "model") return "rtlplan-learn";
  return nullptr;
}

// The verbs written in Python (the package rtlplan): sweeps on Dask, falsification.
bool InPython(std::string_view verb) { return verb == "sweep" || verb == "falsify"; }

// Replaces this process with `python3 -m rtlplan VERB ...`, the package found
// beside this program: in a build tree (<build>/python) or where it was installed.
int ExecPython(char** argv, int argc) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path dir =
      ec ? std::filesystem::path(argv[0]).parent_path() : self.parent_path();
  std::string found;
  for (const std::filesystem::path& p :
       {dir / ".." / ".." / "python", dir / ".." / RTLPLAN_PYTHON_INSTALL_DIR}) {
    if (std::filesystem::exists(p / "rtlplan" / "sweeps.py", ec)) {
      found = std::filesystem::weakly_canonical(p, ec).string();
      break;
    }
  }
  if (found.empty()) {
    std::cerr << "rtlplan: error: '" << argv[1]
              << "' needs the Python package rtlplan, found neither in this build nor where "
                 "rtlplan is installed (configure with python3-dev and pybind11-dev)\n";
    return 2;
  }
  const char* old = std::getenv("PYTHONPATH");
  const std::string path = found + (old != nullptr && *old != '\0' ? ":" + std::string(old) : "");
  setenv("PYTHONPATH", path.c_str(), 1);
  const char* python = std::getenv("RTLPLAN_PYTHON");
  if (python == nullptr || *python == '\0') python = RTLPLAN_PYTHON_EXECUTABLE;
  std::vector<char*> args;
  std::string m = "-m", module = "rtlplan", interpreter = python;
  args.push_back(interpreter.data());
  args.push_back(m.data());
  args.push_back(module.data());
  for (int i = 1; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  execvp(python, args.data());
  std::cerr << "rtlplan: error: cannot start " << python << " (" << std::strerror(errno)
            << "); set RTLPLAN_PYTHON to a python3 with numpy, yaml and distributed\n";
  return 2;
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
    if (InPython(argv[1])) return ExecPython(argv, argc);
  }
  // Spot's tools take --stats=FORMAT; here --stats alone is a flag, so the '=' form is
  // handed on as --stats-format FORMAT (translate).
  std::vector<std::string> words(argv, argv + argc);
  std::vector<char*> args;
  if (argc > 1 && std::string_view(argv[1]) == "translate") {
    std::vector<std::string> rewritten;
    for (const std::string& w : words) {
      if (w.rfind("--stats=", 0) == 0) {
        rewritten.push_back("--stats-format");
        rewritten.push_back(w.substr(8));
      } else {
        rewritten.push_back(w);
      }
    }
    words = std::move(rewritten);
  }
  for (std::string& w : words) args.push_back(w.data());
  args.push_back(nullptr);
  argc = static_cast<int>(words.size());
  argv = args.data();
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
        std::pair{"bridge", "run a scenario's planners against a robot over DDS, as a ROS 2 peer"},
        std::pair{"sim-robot", "a simulated robot behind the bridge's DDS topics (--dds)"},
        std::pair{"learn",
                  "learn a nominal motion from demonstrations (.npy, .csv, .txt drawings)"},
        std::pair{"demos", "write synthetic human-like demonstrations as CSV"},
        std::pair{"model",
                  "import models trained elsewhere (an authors' .eqx), judge models on disk"},
        std::pair{"sweep",
                  "run a sweep file's runs on Dask into SQLite; 'sweep report' its statistics"},
        std::pair{"falsify", "search a sweep's parameters for the worst case of a verdict"}}) {
    app.add_subcommand(verb, what)->allow_extras()->prefix_command();
  }
  return rtlplan::cli::Main(app, runner, argc, argv);
}
