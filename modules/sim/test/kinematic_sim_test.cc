// The kinematic plant: it tracks the commanded velocity with the tool held down,
// respects joint limits, is stopped by surfaces (reporting the contact force),
// and gives way to pushes.
#include "rtlplan/sim/kinematic_sim.h"

#include <gtest/gtest.h>

namespace rtlplan::sim {
namespace {

TEST(KinematicSim, TracksTheCommandWithTheToolHeldDown) {
  KinematicSim sim;
  const Vec3 x0 = sim.state().x;
  const Mat3 r0 = sim.state().rotation;
  const Vec3 v(0.1, -0.05, -0.08);
  for (int k = 0; k < 1000; ++k) sim.Step({v, Vec3::Zero()}, 1e-3);
  EXPECT_LT((sim.state().x - (x0 + v)).norm(), 1e-3);  // 1 s at v
  EXPECT_LT((sim.state().x_dot - v).norm(), 1e-3);
  EXPECT_LT((sim.state().rotation - r0).norm(), 1e-3);
  EXPECT_NEAR(sim.state().t, 1.0, 1e-9);
}

TEST(KinematicSim, SurfacesStopTheToolAndPushBack) {
  KinematicSim sim;
  const double floor = sim.state().x.z() - 0.05;
  Surface s;
  s.distance = [floor](const Vec3& x) { return x.z() - floor; };
  s.normal = [](const Vec3&) { return Vec3(Vec3::UnitZ()); };
  sim.SetSurfaces({s});
  for (int k = 0; k < 2000; ++k) sim.Step({Vec3(0.02, 0, -0.1), Vec3::Zero()}, 1e-3);
  EXPECT_NEAR(sim.state().x.z(), floor, 2e-3);  // on the surface, not through it
  EXPECT_EQ(sim.state().contact_surface, 0);
  EXPECT_NEAR(sim.state().contact_force.z(), 150.0 * 0.1, 0.5);  // λ₀ · 0.1 m/s
  EXPECT_NEAR(sim.state().x_dot.x(), 0.02, 1e-3);                // sliding along it
}

TEST(KinematicSim, PushesMoveTheToolAgainstTheDamping) {
  KinematicSim sim;
  const Vec3 x0 = sim.state().x;
  for (int k = 0; k < 500; ++k) sim.Step({Vec3::Zero(), Vec3(0, 30.0, 0)}, 1e-3);
  EXPECT_NEAR(sim.state().x.y() - x0.y(), 30.0 / 150.0 * 0.5, 2e-3);
}

TEST(KinematicSim, JointsStayWithinTheirLimits) {
  KinematicSim sim;
  const auto& l = sim.model().limits();
  bool hit = false;
  for (int k = 0; k < 6000; ++k) {
    sim.Step({Vec3(0.4, 0.3, 0.2), Vec3::Zero()}, 1e-3);  // far out of reach
    hit = hit || sim.state().at_joint_limit;
    for (int i = 0; i < 7; ++i) {
      ASSERT_GE(sim.state().q[i], l.q_min[i]);
      ASSERT_LE(sim.state().q[i], l.q_max[i]);
      ASSERT_LE(std::abs(sim.state().dq[i]), l.dq_max[i] + 1e-9);
    }
  }
  EXPECT_TRUE(sim.state().x.allFinite());
}

}  // namespace
}  // namespace rtlplan::sim
