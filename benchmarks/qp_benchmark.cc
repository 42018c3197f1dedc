// The QP solver on the six instance classes of reference/qp.md (DESIGN §4: one QP
// (8)/(9) <= 0.3 µs median, <= 1 µs p99). Instances come from a seeded generator
// in the same shapes: 50 episodes of 200 correlated ticks per class (geometry
// drifting slowly, as a controller's QPs do), so warm starts mean something.
#include <algorithm>
#include <random>

#include "bench_util.h"
#include "rtlplan/qp/dense_qp.h"

namespace rtlplan::bench {
namespace {

using Qp = qp::DenseQp<7, 7>;

struct Instance {
  int n = 0, m = 0;
  Eigen::Matrix<double, 7, 1> h, lb, ub;
  Eigen::Matrix<double, 7, 7> a;
  Eigen::Matrix<double, 7, 1> lo, hi;
};

// Class (a0)/(a): QP (9), v in R^3, one CBF row aᵀv >= b (+ box |v_i| <= vmax).
// Class (b): QP (8), (v, η), CBF row and relaxed CLF row, λ = 10.
// Class (c): (b) + 5 half-space CBFs.  (d): 6-D (8), 7 rows.  (e): (d) + box.
std::vector<Instance> Generate(char cls, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> drift(0, 0.01);
  std::vector<Instance> out;
  const int n = cls == 'd' || cls == 'e' ? 7 : (cls == 'b' || cls == 'c' ? 4 : 3);
  const int m = cls == '0' || cls == 'a' ? 1 : cls == 'b' ? 2 : 7;
  for (int episode = 0; episode < 50; ++episode) {
    Instance base;
    base.n = n;
    base.m = m;
    base.h.setConstant(2.0);
    if (n == 4 || n == 7) base.h[n - 1] = 2.0 * 10.0;  // λ η²
    base.lb.setConstant(-qp::kInf);
    base.ub.setConstant(qp::kInf);
    base.a.setZero();
    base.lo.setConstant(-qp::kInf);
    base.hi.setConstant(qp::kInf);
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < n; ++j) base.a(i, j) = (n > 3 && j == n - 1) ? 0.0 : u(rng);
    }
    const int clf = (n == 4 || n == 7) ? 1 : -1;  // the CLF row: ... - η <= c
    if (clf >= 0) base.a(clf, n - 1) = -1.0;
    // A point every tick's constraints admit (the reference sets drop infeasible
    // episodes; these are feasible by construction), drifting too.
    Eigen::Matrix<double, 7, 1> feasible = Eigen::Matrix<double, 7, 1>::Zero();
    for (int j = 0; j < n; ++j) feasible[j] = 0.08 * u(rng);
    if (n == 4 || n == 7) feasible[n - 1] = 0.0;
    for (int tick = 0; tick < 200; ++tick) {
      Instance x = base;
      for (int j = 0; j < n; ++j)
        feasible[j] = std::clamp(feasible[j] + 0.2 * drift(rng), -0.1, 0.1);
      for (int i = 0; i < m; ++i) {
        const int velocity_columns = clf >= 0 ? n - 1 : n;  // η appears in the CLF row only
        for (int j = 0; j < velocity_columns; ++j) base.a(i, j) += drift(rng);
        x.a.row(i) = base.a.row(i);
        if (i == clf) {
          x.hi[i] = -0.2 + 0.1 * std::sin(0.05 * tick);  // the CLF wants progress
        } else {
          // Barriers push back: tight at the feasible point or a little loose.
          x.lo[i] =
              x.a.row(i).head(n).dot(feasible.head(n)) - 0.03 * (1 + std::sin(0.03 * tick + i));
        }
      }
      if (cls == 'a') {
        x.lb.head(3).setConstant(-0.4);
        x.ub.head(3).setConstant(0.4);
      }
      if (cls == 'e') {
        x.lb.head(3).setConstant(-0.12);
        x.ub.head(3).setConstant(0.12);
        x.lb.segment(3, 3).setConstant(-0.4);
        x.ub.segment(3, 3).setConstant(0.4);
      }
      out.push_back(x);
    }
  }
  return out;
}

void BM_Qp(benchmark::State& state, char cls, bool warm) {
  const std::vector<Instance> instances = Generate(cls, 1000 + static_cast<std::uint64_t>(cls));
  Qp q(instances[0].n, instances[0].m);
  q.warm_start = warm;
  std::size_t k = 0;
  std::uint64_t failures = 0;
  TimePerCall(
      state,
      [&] {
        const Instance& x = instances[k++ % instances.size()];
        q.h = x.h;
        q.a = x.a;
        q.lo = x.lo;
        q.hi = x.hi;
        q.lb = x.lb;
        q.ub = x.ub;
        failures += q.Solve() != qp::SolveStatus::kSolved;
        benchmark::DoNotOptimize(q.x);
      },
      0.3);
  state.counters["not_solved"] = static_cast<double>(failures);
}

BENCHMARK_CAPTURE(BM_Qp, a0_cold, '0', false);
BENCHMARK_CAPTURE(BM_Qp, a_cold, 'a', false);
BENCHMARK_CAPTURE(BM_Qp, b_cold, 'b', false);
BENCHMARK_CAPTURE(BM_Qp, c_cold, 'c', false);
BENCHMARK_CAPTURE(BM_Qp, c_warm, 'c', true);
BENCHMARK_CAPTURE(BM_Qp, d_cold, 'd', false);
BENCHMARK_CAPTURE(BM_Qp, d_warm, 'd', true);
BENCHMARK_CAPTURE(BM_Qp, e_cold, 'e', false);
BENCHMARK_CAPTURE(BM_Qp, e_warm, 'e', true);

}  // namespace
}  // namespace rtlplan::bench

BENCHMARK_MAIN();
