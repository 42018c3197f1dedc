// The QP solver on the six instance classes of docs/qp.md §3 (docs/architecture.md §8: one QP
// (8)/(9) <= 0.3 µs median, <= 1 µs p99). The instances are the closed-loop sets
// of docs/qp.md §3 regenerated from their seeds (modules/qp/test/qp_instances.h):
// 50 episodes of 200 consecutive 1 kHz ticks per set, so warm starts mean
// something. Timed: loading the tick's data into the solver plus solving.
#include <algorithm>
#include <random>
#include <type_traits>

#include "bench_util.h"
#include "qp_instances.h"
#include "rtlplan/qp/dense_qp.h"

namespace rtlplan::bench {
namespace {

// Each set is solved by a solver of its own capacity, as the motion planner does.
template <char kSet>
using QpFor = std::conditional_t<
    kSet == '0' || kSet == 'a', qp::DenseQp<3, 1>,
    std::conditional_t<kSet == 'b', qp::DenseQp<4, 2>,
                       std::conditional_t<kSet == 'c', qp::DenseQp<4, 7>, qp::DenseQp<7, 7>>>>;

template <char kSet>
void Run(benchmark::State& state, bool warm) {
  int redrawn = 0;
  const std::vector<qp::test::ClosedLoopInstance> instances =
      qp::test::ClosedLoopInstances(kSet, &redrawn);
  QpFor<kSet> q(instances[0].n, instances[0].m);
  q.warm_start = warm;
  std::size_t k = 0;
  std::uint64_t failures = 0, active = 0, box_active = 0, solves = 0;
  TimePerCall(
      state,
      [&] {
        const qp::test::ClosedLoopInstance& x = instances[k++ % instances.size()];
        x.LoadInto(q);
        failures += q.Solve() != qp::SolveStatus::kSolved;
        benchmark::DoNotOptimize(q.x);
        ++solves;
        active += static_cast<std::uint64_t>(q.num_active());
        for (int i = 0; i < q.num_active(); ++i) {
          if (q.active(i) >= q.num_rows()) {
            ++box_active;
            break;
          }
        }
      },
      0.3);
  state.counters["not_solved"] = static_cast<double>(failures);
  state.counters["active_mean"] = static_cast<double>(active) / static_cast<double>(solves);
  state.counters["box_active_frac"] = static_cast<double>(box_active) / static_cast<double>(solves);
  state.counters["episodes_redrawn"] = redrawn;
}

void BM_Qp(benchmark::State& state, char set, bool warm) {
  switch (set) {
    case '0':
      return Run<'0'>(state, warm);
    case 'a':
      return Run<'a'>(state, warm);
    case 'b':
      return Run<'b'>(state, warm);
    case 'c':
      return Run<'c'>(state, warm);
    case 'd':
      return Run<'d'>(state, warm);
    default:
      return Run<'e'>(state, warm);
  }
}

BENCHMARK_CAPTURE(BM_Qp, a0_cold, '0', false);
BENCHMARK_CAPTURE(BM_Qp, a_cold, 'a', false);
BENCHMARK_CAPTURE(BM_Qp, a0_warm, '0', true);
BENCHMARK_CAPTURE(BM_Qp, a_warm, 'a', true);
BENCHMARK_CAPTURE(BM_Qp, b_cold, 'b', false);
BENCHMARK_CAPTURE(BM_Qp, b_warm, 'b', true);
BENCHMARK_CAPTURE(BM_Qp, c_cold, 'c', false);
BENCHMARK_CAPTURE(BM_Qp, c_warm, 'c', true);
BENCHMARK_CAPTURE(BM_Qp, d_cold, 'd', false);
BENCHMARK_CAPTURE(BM_Qp, d_warm, 'd', true);
BENCHMARK_CAPTURE(BM_Qp, e_cold, 'e', false);
BENCHMARK_CAPTURE(BM_Qp, e_warm, 'e', true);

}  // namespace
}  // namespace rtlplan::bench

BENCHMARK_MAIN();
