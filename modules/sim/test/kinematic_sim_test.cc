// The kinematic plant: it tracks the commanded velocity holding the tool's orientation,
// turns the tool at a commanded angular velocity (its desired orientation never far
// ahead of the tool), respects joint limits, is
// stopped by surfaces (reporting the contact force), and gives way to pushes.
#include "rtlplan/sim/kinematic_sim.h"

#include <gtest/gtest.h>

#include <algorithm>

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
  EXPECT_EQ(sim.state().rotation_desired, r0);  // ω_ref = 0: R_d is the reset orientation
  EXPECT_NEAR(sim.state().t, 1.0, 1e-9);
}

// The angle between two orientations, rad.
double Angle(const Mat3& a, const Mat3& b) { return Eigen::AngleAxisd(a * b.transpose()).angle(); }

TEST(KinematicSim, FollowsTheCommandedAngularVelocity) {
  KinematicSim sim;
  const Vec3 x0 = sim.state().x;
  const Mat3 r0 = sim.state().rotation;
  PlantCommand turn;
  turn.omega_ref = Vec3(0.5, 0, 0);  // about the base x axis
  double worst_turning = 0, worst_after = 0, worst_drift = 0;
  for (int k = 0; k < 2000; ++k) {
    sim.Step(k < 1000 ? turn : PlantCommand{}, 1e-3);  // 1 s at 0.5 rad/s, then 1 s still
    const double e = Angle(sim.state().rotation, sim.state().rotation_desired);
    double& worst = k < 1000 ? worst_turning : worst_after;
    worst = std::max(worst, e);
    worst_drift = std::max(worst_drift, (sim.state().x - x0).norm());
  }
  const Mat3 want = Eigen::AngleAxisd(0.5, Vec3::UnitX()).toRotationMatrix() * r0;
  EXPECT_LT((sim.state().rotation_desired - want).norm(), 1e-9);  // R_d: exact integration
  // Measured: 4.7e-4 rad (the tool leads R_d by ω_ref dt), 3e-6 rad off 0.5 rad at the
  // end, the tool centre point within 0.14 mm.
  EXPECT_LT(worst_turning, 1e-3);
  EXPECT_LT(worst_after, 1e-3);
  EXPECT_NEAR(Angle(sim.state().rotation, r0), 0.5, 1e-4);
  EXPECT_LT(Angle(sim.state().rotation, want), 1e-4);
  EXPECT_LT(worst_drift, 1e-3);  // the tool centre point stays put (ẋ_ref = 0)
}

// Commanded faster than the joints can turn it, the tool lags: its desired orientation
// stays within kMaxLead (0.25 rad) of it instead of running on (past π the error would
// flip and turn the tool the wrong way), and the tool keeps turning the commanded way.
TEST(KinematicSim, TheDesiredOrientationNeverRunsFarAhead) {
  KinematicSim sim;
  const Mat3 r0 = sim.state().rotation;
  PlantCommand turn;
  turn.omega_ref = Vec3(0, 0, 30.0);  // rad/s about the base z axis: beyond the wrist's speed
  double lead = 0, turned = 0;
  for (int k = 0; k < 300; ++k) {
    sim.Step(turn, 1e-3);
    lead = std::max(lead, Angle(sim.state().rotation_desired, sim.state().rotation));
    const Eigen::AngleAxisd aa(sim.state().rotation * r0.transpose());
    if (k == 100) turned = aa.angle() * aa.axis().z();
  }
  EXPECT_GT(lead, 0.2);          // it did lag
  EXPECT_LE(lead, 0.25 + 1e-3);  // and no further
  EXPECT_GT(turned, 0.2);        // turning about +z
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
