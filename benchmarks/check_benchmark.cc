// The static deadlock analysis behind `rtlplan check` (its budget: at most 1 s for 16
// observations on automata of up to 60 states), from a built planner: the valuation
// classes are part of the planner's construction, timed separately.
#include "bench_util.h"
#include "rtlplan/spec/spec.h"
#include "rtlplan/task/analysis.h"

namespace rtlplan::bench {
namespace {

spec::Spec LoadSpec(const std::string& file) {
  Result<spec::Spec> s = spec::LoadSpec(ReadSource(file), file);
  if (!s.ok()) throw std::runtime_error(Render(s.diagnostics(), ""));
  return s.value();
}

// Planner construction: translation not included (the automaton is built once).
void BM_PlannerConstruction(benchmark::State& state, const std::string& file) {
  const spec::Spec s = LoadSpec(file);
  const task::PlannerConfig config = task::PlannerConfigFromSpec(s);
  std::uint32_t classes = 0;
  TimePerCall(
      state,
      [&] {
        task::Planner p(config);
        classes = p.num_classes();
      },
      0);
  state.counters["states"] = config.automaton.num_states();
  state.counters["classes"] = classes;
}

// The analysis: every planner run state under every class of valuations.
void BM_AnalyzeDeadlocks(benchmark::State& state, const std::string& file, double budget_us) {
  const spec::Spec s = LoadSpec(file);
  const task::Planner p(task::PlannerConfigFromSpec(s));
  const task::Assumptions assume(s);
  task::DeadlockReport r;
  TimePerCall(
      state, [&] { r = task::AnalyzeDeadlocks(p, assume); }, budget_us);
  state.counters["states"] = p.num_states();
  state.counters["run_states"] = static_cast<double>(r.configurations);
  state.counters["holds"] = r.deadlock_free() ? 1 : 0;
  int relevant = 0;
  for (std::size_t i = 0; i < s.observations.size(); ++i) relevant += (r.relevant >> i) & 1;
  state.counters["observations"] = relevant;
}

BENCHMARK_CAPTURE(BM_PlannerConstruction, sixteen_observations,
                  std::string("benchmarks/specs/sixteen_observations.yaml"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AnalyzeDeadlocks, sixteen_observations,
                  std::string("benchmarks/specs/sixteen_observations.yaml"), 1e6)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AnalyzeDeadlocks, whiteboard,
                  std::string("examples/whiteboard/whiteboard.yaml"), 1e6)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AnalyzeDeadlocks, mannequin, std::string("examples/mannequin/mannequin.yaml"),
                  1e6)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_AnalyzeDeadlocks, hot_pan, std::string("examples/hot_pan/hot_pan.yaml"), 1e6)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rtlplan::bench

BENCHMARK_MAIN();
