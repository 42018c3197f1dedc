// Start-up of the `rtlplan` command (its budget: the verbs that need neither libtorch
// nor MuJoCo start in at most 20 ms): wall time of whole processes, spawned and
// waited for, per command line.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cstdlib>

#include "bench_util.h"

extern char** environ;

namespace rtlplan::bench {
namespace {

// Runs `rtlplan ARGS...` with output to /dev/null; its exit status.
int Spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  std::string program = RTLPLAN_CLI;
  argv.push_back(program.data());
  std::vector<std::string> copy = args;
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -1;
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void BM_Start(benchmark::State& state, std::vector<std::string> args, double budget_us) {
  int status = 0;
  TimePerCall(
      state, [&] { status = Spawn(args); }, budget_us);
  state.counters["exit"] = status;
}

BENCHMARK_CAPTURE(BM_Start, ltl_print, std::vector<std::string>{"ltl", "print", "a U b"}, 20e3)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(30);
BENCHMARK_CAPTURE(BM_Start, translate_hot_pan,
                  std::vector<std::string>{"translate", "--stats",
                                           "G(hot -> stir) & G(!hot -> F press)"},
                  20e3)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(30);
BENCHMARK_CAPTURE(BM_Start, check_hot_pan,
                  std::vector<std::string>{"check",
                                           RTLPLAN_SOURCE_DIR "/examples/hot_pan/hot_pan.yaml"},
                  20e3)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(30);
// The heavy verbs, for comparison: their helpers load MuJoCo and libtorch.
BENCHMARK_CAPTURE(BM_Start, run_help, std::vector<std::string>{"run", "--help"}, 0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);
BENCHMARK_CAPTURE(BM_Start, learn_help, std::vector<std::string>{"learn", "--help"}, 0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);

}  // namespace
}  // namespace rtlplan::bench

BENCHMARK_MAIN();
