#include <gtest/gtest.h>

#include "rtlplan/sim/kinematic_sim.h"
#include "rtlplan/sim/scene_world.h"
#include "test_scenes.h"
#include "rtlplan/testing/testing.h"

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

}  // namespace
}  // namespace rtlplan::sim
