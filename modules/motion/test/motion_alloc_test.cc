#include <gtest/gtest.h>

#include <numbers>

#include "rtlplan/ds/motion_model.h"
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

// The most barriers the planner takes (a table, a person's limbs and hand, bodies),
// moving every step with their velocities, through nominal motion, a switch and a
// reach whose target moves too.
TEST(MotionPlanner, StepWithEightMovingBarriersDoesNotAllocate) {
  std::vector<Vec3> pts;
  for (int i = 0; i < 100; ++i) {
    const double phi = 2 * std::numbers::pi * i / 100;
    pts.emplace_back(0.5 + 0.1 * std::cos(phi), 0.1 * std::sin(phi), 0.3);
  }
  const ds::FourierCurve wipe = ds::FourierCurve::Fit(pts, 5.0, {.harmonics = 4});
  MotionConfig c;
  c.half_spaces.push_back({Vec3::UnitZ(), 0.29});
  c.half_spaces.push_back({-Vec3::UnitX(), -0.9});
  for (int i = 0; i < 3; ++i) c.spheres.push_back({Vec3(0.75, -0.2 + 0.2 * i, 0.3), 0.03});
  for (int i = 0; i < 3; ++i)
    c.capsules.push_back({Vec3(0.3, -0.5, 0.5 + 0.05 * i), Vec3(0.3, 0.5, 0.5 + 0.05 * i), 0.02});
  ASSERT_EQ(c.half_spaces.size() + c.spheres.size() + c.capsules.size(),
            static_cast<std::size_t>(kMaxBarriers));
  MotionPlanner p(c);
  p.SetNominal(&wipe, 0.0);
  Vec3 x(0.6, 0.05, 0.31);
  MotionOutput out;
  p.Step(x, 0.0, out);
  testing::AllocationGuard guard;
  const Vec3 drift(0.0, 0.05, 0.0);
  ReachTask task;
  task.target = Vec3(0.45, 0.0, 0.35);
  for (int k = 1; k < 4000; ++k) {
    const double t = k * 1e-3;
    for (int i = 0; i < 3; ++i) {
      p.UpdateSphere(i, {Vec3(0.75, -0.2 + 0.2 * i + t * drift.y(), 0.3), 0.03}, drift);
      Capsule cap = c.capsules[static_cast<std::size_t>(i)];
      cap.a += t * drift;
      cap.b += t * drift;
      p.UpdateCapsule(i, cap, drift);
    }
    p.UpdateHalfSpace(1, {-Vec3::UnitX(), -0.9 - 0.01 * t}, Vec3(0.01, 0, 0));
    if (k == 2000) p.SetReach(task, x, t);
    if (k > 2000) p.UpdateReachTarget(task.target + (t - 2.0) * drift, drift);
    p.Step(x, t, out);
    x += 1e-3 * out.x_ref_dot;
  }
  EXPECT_EQ(guard.count(), 0u);
  EXPECT_EQ(p.counters().infeasible, 0u);
}

// Full pose: a turning Fourier loop, a turning stroke, a 7 → 6 learned field, a reach with
// an orientation and the blends between them, stepped at a pose (x, q).
TEST(MotionPlanner, FullPoseStepDoesNotAllocate) {
  std::vector<double> phases;
  std::vector<Vec3> pts;
  std::vector<Quat> quats;
  for (int i = 0; i < 100; ++i) {
    const double phi = 2 * std::numbers::pi * i / 100;
    phases.push_back(phi);
    pts.emplace_back(0.5 + 0.1 * std::cos(phi), 0.1 * std::sin(phi), 0.3);
    quats.push_back(Quat(0, 1, 0, 0) * ExpMap(Vec3(0.5 * std::sin(phi), 0, 0)));
  }
  ds::FourierCurve::Options o;
  o.harmonics = 4;
  const ds::FourierCurve fit = ds::FourierCurve::FitPhased(phases, pts, 5.0, o);
  const ds::FourierCurve stir(fit.cosine_coefficients(), fit.sine_coefficients(), 5.0, o,
                              ds::FourierCurve::FitOrientation(phases, quats, 4, 5.0));
  const ds::StrokeMotion scoop(pts, quats, 5.0, 20.0, 5.0);
  std::vector<ds::Mlp::Layer> layers;
  for (const auto& [out_n, in_n] : {std::pair{64, 7}, {64, 64}, {64, 64}, {6, 64}}) {
    ds::Mlp::Layer l;
    l.weight = Eigen::MatrixXf::Constant(out_n, in_n, 0.01f);
    l.bias = Eigen::VectorXf::Constant(out_n, 0.01f);
    layers.push_back(std::move(l));
  }
  const ds::LearnedMotion learned(ds::Mlp(std::move(layers)), 5.0, pts[0], quats[0], {});
  ASSERT_TRUE(stir.full_pose() && scoop.full_pose() && learned.full_pose());
  MotionConfig c;
  c.half_spaces.push_back({Vec3::UnitZ(), 0.29});
  MotionPlanner p(c);
  p.SetNominal(&stir, 0.0);
  Vec3 x(0.6, 0.05, 0.31);
  Quat q(0, 1, 0, 0);
  MotionOutput out;
  p.Step(x, q, 0.0, out);
  ReachTask task;
  task.target = Vec3(0.45, 0.0, 0.35);
  task.orient = true;
  task.orientation = ExpMap(Vec3(0, 0.5, 0)) * q;
  testing::AllocationGuard guard;
  for (int k = 1; k < 4000; ++k) {
    const double t = k * 1e-3;
    if (k == 1000) p.SetNominal(&scoop, t);
    if (k == 2000) p.SetNominal(&learned, t);
    if (k == 3000) p.SetReach(task, x, q, t);
    p.Step(x, q, t, out);
    x += 1e-3 * out.x_ref_dot;
    q = (ExpMap(1e-3 * out.omega_ref) * q).normalized();
  }
  EXPECT_EQ(guard.count(), 0u);
  EXPECT_TRUE(out.omega_ref.allFinite());
}

}  // namespace
}  // namespace rtlplan::motion
