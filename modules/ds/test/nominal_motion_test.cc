#include "rtlplan/ds/nominal_motion.h"

#include <gtest/gtest.h>

#include "rtlplan/ds/motion_model.h"
#include "rtlplan/testing/testing.h"

#include <cmath>
#include <numbers>
#include <random>

namespace rtlplan::ds {
namespace {

constexpr double kPi = std::numbers::pi;

// A wiping-like closed path: an ellipse with a third harmonic, on the board plane z = 0.3.
Vec3 Path(double phi) {
  return {0.5 + 0.12 * std::cos(phi) + 0.02 * std::cos(3 * phi),
          0.1 * std::sin(phi) + 0.015 * std::sin(2 * phi), 0.3};
}

std::vector<Vec3> Samples(int n, double noise, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  // A normal distribution needs a positive deviation (libstdc++ asserts it): noise 0 is
  // the unit one scaled by 0.
  std::normal_distribution<double> d(0, 1);
  std::vector<Vec3> out;
  for (int i = 0; i < n; ++i)
    out.push_back(Path(2 * kPi * i / n) + noise * Vec3(d(rng), d(rng), d(rng)));
  return out;
}

TEST(LinearAttractor, PointsAtTheGoalAndSaturates) {
  const LinearAttractor a(Vec3(0.5, 0, 0.2), 2.0, 0.25);
  EXPECT_TRUE(a.Velocity(Vec3(0.5, 0, 0.2)).isZero());
  const Vec3 near = a.Velocity(Vec3(0.45, 0, 0.2));
  EXPECT_NEAR(near.x(), 0.1, 1e-12);
  EXPECT_NEAR(a.Velocity(Vec3(-1, 0, 0.2)).norm(), 0.25, 1e-12);
  EXPECT_FALSE(a.reference().periodic);
  RTLPLAN_EXPECT_THROW_MESSAGE(LinearAttractor(Vec3::Zero(), -1, 1), std::invalid_argument,
                               "condition 'gain > 0.0' failed (gain = -1)");
}

TEST(FourierCurve, FitsAClosedPathExactlyWithEnoughHarmonics) {
  FourierCurve::Options o;
  o.harmonics = 4;
  const std::vector<Vec3> pts = Samples(200, 0.0, 1);
  const FourierCurve c = FourierCurve::Fit(pts, 10.0, o);
  double worst = 0;
  for (int i = 0; i < 50; ++i) {
    const double phi = 2 * kPi * i / 50.0 + 0.01;
    worst = std::max(worst, (c.Position(phi) - Path(phi)).norm());
  }
  EXPECT_LT(worst, 1e-12);
  // The derivative against central differences.
  const double phi = 1.3, h = 1e-6;
  EXPECT_LT((c.Derivative(phi) - (c.Position(phi + h) - c.Position(phi - h)) / (2 * h)).norm(),
            1e-8);
}

// Many harmonics: the angle-addition recurrence stays accurate (against direct
// sin/cos of each harmonic), and the derivative matches central differences.
TEST(FourierCurve, HighHarmonicsAgreeWithDirectEvaluation) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.01, 0.01);
  const int h = 40;
  std::vector<Vec3> a(h + 1), b(h + 1, Vec3::Zero());
  for (int k = 0; k <= h; ++k) {
    a[k] = Vec3(u(rng), u(rng), u(rng));
    if (k > 0) b[k] = Vec3(u(rng), u(rng), u(rng));
  }
  const FourierCurve c(a, b, 8.0, FourierCurve::Options{});
  for (int i = 0; i < 64; ++i) {
    const double phi = 2 * kPi * i / 64.0 + 0.3;
    Vec3 direct = a[0];
    for (int k = 1; k <= h; ++k) direct += a[k] * std::cos(k * phi) + b[k] * std::sin(k * phi);
    EXPECT_LT((c.Position(phi) - direct).norm(), 1e-13) << phi;
    const double step = 1e-6;
    const Vec3 fd = (c.Position(phi + step) - c.Position(phi - step)) / (2 * step);
    EXPECT_LT((c.Derivative(phi) - fd).norm(), 1e-7) << phi;
  }
}

TEST(FourierCurve, FitsANoisyDemonstration) {
  FourierCurve::Options o;
  o.harmonics = 10;
  const FourierCurve c = FourierCurve::Fit(Samples(400, 0.002, 2), 14.8, o);
  double sq = 0;
  for (int i = 0; i < 400; ++i)
    sq += (c.Position(2 * kPi * i / 400) - Path(2 * kPi * i / 400)).squaredNorm();
  EXPECT_LT(std::sqrt(sq / 400), 0.0015);  // the fit averages the 2 mm noise out
  EXPECT_EQ(c.harmonics(), 10);
  EXPECT_TRUE(c.reference().periodic);
  EXPECT_EQ(c.reference().position.size(), 200u);
}

TEST(FourierCurve, OnTheCurveTheFieldIsTheTangentAtTheDemoSpeed) {
  FourierCurve::Options o;
  o.harmonics = 4;
  const FourierCurve c = FourierCurve::Fit(Samples(200, 0.0, 3), 10.0, o);
  for (double phi : {0.2, 1.7, 4.0}) {
    const Vec3 v = c.Velocity(c.Position(phi));
    EXPECT_LT((v - (2 * kPi / 10.0) * c.Derivative(phi)).norm(), 1e-6) << phi;
  }
}

// A stable limit cycle: pushed starts return to the curve, and the phase advances once
// per period.
TEST(FourierCurve, PerturbedStartsReturnToTheCurve) {
  FourierCurve::Options o;
  o.harmonics = 4;
  o.gain = 20;
  const FourierCurve c = FourierCurve::Fit(Samples(200, 0.0, 4), 5.0, o);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.03, 0.03);
  for (int trial = 0; trial < 8; ++trial) {
    Vec3 x = c.Position(0.7 * trial) + Vec3(u(rng), u(rng), u(rng));
    const double dt = 1e-3;
    const double start = c.ClosestPhase(x);
    double unwrapped = start, last = start;
    for (int k = 0; k < 5000; ++k) {  // one period
      x += dt * c.Velocity(x);
      const double phi = c.ClosestPhase(x);
      double d = std::remainder(phi - last, 2 * kPi);
      unwrapped += d;
      last = phi;
    }
    EXPECT_LT((x - c.Position(c.ClosestPhase(x))).norm(), 2e-4) << trial;
    EXPECT_NEAR(unwrapped - start, 2 * kPi, 0.25) << trial;  // one lap per period
  }
}

// A loop that nearly stops once a period (p = r₁ e^{iφ} + r₂ e^{2iφ}, r₂ = 0.48 r₁, with a
// 0.3 mm ripple at the 15th harmonic: its speed falls to a thirtieth near φ = π, where it
// turns sharply): every point of it lies nearest to its own phase, to 1e-9 rad. The
// search used to take three Newton steps from the grid point and stop where the bend made
// a step uphill (here 5e-6 rad short; on a fitted loop's slow, rippled start a fifth of a
// sample, which stalled the rollout there).
TEST(FourierCurve, EveryPointOfASlowStretchLiesNearestToItsOwnPhase) {
  std::vector<Vec3> a(16, Vec3::Zero()), b(16, Vec3::Zero());
  a[0] = Vec3(0.45, 0, 0.3);
  a[1] = Vec3(0.1, 0, 0);
  b[1] = Vec3(0, 0.1, 0);
  a[2] = Vec3(0.048, 0, 0);
  b[2] = Vec3(0, 0.048, 0);
  a[15] = Vec3(0, 0, 0.0003);
  b[15] = Vec3(0.0003, 0, 0);
  FourierCurve::Options o;
  o.harmonics = 15;
  const FourierCurve c(a, b, 10.0, o);
  EXPECT_GT(c.Derivative(0).norm(), 30 * c.Derivative(kPi).norm());
  double worst = 0;
  for (int j = 0; j < 4000; ++j) {
    const double phi = 2 * kPi * j / 4000;
    worst =
        std::max(worst, std::abs(std::remainder(c.ClosestPhase(c.Position(phi)) - phi, 2 * kPi)));
  }
  EXPECT_LT(worst, 1e-9);
  // A rollout through the slow stretch keeps the curve's time: after one period it is
  // where it started.
  const std::vector<Vec3> path =
      Rollout([&](const Vec3& x) { return c.Velocity(x); }, c.Position(2.0), 10.0 / 8000, 8000);
  EXPECT_LT((path.back() - c.Position(2.0)).norm(), 1e-4);
}

// The closest phase advances at exactly ω wherever the motion is: a start 2 cm inside
// or outside a bend converges onto the curve and, after one period, is back at the phase
// it started at. Without the tangential factor α the closest point of an inside start
// would run ahead (a circle of 10 cm: 20 % faster at 2 cm inside) while it converges.
TEST(FourierCurve, AStartOffTheCurveKeepsItsPhase) {
  const std::vector<Vec3> a = {Vec3(0.45, 0, 0.3), Vec3(0.1, 0, 0)};
  const std::vector<Vec3> b = {Vec3::Zero(), Vec3(0, 0.1, 0)};
  FourierCurve::Options o;
  o.harmonics = 1;
  o.gain = 2.0;  // slow convergence: most of the period off the curve
  const FourierCurve c(a, b, 4.0, o);
  for (const double offset : {-0.02, 0.02}) {
    const Vec3 start = c.Position(0.0) + offset * Vec3::UnitX();  // radially in or out
    const std::vector<Vec3> path =
        Rollout([&](const Vec3& x) { return c.Velocity(x); }, start, 4.0 / 4000, 4000);
    EXPECT_LT(std::abs(std::remainder(c.ClosestPhase(path.back()), 2 * kPi)), 1e-3) << offset;
    EXPECT_LT((path.back() - c.Position(0.0)).norm(), 0.02 * std::exp(-2.0 * 4.0) + 1e-4);
  }
}

// A stroke keeps the demonstration's time at every sample, from rest: its path eases in
// and out (as x ∝ u^1.5 with u = (1 − cos πs)/2, the pace growing fast from rest); rolled
// out from its start, the motion is at each sample when the stroke was. A repeated sample
// (the arm paused) is no resting place: the motion goes on past it.
TEST(StrokeMotion, KeepsTheDemonstrationsTimeFromRest) {
  std::vector<Vec3> points;
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    const double u = 0.5 - 0.5 * std::cos(kPi * i / (n - 1.0));
    points.emplace_back(0.3 + 0.8 * std::pow(u, 1.5), 0.1 * u, 0.2);
  }
  points[60] = points[59];
  const StrokeMotion stroke(points, 4.0, 20.0);
  const int k = 4;
  const std::vector<Vec3> path = Rollout([&](const Vec3& x) { return stroke.Velocity(x); },
                                         points[0], 4.0 / ((n - 1) * k), 2 * (n - 1) * k);
  // Within a few tenths of a millimetre of every sample but those either side of the pause
  // (which the motion runs through at two-thirds of their pace).
  double worst = 0;
  for (int i = 0; i < n; ++i)
    if (i < 58 || i > 61)
      worst = std::max(worst, (path[static_cast<std::size_t>(i * k)] - points[i]).norm());
  EXPECT_LT(worst, 5e-4);
  // At rest at its end, after twice its time.
  EXPECT_LT((path.back() - points.back()).norm(), 1e-4);
  EXPECT_LT(stroke.Velocity(points.back()).norm(), 1e-12);
}

}  // namespace
}  // namespace rtlplan::ds
