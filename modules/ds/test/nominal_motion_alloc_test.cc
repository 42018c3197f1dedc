#include <gtest/gtest.h>

#include <numbers>

#include "ds_test_util.h"
#include "rtlplan/ds/motion_model.h"
#include "rtlplan/ds/nominal_motion.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::ds {
namespace {

TEST(NominalMotion, VelocityDoesNotAllocate) {
  std::vector<Vec3> pts;
  for (int i = 0; i < 100; ++i) {
    const double phi = 2 * std::numbers::pi * i / 100;
    pts.emplace_back(0.5 + 0.1 * std::cos(phi), 0.1 * std::sin(phi), 0.3);
  }
  const FourierCurve c = FourierCurve::Fit(pts, 8.0, {.harmonics = 5});
  const LinearAttractor a(Vec3(0.4, 0, 0.3), 1.0, 0.2);
  std::vector<Vec3> line;
  for (int i = 0; i < 200; ++i) line.emplace_back(0.4, -0.2 + 0.002 * i, 0.3);
  const StrokeMotion stroke(line, 3.0, 20.0, 2);
  const NominalMotion* motions[] = {&c, &a, &stroke};
  Vec3 x(0.55, 0.02, 0.31), acc = Vec3::Zero();
  testing::AllocationGuard guard;
  for (int k = 0; k < 1000; ++k) {
    for (const NominalMotion* m : motions) acc += m->Velocity(x + 1e-4 * k * Vec3::UnitX());
  }
  EXPECT_EQ(guard.count(), 0u);
  EXPECT_TRUE(acc.allFinite());
}

TEST(NominalMotion, FullPoseTwistDoesNotAllocate) {
  std::vector<double> phases;
  std::vector<Vec3> pts;
  std::vector<Quat> quats;
  for (int i = 0; i < 100; ++i) {
    phases.push_back(2 * std::numbers::pi * i / 100);
    pts.emplace_back(0.5 + 0.1 * std::cos(phases.back()), 0.1 * std::sin(phases.back()), 0.3);
    quats.push_back(Quat(0, 1, 0, 0) * ExpMap(Vec3(0.4 * std::sin(phases.back()), 0, 0)));
  }
  FourierCurve::Options o;
  o.harmonics = 5;
  const FourierCurve fit = FourierCurve::FitPhased(phases, pts, 8.0, o);
  const FourierCurve c(fit.cosine_coefficients(), fit.sine_coefficients(), 8.0, o,
                       FourierCurve::FitOrientation(phases, quats, 5, 5.0));
  const StrokeMotion stroke(pts, quats, 3.0, 20.0, 5.0, 2);
  const LearnedMotion learned(test::RandomMlp({7, 64, 64, 64, 6}, 3), 4.0, pts[0], quats[0], {});
  const NominalMotion* motions[] = {&c, &stroke, &learned};
  Vec3 x(0.55, 0.02, 0.31), acc = Vec3::Zero();
  testing::AllocationGuard guard;
  for (int k = 0; k < 1000; ++k) {
    for (const NominalMotion* m : motions) {
      Vec3 v, w;
      m->Twist(x + 1e-4 * k * Vec3::UnitX(), ExpMap(Vec3(1e-3 * k, 0, 0)) * quats[0], v, w);
      acc += v + w;
    }
  }
  EXPECT_EQ(guard.count(), 0u);
  EXPECT_TRUE(acc.allFinite());
}

}  // namespace
}  // namespace rtlplan::ds

namespace rtlplan::ds {
namespace {

TEST(Mlp, EvaluateDoesNotAllocate) {
  const Mlp fixed = test::RandomMlp({3, 64, 64, 64, 3}, 1);
  const Mlp general = test::RandomMlp({3, 32, 32, 3}, 2);
  const LearnedMotion motion(fixed, 10.0, Vec3(0.5, 0.0, 0.2), {});
  Vec3 acc = Vec3::Zero();
  testing::AllocationGuard guard;
  for (int k = 0; k < 1000; ++k) {
    const Vec3 x(0.5 + 1e-4 * k, 0.01, 0.2);
    acc += fixed.Evaluate3(x) + general.Evaluate3(x) + motion.Velocity(x);
  }
  EXPECT_EQ(guard.count(), 0u);
  EXPECT_TRUE(acc.allFinite());
}

}  // namespace
}  // namespace rtlplan::ds
