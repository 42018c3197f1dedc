// libFuzzer target for spec files: any text loads or fails with located errors,
// never crashing or hanging; a loaded spec's grammar report and assumptions build,
// and `check` runs within small budgets: its automaton built (or refused with a
// located diagnostic) and the deadlock analysis run on it.
#include <cstdint>
#include <string_view>

#include "fuzz_util.h"
#include "rtlplan/spec/spec.h"
#include "rtlplan/task/analysis.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rtlplan;
  if (size > (1 << 18)) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const Result<spec::Spec> r = spec::LoadSpec(text, "fuzz.yaml");
  fuzz::CheckDiagnostics("spec_load_fuzzer", r.diagnostics(), r.ok(), "fuzz.yaml", text);
  if (!r.ok()) return 0;
  (void)spec::CheckGrammar(r.value());
  const task::Assumptions a(r.value());  // the loader refused what this would not take
  automata::TranslateOptions o;
  o.max_work = 500000;
  o.max_states = 500;
  Result<task::PlannerConfig> config = task::BuildPlannerConfig(r.value(), o);
  fuzz::CheckDiagnostics("spec_load_fuzzer", config.diagnostics(), config.ok(), "fuzz.yaml", text);
  if (!config.ok()) return 0;
  task::Planner planner(std::move(config).value());
  (void)task::AnalyzeDeadlocks(planner, a);
  return 0;
}
