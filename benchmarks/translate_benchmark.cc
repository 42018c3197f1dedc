// LTL -> Büchi translation (DESIGN §4: paper specs <= 50 ms; the issue asks for
// rand300 in under 1 s and the paper's specs in under 10 ms each).
#include "bench_util.h"
#include "rtlplan/automata/translate.h"
#include "rtlplan/logic/parser.h"

namespace rtlplan::bench {
namespace {

std::vector<logic::Formula> Formulas(const std::string& file) {
  const std::string text = ReadSource(file);
  return logic::ParseLines(text, file).formulas;
}

// One formula per call; budget in µs.
void BM_TranslateFormula(benchmark::State& state, const std::string& file, double budget_us) {
  const logic::Formula f = Formulas(file).at(0);
  std::size_t states = 0;
  TimePerCall(
      state,
      [&] {
        const automata::Automaton a = automata::Translate(f);
        states = a.num_states();
      },
      budget_us);
  state.counters["states"] = static_cast<double>(states);
}

// A whole file per call.
void BM_TranslateSet(benchmark::State& state, const std::string& file, double budget_us) {
  const std::vector<logic::Formula> formulas = Formulas(file);
  std::size_t states = 0;
  TimePerCall(
      state,
      [&] {
        states = 0;
        for (const logic::Formula& f : formulas) states += automata::Translate(f).num_states();
      },
      budget_us);
  state.counters["states"] = static_cast<double>(states);
  state.counters["formulas"] = static_cast<double>(formulas.size());
}

BENCHMARK_CAPTURE(BM_TranslateFormula, whiteboard_paper,
                  std::string("examples/specs/whiteboard_paper.ltl"), 10e3)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_TranslateFormula, mannequin_paper,
                  std::string("examples/specs/mannequin_paper.ltl"), 10e3)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_TranslateFormula, whiteboard_authors,
                  std::string("examples/specs/whiteboard_authors.ltl"), 50e3)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TranslateFormula, mannequin_authors,
                  std::string("examples/specs/mannequin_authors.ltl"), 50e3)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TranslateSet, dac55, std::string("benchmarks/ltl/dac55.ltl"), 1e6)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);
BENCHMARK_CAPTURE(BM_TranslateSet, rand300, std::string("benchmarks/ltl/rand300.ltl"), 1e6)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);

}  // namespace
}  // namespace rtlplan::bench

BENCHMARK_MAIN();
