// The MuJoCo plant (skipped without MuJoCo): our MJCF's kinematics agree with the
// DH model, the arm holds still under the controller, tracks a velocity, and
// presses on the board with a steady force.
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
    RTLPLAN_EXPECT_THROW_MESSAGE(MujocoSim{*world}, std::runtime_error, "this build has no MuJoCo backend");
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

}  // namespace
}  // namespace rtlplan::sim
