// A whole 60 s episode of each scenario (docs/architecture.md §8: kinematic plant >= 500x real
// time, MuJoCo >= 20x). Reported: wall time per episode and the real-time factor.
#include <benchmark/benchmark.h>

#include "rtlplan/runtime/runner.h"

namespace rtlplan::bench {
namespace {

void BM_Episode(benchmark::State& state, const char* file, const char* plant) {
  auto sc = runtime::LoadScenarioFile(std::string(RTLPLAN_SOURCE_DIR) + "/" + file);
  if (!sc.ok()) {
    state.SkipWithError("scenario did not load");
    return;
  }
  runtime::Scenario scenario = sc.value();
  scenario.plant = plant;
  const double budget = scenario.plant == "mujoco" ? 20 : 500;
  auto runner = runtime::Runner::Create(scenario);
  if (!runner.ok()) {
    state.SkipWithError("scenario did not build (no MuJoCo in this build?)");
    return;
  }
  double simulated = 0, wall = 0, tick = 0;
  for (auto _ : state) {
    const runtime::RunResult r = runner.value()->Run();
    simulated += r.duration;
    wall += r.wall_seconds;
    tick = r.timing.p50_us;
    benchmark::DoNotOptimize(r.min_barrier);
  }
  state.counters["real_time_factor"] = wall > 0 ? simulated / wall : 0;
  state.counters["budget_rtf"] = budget;
  state.counters["controller_tick_p50_us"] = tick;
  state.SetLabel(simulated / wall >= budget ? "within budget" : "OVER BUDGET");
}
BENCHMARK_CAPTURE(BM_Episode, whiteboard_60s_kinematic, "examples/whiteboard.yaml", "kinematic")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Episode, mannequin_60s_kinematic, "examples/mannequin.yaml", "kinematic")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Episode, kitchen_60s_kinematic, "examples/kitchen.yaml", "kinematic")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Episode, handover_60s_kinematic, "examples/handover.yaml", "kinematic")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Episode, cooking_60s_kinematic, "examples/cooking.yaml", "kinematic")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Episode, whiteboard_60s_mujoco, "examples/whiteboard.yaml", "mujoco")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Episode, mannequin_60s_mujoco, "examples/mannequin.yaml", "mujoco")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Episode, kitchen_60s_mujoco, "examples/kitchen.yaml", "mujoco")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Episode, handover_60s_mujoco, "examples/handover.yaml", "mujoco")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Episode, cooking_60s_mujoco, "examples/cooking.yaml", "mujoco")
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rtlplan::bench

BENCHMARK_MAIN();
