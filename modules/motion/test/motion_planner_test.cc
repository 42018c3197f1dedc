// Closed-loop tests of the motion planner with an ideal plant ẋ = ẋ_ref at 1 kHz.
#include "rtlplan/motion/motion_planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "rtlplan/testing/testing.h"

namespace rtlplan::motion {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDt = 1e-3;

// A wiping ellipse on the plane z = 0.3, period `period`.
ds::FourierCurve Ellipse(double cx, double period, int look_ahead = 0) {
  std::vector<Vec3> pts;
  for (int i = 0; i < 200; ++i) {
    const double phi = 2 * kPi * i / 200;
    pts.emplace_back(cx + 0.1 * std::cos(phi), 0.08 * std::sin(phi), 0.3);
  }
  return ds::FourierCurve::Fit(pts, period, {.harmonics = 3, .look_ahead = look_ahead});
}

double DistanceToReference(const ds::NominalMotion& m, const Vec3& x) {
  double best = 1e9;
  for (const Vec3& p : m.reference().position) best = std::min(best, (p - x).norm());
  return best;
}

TEST(MotionPlanner, TracksAPeriodicMotionAndRecoversFromPushesWithinTheBoard) {
  const ds::FourierCurve wipe = Ellipse(0.5, 6.0, 1);
  MotionConfig c;
  c.half_spaces.push_back({Vec3::UnitZ(), 0.29});  // stay above the board's surface
  MotionPlanner p(c);
  Vec3 x(0.63, 0.02, 0.33);
  p.SetNominal(&wipe, 0.0);
  MotionOutput out;
  double min_barrier = 1e9;
  for (int k = 0; k < 12000; ++k) {
    const double t = k * kDt;
    if (k == 6000) x += Vec3(0.03, -0.03, -0.008);  // a push, towards the board too
    ASSERT_NE(p.Step(x, t, out), StepStatus::kFallback) << "t=" << t;
    min_barrier = std::min(min_barrier, out.barrier);
    x += kDt * out.x_ref_dot;
    if (k == 5999 || k == 11999) {
      EXPECT_LT(DistanceToReference(wipe, x), 0.004) << "t=" << t;
    }
  }
  EXPECT_GE(min_barrier, -1e-6);
  EXPECT_EQ(p.counters().infeasible, 0u);
}

TEST(MotionPlannerProperty, ReachTasksMeetTheirDeadlines) {
  const testing::PropertyRun run(60);
  for (int i = 0; i < run.count(); ++i) {
    auto rng = run.rng(i);
    std::uniform_real_distribution<double> u(-0.3, 0.3), dist(0.1, 0.4), speed(0.1, 0.3);
    const Vec3 x0(0.5 + u(rng), u(rng), 0.3 + 0.5 * u(rng));
    Vec3 dir(u(rng), u(rng), u(rng));
    dir.normalize();
    ReachTask task;
    task.target = x0 + dist(rng) * dir;
    task.epsilon = 0.02;
    task.speed = speed(rng);
    MotionConfig c;
    MotionPlanner p(c);
    p.SetReach(task, x0, 0.0);
    Vec3 x = x0;
    MotionOutput out;
    double best = 1e9, min_b = 1e9;
    // From the speed, and at least the switch's blend.
    const double t_star = std::max(c.mixing_duration, (x0 - task.target).norm() / task.speed);
    for (int k = 0; k * kDt <= t_star + 1e-9; ++k) {
      ASSERT_NE(p.Step(x, k * kDt, out), StepStatus::kFallback)
          << run.Reproduce(i) << " k=" << k << " x0=" << x0.transpose()
          << " target=" << task.target.transpose() << " speed=" << task.speed
          << " B=" << out.stl_barrier;
      // The tube of the spec, (ε + γ(t)) around the target, is never left (the
      // barrier's own tube, tightened to ε/2, may be grazed when the speed limit binds).
      const double r = task.epsilon + p.Gamma(k * kDt);
      min_b = std::min(min_b, r * r - (x - task.target).squaredNorm());
      x += kDt * out.x_ref_dot;
      best = std::min(best, (x - task.target).norm());
    }
    EXPECT_NEAR(out.deadline, t_star, 1e-9);
    // Robustness of F[0,t*] |x - p| <= ε is ε - min distance: it must be >= 0.
    EXPECT_LE(best, task.epsilon + 1e-6) << run.Reproduce(i);
    EXPECT_GE(min_b, -1e-6) << run.Reproduce(i);
  }
}

TEST(MotionPlanner, KeepOutSphereHoldsAgainstTheNominalFlow) {
  const ds::FourierCurve wipe = Ellipse(0.5, 4.0);
  MotionConfig c;
  c.spheres.push_back({Vec3(0.6, 0.0, 0.3), 0.03});  // a hand on the path
  MotionPlanner p(c);
  Vec3 x = wipe.Position(1.0);
  p.SetNominal(&wipe, 0.0);
  MotionOutput out;
  double min_b = 1e9;
  int relaxed = 0;
  for (int k = 0; k < 8000; ++k) {
    const StepStatus s = p.Step(x, k * kDt, out);
    ASSERT_NE(s, StepStatus::kFallback);
    relaxed += s == StepStatus::kRelaxed;
    min_b = std::min(min_b, out.barrier);
    x += kDt * out.x_ref_dot;
  }
  EXPECT_GE(min_b, -1e-6);  // never inside the sphere
  EXPECT_GT(relaxed, 0);    // safety over stability: the CLF had to give way
}

TEST(MotionPlanner, SwitchesBlendTheCommandOverTheMixingTime) {
  const ds::FourierCurve left = Ellipse(0.4, 5.0), right = Ellipse(0.7, 3.0);
  auto max_jump = [&](double mixing) {
    MotionConfig c;
    c.mixing_duration = mixing;
    MotionPlanner p(c);
    Vec3 x = left.Position(0.0);
    p.SetNominal(&left, 0.0);
    MotionOutput out;
    Vec3 last = Vec3::Zero();
    double jump = 0;
    for (int k = 0; k < 4000; ++k) {
      if (k == 2000) p.SetNominal(&right, k * kDt);
      p.Step(x, k * kDt, out);
      if (k >= 2000 && k < 2100) jump = std::max(jump, (out.x_ref_dot - last).norm());
      last = out.x_ref_dot;
      x += kDt * out.x_ref_dot;
    }
    return jump;
  };
  const double blended = max_jump(0.67), abrupt = max_jump(0.0);
  EXPECT_LT(blended, 0.01);         // per 1 ms tick
  EXPECT_GT(abrupt, 10 * blended);  // without mixing the command jumps
}

TEST(MotionPlanner, GammaDerivativeMatchesFiniteDifferences) {
  MotionPlanner p(MotionConfig{});
  ReachTask task;
  task.target = Vec3(0.3, 0, 0);
  p.SetReach(task, Vec3::Zero(), 0.0);
  for (double t : {0.1, 0.5, 1.0, 1.4}) {
    const double h = 1e-6;
    EXPECT_NEAR(p.GammaDot(t), (p.Gamma(t + h) - p.Gamma(t - h)) / (2 * h), 1e-6) << t;
  }
  EXPECT_NEAR(p.Gamma(0.0), 0.3 - 0.5 * 0.05 + 0.05, 1e-12);
  EXPECT_EQ(p.Gamma(2.0), 0.0);  // t* = 0.3 / 0.2 = 1.5 s
}

TEST(MotionPlanner, BarrierGradientsMatchFiniteDifferences) {
  MotionConfig c;
  c.half_spaces.push_back({Vec3(0.2, -0.3, 1.0), 0.29});
  c.spheres.push_back({Vec3(0.6, 0.1, 0.3), 0.05});
  MotionPlanner p(c);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  FixedVector<double, kMaxBarriers> b, bp, bm;
  FixedVector<Vec3, kMaxBarriers> g, gp, gm;
  for (int trial = 0; trial < 20; ++trial) {
    const Vec3 x(0.5 + u(rng), u(rng), 0.3 + u(rng));
    ASSERT_EQ(p.Barriers(x, b, g), 2);
    for (int axis = 0; axis < 3; ++axis) {
      const double h = 1e-6;
      p.Barriers(x + h * Vec3::Unit(axis), bp, gp);
      p.Barriers(x - h * Vec3::Unit(axis), bm, gm);
      for (int i = 0; i < 2; ++i) EXPECT_NEAR(g[i][axis], (bp[i] - bm[i]) / (2 * h), 1e-7);
    }
  }
}

// With a linear γ too, and random pushes during a reach: the deadline is met.
TEST(MotionPlannerProperty, ReachWithLinearGammaAndPushes) {
  const testing::PropertyRun run(40);
  for (int i = 0; i < run.count(); ++i) {
    auto rng = run.rng(i);
    std::uniform_real_distribution<double> u(-0.2, 0.2);
    const Vec3 x0(0.5 + u(rng), u(rng), 0.35 + 0.25 * u(rng));
    ReachTask task;
    task.target = x0 + Vec3(0.25, 0.1 * u(rng), 0.05 * u(rng));
    task.epsilon = 0.02;
    task.speed = 0.15;
    task.linear = true;
    MotionPlanner p(MotionConfig{});
    p.SetReach(task, x0, 0.0);
    Vec3 x = x0;
    MotionOutput out;
    const double t_star = (x0 - task.target).norm() / task.speed;
    double best = 1e9;
    for (int k = 0; k * kDt <= t_star + 1e-9; ++k) {
      if (k == 400) x += Vec3(u(rng), u(rng), u(rng)) * 0.1;  // a push of up to 3.5 cm
      p.Step(x, k * kDt, out);
      x += kDt * out.x_ref_dot;
      best = std::min(best, (x - task.target).norm());
    }
    EXPECT_LE(best, task.epsilon + 1e-6) << run.Reproduce(i);
  }
}

// A reach whose target moves (a person's hand withdrawn or wandering at 10 cm/s): fed
// the target and its velocity every step, the planner never leaves the tube of radius
// ε + γ(t) around the moving target, and at t* it is inside the barrier's own tube,
// tightening·ε (10 mm). Without the target's velocity in the STL row the tool lags
// behind and ends 13-18 mm off on these draws.
TEST(MotionPlannerProperty, AMovingTargetIsReachedByItsDeadline) {
  const testing::PropertyRun run(40);
  for (int i = 0; i < run.count(); ++i) {
    auto rng = run.rng(i);
    std::uniform_real_distribution<double> u(-0.3, 0.3), dist(0.15, 0.35), speed(0.15, 0.3);
    const Vec3 x0(0.5 + u(rng), u(rng), 0.3 + 0.5 * u(rng));
    Vec3 dir(u(rng), u(rng), u(rng)), drift(u(rng), u(rng), u(rng));
    dir.normalize();
    drift = i % 2 == 0 ? -0.1 * dir : 0.1 * drift.normalized();  // away, or anywhere
    ReachTask task;
    const Vec3 c0 = x0 + dist(rng) * dir;
    task.target = c0;
    task.epsilon = 0.02;
    task.speed = speed(rng);
    MotionPlanner p(MotionConfig{});
    p.SetReach(task, x0, 0.0);
    Vec3 x = x0;
    MotionOutput out;
    double min_b = 1e9;
    const double t_star = (x0 - c0).norm() / task.speed;
    Vec3 c = c0;
    for (int k = 0; k * kDt <= t_star + 1e-9; ++k) {
      const double t = k * kDt;
      c = c0 + t * drift;
      p.UpdateReachTarget(c, drift);
      ASSERT_NE(p.Step(x, t, out), StepStatus::kFallback) << run.Reproduce(i) << " k=" << k;
      const double r = task.epsilon + p.Gamma(t);
      min_b = std::min(min_b, r * r - (x - c).squaredNorm());
      x += kDt * out.x_ref_dot;
    }
    EXPECT_LE((x - c).norm(), task.tightening * task.epsilon + 1e-6) << run.Reproduce(i);
    EXPECT_GE(min_b, -1e-6) << run.Reproduce(i);
    // Once reached, the settling pull moves with the target.
    for (int k = 0; k < 500; ++k) {
      const double t = t_star + k * kDt;
      c = c0 + t * drift;
      p.UpdateReachTarget(c, drift);
      p.Step(x, t, out);
      x += kDt * out.x_ref_dot;
    }
    EXPECT_LE((x - c).norm(), task.epsilon) << run.Reproduce(i);
  }
}

TEST(MotionPlanner, RejectsBadConfigurations) {
  MotionConfig c;
  c.alpha = 0;
  RTLPLAN_EXPECT_THROW_MESSAGE(MotionPlanner{c}, std::invalid_argument,
                               "condition 'config_.alpha > 0.0' failed (config_.alpha = 0)");
  MotionConfig many;
  many.spheres.resize(kMaxBarriers + 1);
  RTLPLAN_EXPECT_THROW_MESSAGE(MotionPlanner{many}, std::invalid_argument,
                               "(barriers = 9, kMaxBarriers = 8)");
}

}  // namespace
}  // namespace rtlplan::motion
