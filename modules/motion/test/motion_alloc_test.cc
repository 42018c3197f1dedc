#include <gtest/gtest.h>

#include <numbers>

#include "rtlplan/motion/motion_planner.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::motion {
namespace {

TEST(MotionPlanner, StepDoesNotAllocate) {
  std::vector<Vec3> pts;
  for (int i = 0; i < 100; ++i) {
    const double phi = 2 * std::numbers::pi * i / 100;
    pts.emplace_back(0.5 + 0.1 * std::cos(phi), 0.1 * std::sin(phi), 0.3);
  }
  const ds::FourierCurve wipe = ds::FourierCurve::Fit(pts, 5.0, {.harmonics = 4});
  MotionConfig c;
  c.half_spaces.push_back({Vec3::UnitZ(), 0.29});
  c.spheres.push_back({Vec3(0.6, 0, 0.3), 0.02});
  MotionPlanner p(c);
  p.SetNominal(&wipe, 0.0);
  Vec3 x(0.6, 0.05, 0.31);
  MotionOutput out;
  p.Step(x, 0.0, out);
  testing::AllocationGuard guard;
  for (int k = 1; k < 3000; ++k) {
    p.Step(x, k * 1e-3, out);
    x += 1e-3 * out.x_ref_dot;
  }
  EXPECT_EQ(guard.count(), 0u);
}

}  // namespace
}  // namespace rtlplan::motion
