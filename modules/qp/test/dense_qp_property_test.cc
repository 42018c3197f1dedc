// The QP solver against its optimality conditions and against brute-force
// enumeration of active sets, on random, degenerate and infeasible instances; warm
// starts against cold starts.
#include <gtest/gtest.h>

#include <iostream>

#include "qp_instances.h"
#include "qp_test_util.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::qp {
namespace {

using Qp = DenseQp<7, 7>;

// A random instance: n variables, m rows (one- or two-sided), some bounds; with
// probability, duplicated or opposite rows (degenerate) and impossible pairs.
void Randomize(Qp& q, std::mt19937_64& rng) {
  std::uniform_int_distribution<int> nd(1, 4), md(0, 4);
  const int n = nd(rng), m = md(rng);
  q.Resize(n, m);
  std::uniform_real_distribution<double> u(-1, 1), pos(0.2, 3);
  for (int j = 0; j < n; ++j) {
    q.h[j] = pos(rng);
    q.g[j] = rng() % 3 == 0 ? 0.0 : u(rng);
  }
  // Rows at least ~11 degrees apart from each other and from the axes (the QPs of the
  // motion planner are that well conditioned), except deliberate exact duplicates.
  auto well_apart = [&](int i) {
    const auto r = q.a.row(i).head(n);
    const double nr = r.norm();
    if (nr < 0.2) return false;
    if (n > 1 && r.cwiseAbs().maxCoeff() > 0.98 * nr) return false;
    for (int k = 0; k < i; ++k) {
      const auto o = q.a.row(k).head(n);
      if (std::abs(r.dot(o)) > 0.98 * nr * o.norm()) return false;
    }
    return true;
  };
  for (int i = 0; i < m; ++i) {
    for (int tries = 0; tries < 20; ++tries) {
      for (int j = 0; j < n; ++j) q.a(i, j) = u(rng);
      if (well_apart(i)) break;
    }
    if (i > 0 && rng() % 8 == 0)
      q.a.row(i) = q.a.row(i - 1) * (rng() % 2 ? 1.0 : -2.0);  // degenerate
    const double c = u(rng);
    switch (rng() % 3) {
      case 0:
        q.lo[i] = c;
        break;
      case 1:
        q.hi[i] = c;
        break;
      default:
        q.lo[i] = c - 0.3;
        q.hi[i] = c + (rng() % 10 == 0 ? -0.6 : 0.3);  // sometimes lo > hi: infeasible
    }
  }
  for (int j = 0; j < n; ++j) {
    if (rng() % 3 == 0) q.lb[j] = -pos(rng) * 0.5;
    if (rng() % 3 == 0) q.ub[j] = pos(rng) * 0.5;
  }
}

TEST(DenseQpProperty, AgreesWithKktAndBruteForce) {
  const testing::PropertyRun run(100000, 20000);  // fewer under the sanitizers (dev build)
  Qp q;
  int infeasible = 0, degenerate_active = 0, ill_conditioned = 0;
  for (int i = 0; i < run.count(); ++i) {
    auto rng = run.rng(i);
    Randomize(q, rng);
    q.warm_start = false;
    const SolveStatus st = q.Solve();
    const std::optional<Eigen::VectorXd> brute = test::BruteForce(q);
    ASSERT_NE(st, SolveStatus::kIterationLimit) << run.Reproduce(i);
    // Numerically ill-posed (nearly dependent active rows, multipliers beyond 1e4):
    // counted, not judged.
    if (st == SolveStatus::kSolved && test::Magnitude(q) > 1e4) {
      ++ill_conditioned;
      continue;
    }
    if (!brute) {
      ASSERT_EQ(st, SolveStatus::kInfeasible) << run.Reproduce(i) << "\n" << test::Describe(q);
      ++infeasible;
      continue;
    }
    ASSERT_EQ(st, SolveStatus::kSolved) << run.Reproduce(i) << "\n" << test::Describe(q);
    // Tolerances relative to the size of the answer: random instances can be
    // ill-conditioned (nearly dependent active rows, multipliers in the thousands).
    const double scale = test::Magnitude(q);
    ASSERT_LE((q.x.head(q.num_vars()) - *brute).cwiseAbs().maxCoeff(), 1e-9 * scale)
        << run.Reproduce(i) << "\n"
        << test::Describe(q);
    ASSERT_LE(test::KktResidual(q), 1e-9 * scale) << run.Reproduce(i) << "\n" << test::Describe(q);
    degenerate_active += q.num_active() >= 2;
  }
  // The generator must produce both kinds, or the test proves little.
  EXPECT_GT(infeasible, run.count() / 100);
  EXPECT_GT(degenerate_active, run.count() / 20);
  EXPECT_LT(ill_conditioned, run.count() / 200) << ill_conditioned << " ill-conditioned instances";
  std::cout << run.count() << " instances: " << infeasible << " infeasible, " << degenerate_active
            << " with >= 2 active constraints, " << ill_conditioned << " ill-conditioned skipped\n";
}

// Correlated instances, as ticks of a controller: warm starts give the cold answers.
TEST(DenseQpProperty, WarmStartGivesTheColdAnswer) {
  const testing::PropertyRun run(2000);
  Qp warm, cold;
  cold.warm_start = false;
  for (int i = 0; i < run.count(); ++i) {
    auto rng = run.rng(i);
    Randomize(warm, rng);
    std::normal_distribution<double> jitter(0, 0.02);
    for (int tick = 0; tick < 20; ++tick) {
      for (int r = 0; r < warm.num_rows(); ++r) {
        for (int j = 0; j < warm.num_vars(); ++j) warm.a(r, j) += jitter(rng);
      }
      cold = warm;
      cold.warm_start = false;
      const SolveStatus sw = warm.Solve(), sc = cold.Solve();
      // Numerically ill-posed (multipliers beyond 1e4, as in the test above): either
      // verdict is defensible, so the pair is not judged.
      if ((sw == SolveStatus::kSolved && test::Magnitude(warm) > 1e4) ||
          (sc == SolveStatus::kSolved && test::Magnitude(cold) > 1e4))
        continue;
      ASSERT_EQ(sw, sc) << run.Reproduce(i) << " tick " << tick << "\n" << test::Describe(cold);
      if (sw != SolveStatus::kSolved) continue;
      ASSERT_LE((warm.x - cold.x).head(warm.num_vars()).cwiseAbs().maxCoeff(),
                1e-9 * test::Magnitude(cold))
          << run.Reproduce(i) << " tick " << tick;
    }
  }
}

// More rows than variables, many through one point: full working sets (n active)
// with more constraints violated by round-off are common. (A round-off step once
// added an (n+1)-th constraint to a full working set; the closed-loop random
// schedules of the runtime's integration tests found it.)
TEST(DenseQpProperty, MoreRowsThanVariables) {
  const testing::PropertyRun run(20000);
  DenseQp<3, 7> q;
  int full = 0;
  for (int i = 0; i < run.count(); ++i) {
    auto rng = run.rng(i);
    std::uniform_real_distribution<double> u(-1, 1);
    const int n = 2 + static_cast<int>(rng() % 2), m = 5 + static_cast<int>(rng() % 3);
    q.Resize(n, m);
    Eigen::Vector3d p(u(rng), u(rng), u(rng));
    for (int j = 0; j < n; ++j) {
      q.h[j] = 1.0 + u(rng) * 0.5;
      q.g[j] = 2.0 * u(rng);
    }
    for (int r = 0; r < m; ++r) {
      for (int j = 0; j < n; ++j) q.a(r, j) = u(rng);
      // Every row passes (almost) through p: they meet in a corner.
      q.lo[r] = q.a.row(r).head(n).dot(p.head(n)) - (rng() % 2 ? 0.0 : 1e-13 * u(rng));
    }
    q.warm_start = rng() % 2 == 0;
    const SolveStatus st = q.Solve();
    ASSERT_LE(q.num_active(), n) << run.Reproduce(i);
    if (st != SolveStatus::kSolved || test::Magnitude(q) > 1e4) continue;
    ASSERT_LE(test::KktResidual(q), 1e-8 * test::Magnitude(q)) << run.Reproduce(i) << "\n"
                                                               << test::Describe(q);
    full += q.num_active() == n;
  }
  EXPECT_GT(full, run.count() / 10);
}

// The closed-loop sets of docs/qp.md §3 (the benchmark's instances): every
// instance solved, optimal to 1e-9, and the warm-started answer equal to the cold.
TEST(DenseQpProperty, ClosedLoopSetsAreSolvedExactly) {
  for (const char set : {'0', 'a', 'b', 'c', 'd', 'e'}) {
    const std::vector<test::ClosedLoopInstance> instances = test::ClosedLoopInstances(set);
    ASSERT_EQ(instances.size(), 10000u);
    Qp warm(instances[0].n, instances[0].m), cold(instances[0].n, instances[0].m);
    cold.warm_start = false;
    double worst_kkt = 0, worst_gap = 0;
    int most_active = 0;
    for (std::size_t i = 0; i < instances.size(); ++i) {
      instances[i].LoadInto(warm);
      instances[i].LoadInto(cold);
      ASSERT_EQ(warm.Solve(), SolveStatus::kSolved) << test::InstanceSetName(set) << " " << i;
      ASSERT_EQ(cold.Solve(), SolveStatus::kSolved) << test::InstanceSetName(set) << " " << i;
      worst_kkt = std::max(worst_kkt, test::KktResidual(cold));
      worst_gap = std::max(worst_gap, (warm.x - cold.x).cwiseAbs().maxCoeff());
      most_active = std::max(most_active, cold.num_active());
    }
    EXPECT_LE(worst_kkt, 1e-9) << test::InstanceSetName(set);
    EXPECT_LE(worst_gap, 1e-9) << test::InstanceSetName(set);
    // The sets must exercise the solver: several constraints active at once.
    EXPECT_GE(most_active, set == '0' ? 1 : 2) << test::InstanceSetName(set);
    std::cout << "set (" << test::InstanceSetName(set) << "): KKT residual " << worst_kkt
              << ", warm-cold gap " << worst_gap << ", up to " << most_active << " active\n";
  }
}

}  // namespace
}  // namespace rtlplan::qp
