// Task planner tick (docs/architecture.md §8: <= 1 µs median per tick, replan included; the
// authors' Python takes 9-23 ms per replan).
#include <stdexcept>

#include "bench_util.h"
#include "rtlplan/automata/translate.h"
#include "rtlplan/logic/parser.h"
#include "rtlplan/spec/spec.h"
#include "rtlplan/task/analysis.h"
#include "rtlplan/task/planner.h"

namespace rtlplan::bench {
namespace {

// The authors' formulas: a-e behaviours, w-z observations.
task::PlannerConfig AuthorsConfig(const std::string& file) {
  const std::string text = ReadSource(file);
  const logic::Formula f = logic::ParseLines(text, file).formulas.at(0);
  task::PlannerConfig c;
  c.automaton = automata::Translate(f);
  for (const char* b : {"a", "b", "c", "d", "e"}) c.controllable.push_back(c.automaton.ap_index(b));
  for (const char* o : {"w", "x", "y", "z"}) c.uncontrollable.push_back(c.automaton.ap_index(o));
  return c;
}

// A spec file's planner (what `rtlplan run` and the Python package build).
task::PlannerConfig SpecConfig(const std::string& file) {
  auto s = spec::LoadSpecFile(std::string(RTLPLAN_SOURCE_DIR) + "/" + file);
  if (!s.ok()) throw std::runtime_error(file + ": cannot load the spec");
  auto c = task::BuildPlannerConfig(s.value());
  if (!c.ok()) throw std::runtime_error(file + ": cannot build the planner");
  return std::move(c).value();
}

// σu changes every `period` ticks (period 1: every tick replans).
void BM_PlannerTick(benchmark::State& state, const std::string& file) {
  task::Planner p(file.ends_with(".yaml") ? SpecConfig(file) : AuthorsConfig(file));
  const int period = static_cast<int>(state.range(0));
  std::uint64_t k = 0;
  // The observations a session sees: eraser held (y), left or right, stains now and then.
  auto sigma = [&](std::uint64_t t) -> task::Valuation {
    const std::uint64_t phase = (t / period) % 6;
    static const task::Valuation seq[6] = {0b0101, 0b0110, 0b1101, 0b0101, 0b0100, 0b0110};
    return seq[phase];
  };
  std::uint64_t deadlocks = 0;
  TimePerCall(
      state,
      [&] {
        const task::Decision d = p.Tick(sigma(k++));
        deadlocks += d.status == task::PlanStatus::kDeadlock;
        benchmark::DoNotOptimize(d);
      },
      1.0);
  state.counters["states"] = p.num_states();
  state.counters["deadlock_ticks"] = static_cast<double>(deadlocks);
}

BENCHMARK_CAPTURE(BM_PlannerTick, whiteboard, std::string("examples/specs/whiteboard_authors.ltl"))
    ->Arg(1)
    ->Arg(200);
// The spec file, the same pattern over its observations in order: the C++ side of the
// Python package's planner.tick figure (benchmarks/python/bench_python.py).
BENCHMARK_CAPTURE(BM_PlannerTick, whiteboard_spec,
                  std::string("examples/whiteboard/whiteboard.yaml"))
    ->Arg(1)
    ->Arg(200);
BENCHMARK_CAPTURE(BM_PlannerTick, mannequin, std::string("examples/specs/mannequin_authors.ltl"))
    ->Arg(1)
    ->Arg(200);

}  // namespace
}  // namespace rtlplan::bench

BENCHMARK_MAIN();
