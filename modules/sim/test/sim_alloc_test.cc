#include <gtest/gtest.h>

#include "rtlplan/sim/kinematic_sim.h"
#include "rtlplan/sim/mujoco_sim.h"
#include "rtlplan/sim/scene_world.h"
#include "rtlplan/testing/testing.h"
#include "test_scenes.h"

namespace rtlplan::sim {
namespace {

TEST(KinematicSim, StepAndWorldUpdateDoNotAllocate) {
  auto world = MakeSceneWorld(test::BoardScene());
  KinematicSim sim;
  sim.SetSurfaces(world->Surfaces());
  WorldEvent stain;
  stain.kind = WorldEvent::Kind::kStain;
  stain.name = "board";
  stain.position = Vec3(0.4, 0.0, 0);
  world->Apply(stain);
  sim.Step({Vec3(0, 0, -0.2), Vec3::Zero()}, 1e-3);
  testing::AllocationGuard guard;
  for (int k = 0; k < 3000; ++k) {
    sim.Step({Vec3(0.01, 0.0, -0.2), world->PushForce(k * 1e-3)}, 1e-3);
    world->Update(sim.state(), k * 1e-3, 1e-3);
    for (int i = 0; i < 4; ++i) (void)world->Observe(i);
    Vec3 target;
    (void)world->Target("stain", target);
  }
  EXPECT_EQ(guard.count(), 0u);
}

TEST(KinematicSim, StepWithAnAngularVelocityDoesNotAllocate) {
  KinematicSim sim;
  PlantCommand command;
  command.omega_ref = Vec3(0.5, -0.2, 0.1);
  sim.Step(command, 1e-3);
  const Mat3 before = sim.state().rotation_desired;
  testing::AllocationGuard guard;
  for (int k = 0; k < 1000; ++k) sim.Step(command, 1e-3);
  EXPECT_EQ(guard.count(), 0u);
  EXPECT_GT((sim.state().rotation_desired - before).norm(), 0.1);  // it did turn
}

TEST(MujocoSim, StepWithAnAngularVelocityDoesNotAllocate) {
  if (!MujocoAvailable()) GTEST_SKIP() << "built without MuJoCo";
  auto world = MakeSceneWorld(test::BoardScene());
  MujocoSim sim(*world);
  PlantCommand command;
  command.omega_ref = Vec3(0.5, 0, 0);
  sim.Step(command, 1e-3);
  const Mat3 before = sim.state().rotation_desired;
  testing::AllocationGuard guard;
  for (int k = 0; k < 1000; ++k) sim.Step(command, 1e-3);
  EXPECT_EQ(guard.count(), 0u);
  EXPECT_GT((sim.state().rotation_desired - before).norm(), 0.1);  // it did turn
}

}  // namespace
}  // namespace rtlplan::sim
