// Load an RTL spec, check it, and run the task planner as a 200 Hz loop would,
// reacting when the observations change.
#include <iostream>

#include "rtlplan/task/analysis.h"

using namespace rtlplan;

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : RTLPLAN_EXAMPLES_DIR "/hot_pan/hot_pan.yaml";
  const Result<spec::Spec> loaded = spec::LoadSpecFile(path);
  if (!loaded.ok()) {
    std::cerr << Render(loaded.diagnostics(), "");
    return 1;
  }
  const spec::Spec& spec = loaded.value();

  // Built once: the automaton and every per-observation table.
  task::Planner planner(task::PlannerConfigFromSpec(spec));
  const task::DeadlockReport report = task::AnalyzeDeadlocks(planner);
  std::cout << spec.task << ": " << planner.num_states() << " automaton states, "
            << (report.deadlock_free() ? "deadlock-free" : "can deadlock") << "\n";

  // The loop: read the observations, tick, run the behaviour. Here the pan is hot for
  // 3 ticks, then cools for 3, then is hot again.
  const task::Valuation timeline[] = {1, 1, 1, 0, 0, 0, 1, 1};
  for (const task::Valuation hot : timeline) {
    const task::Decision d = planner.Tick(hot, /*behaviour_complete=*/true);  // no allocation
    const std::string behaviour = d.behaviour < 0 ? "hold" : spec.behaviours[d.behaviour].name;
    std::cout << "hot=" << hot << " -> " << behaviour;
    if (d.replanned) std::cout << "   (" << planner.Explain().reason << ")";
    std::cout << "\n";
  }
  return 0;
}
