// The MuJoCo plant (skipped without MuJoCo): our MJCF's kinematics agree with the
// DH model, the arm holds still under the controller, tracks a velocity, presses
// on the board with a steady force, and turns the tool at a commanded ω_ref.
#include "rtlplan/sim/mujoco_sim.h"

#include "rtlplan/sim/scene_world.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

#include "rtlplan/testing/testing.h"

#include <random>

#include "rtlplan/sim/kinematic_sim.h"

namespace rtlplan::sim {
namespace {

TEST(MujocoSim, MjcfKinematicsAgreeWithTheDhModel) {
  auto world = MakeSceneWorld(test::BoardScene());
  const std::string xml = MakeMjcf(*world);
  EXPECT_NE(xml.find("cone=\"elliptic\""), std::string::npos);
  EXPECT_NE(xml.find("solimp=\"0.01 0.95 0.001\""), std::string::npos);
  if (!MujocoAvailable()) {
    RTLPLAN_EXPECT_THROW_MESSAGE(MujocoSim{*world}, std::runtime_error,
                                 "this build has no MuJoCo backend");
    GTEST_SKIP() << "built without MuJoCo";
  }
  MujocoSim sim(*world);
  const control::PandaModel panda(0.12);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  const auto& l = panda.limits();
  double worst_p = 0, worst_r = 0;
  for (int trial = 0; trial < 500; ++trial) {
    control::Joint7 q;
    for (int i = 0; i < 7; ++i) q[i] = l.q_min[i] + u(rng) * (l.q_max[i] - l.q_min[i]);
    Vec3 p;
    Mat3 r;
    sim.SitePose(q, p, r);
    const control::PandaPose want = panda.Kinematics(q);
    worst_p = std::max(worst_p, (p - want.position).norm());
    worst_r = std::max(worst_r, (r - want.rotation).norm());
  }
  EXPECT_LT(worst_p, 1e-9);
  EXPECT_LT(worst_r, 1e-8);
}

TEST(MujocoSim, HoldsTracksAndPresses) {
  if (!MujocoAvailable()) GTEST_SKIP() << "built without MuJoCo";
  auto world = MakeSceneWorld(test::BoardScene());
  MujocoSim sim(*world);
  sim.Reset(control::PandaReadyPose());
  const Vec3 x0 = sim.state().x;
  for (int k = 0; k < 1000; ++k) sim.Step({Vec3::Zero(), Vec3::Zero()}, 1e-3);
  EXPECT_LT((sim.state().x - x0).norm(), 0.01);  // gravity compensated, holds still
  // Down to the board at 0.15 m/s, then press: steady contact.
  int contact = 0;
  double force = 0;
  for (int k = 0; k < 6000; ++k) {
    sim.Step({Vec3(0, 0, -0.15), Vec3::Zero()}, 1e-3);
    if (k > 4000) {
      contact += sim.state().contact_surface == 0;
      force += sim.state().contact_force.norm() / 2000.0;
    }
  }
  EXPECT_GT(contact, 1950);
  EXPECT_NEAR(force, 150.0 * 0.15, 8.0);  // λ₀ · v into the board
  EXPECT_NEAR(sim.state().x.z(), 0.02, 0.005);
  // Slide along the board.
  const double y0 = sim.state().x.y();
  for (int k = 0; k < 1000; ++k) sim.Step({Vec3(0, 0.1, -0.05), Vec3::Zero()}, 1e-3);
  EXPECT_NEAR(sim.state().x.y() - y0, 0.1, 0.03);
  EXPECT_EQ(sim.state().contact_surface, 0);
}

// The angle between two orientations, rad.
double Angle(const Mat3& a, const Mat3& b) { return Eigen::AngleAxisd(a * b.transpose()).angle(); }

TEST(MujocoSim, FollowsTheCommandedAngularVelocity) {
  if (!MujocoAvailable()) GTEST_SKIP() << "built without MuJoCo";
  auto world = MakeSceneWorld(test::BoardScene());
  MujocoSim sim(*world);
  sim.Reset(control::PandaReadyPose());
  const Vec3 x0 = sim.state().x;
  const Mat3 r0 = sim.state().rotation;
  // ω_ref = 0: the reset orientation is held.
  double worst_held = 0;
  for (int k = 0; k < 500; ++k) {
    sim.Step({}, 1e-3);
    worst_held = std::max(worst_held, Angle(sim.state().rotation, r0));
  }
  EXPECT_EQ(sim.state().rotation_desired, r0);
  const Vec3 x1 = sim.state().x;
  const Mat3 r1 = sim.state().rotation;
  PlantCommand turn;
  turn.omega_ref = Vec3(0.5, 0, 0);  // about the base x axis
  double worst_turning = 0, worst_after = 0, worst_drift = 0;
  for (int k = 0; k < 2000; ++k) {
    sim.Step(k < 1000 ? turn : PlantCommand{}, 1e-3);  // 1 s at 0.5 rad/s, then 1 s still
    const double e = Angle(sim.state().rotation, sim.state().rotation_desired);
    double& worst = k < 1000 ? worst_turning : worst_after;
    worst = std::max(worst, e);
    worst_drift = std::max(worst_drift, (sim.state().x - x1).norm());
  }
  const double final_error = Angle(sim.state().rotation, sim.state().rotation_desired);
  const Mat3 want = Eigen::AngleAxisd(0.5, Vec3::UnitX()).toRotationMatrix() * r0;
  EXPECT_LT((sim.state().rotation_desired - want).norm(), 1e-9);  // R_d: exact integration
  // Measured: held 4e-43 rad and 0 m; the lag peaks at 0.016 rad 0.1 s into the turn
  // (0.004 rad steady), overshoots 0.012 rad 0.1 s after the stop, 9e-5 rad 1 s
  // after it; the tool centre point moved at most 3.9 mm.
  EXPECT_LT(worst_held, 1e-6);
  EXPECT_LT((x1 - x0).norm(), 1e-6);
  EXPECT_LT(worst_turning, 0.025);
  EXPECT_LT(worst_after, 0.02);
  EXPECT_LT(final_error, 2e-3);
  EXPECT_NEAR(Angle(sim.state().rotation, r1), 0.5, 5e-3);
  EXPECT_LT(Angle(sim.state().rotation, want), 5e-3);
  EXPECT_LT(worst_drift, 6e-3);  // ẋ_ref = 0
}

}  // namespace
}  // namespace rtlplan::sim
