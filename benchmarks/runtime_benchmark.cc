// A whole 60 s episode of each scenario on the kinematic plant (DESIGN §4: >= 500x
// real time). Reported: wall time per episode and the real-time factor.
#include <benchmark/benchmark.h>

#include "rtlplan/runtime/runner.h"

namespace rtlplan::bench {
namespace {

void BM_Episode(benchmark::State& state, const char* file) {
  auto sc = runtime::LoadScenarioFile(std::string(RTLPLAN_SOURCE_DIR) + "/" + file);
  if (!sc.ok()) {
    state.SkipWithError("scenario did not load");
    return;
  }
  auto runner = runtime::Runner::Create(sc.value());
  if (!runner.ok()) {
    state.SkipWithError("scenario did not build");
    return;
  }
  double simulated = 0, wall = 0, tick = 0;
  for (auto _ : state) {
    const runtime::RunResult r = runner.value()->Run();
    simulated += r.duration;
    wall += r.wall_seconds;
    tick = r.tick_p50_us;
    benchmark::DoNotOptimize(r.min_barrier);
  }
  state.counters["real_time_factor"] = wall > 0 ? simulated / wall : 0;
  state.counters["budget_rtf"] = 500;
  state.counters["controller_tick_p50_us"] = tick;
  state.SetLabel(simulated / wall >= 500 ? "within budget" : "OVER BUDGET");
}
BENCHMARK_CAPTURE(BM_Episode, whiteboard_60s, "examples/whiteboard.yaml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Episode, mannequin_60s, "examples/mannequin.yaml")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rtlplan::bench

BENCHMARK_MAIN();
