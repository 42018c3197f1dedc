// The worlds: stains swept away by the pad in contact (not by a timer), the camera's
// latency, the eraser dropped by a hard push and picked up by a completed reach, the
// towel that dries and the person who leaves after squeezing.
#include "rtlplan/sim/world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace rtlplan::sim {
namespace {

PlantState OnBoard(const Vec3& xy, bool contact) {
  PlantState s;
  s.x = Vec3(xy.x(), xy.y(), 0.02);
  s.contact_surface = contact ? 0 : -1;
  s.contact_force = contact ? Vec3(0, 0, 8) : Vec3::Zero();
  return s;
}

TEST(Whiteboard, StainsGoOnlyWhenSweptInContact) {
  auto w = MakeWorld("whiteboard");
  ASSERT_TRUE(w);
  WorldEvent e;
  e.kind = WorldEvent::Kind::kStain;
  e.t = 1.0;
  e.position = Vec3(0.45, 0.2, 0);
  e.radius = 0.04;
  std::string why;
  ASSERT_TRUE(w->Accepts(e, why));
  w->Apply(e);
  // The camera needs 0.3 s.
  w->Update(OnBoard(Vec3(0.3, -0.3, 0), false), 1.1, 1e-3);
  EXPECT_FALSE(w->Observe(2));
  w->Update(OnBoard(Vec3(0.3, -0.3, 0), false), 1.35, 1e-3);
  EXPECT_TRUE(w->Observe(2));
  EXPECT_FALSE(w->Observe(3));  // not at the stain
  Vec3 target;
  ASSERT_TRUE(w->Target("stain", target));
  EXPECT_LT((target - Vec3(0.45, 0.2, 0.02)).norm(), 1e-12);
  // Hovering over it without contact removes nothing, however long.
  double t = 1.4;
  for (int k = 0; k < 2000; ++k, t += 1e-3) w->Update(OnBoard(Vec3(0.45, 0.2, 0), false), t, 1e-3);
  EXPECT_EQ(w->stats().stains_removed, 0);
  // Wiping circles over it in contact does.
  EXPECT_TRUE(w->Observe(3));  // near the stain
  for (int k = 0; k < 4000 && w->stats().stains_removed == 0; ++k, t += 1e-3) {
    const double phi = 2 * std::numbers::pi * k / 1000.0;
    w->Update(OnBoard(Vec3(0.45 + 0.02 * std::cos(phi), 0.2 + 0.02 * std::sin(phi), 0), true), t,
              1e-3);
  }
  EXPECT_EQ(w->stats().stains_removed, 1);
  EXPECT_TRUE(w->Observe(2));  // the camera still sees it for 0.3 s
  for (int k = 0; k < 400; ++k, t += 1e-3) w->Update(OnBoard(Vec3(0.3, -0.3, 0), false), t, 1e-3);
  EXPECT_FALSE(w->Observe(2));
}

TEST(Whiteboard, AHardPushDropsTheEraserAndAReachPicksItUp) {
  auto w = MakeWorld("whiteboard");
  EXPECT_TRUE(w->Observe(0));
  WorldEvent push;
  push.kind = WorldEvent::Kind::kPush;
  push.t = 2.0;
  push.force = Vec3(0, 10, 0);
  push.duration = 0.2;
  w->Apply(push);  // a gentle push: kept
  w->Update(OnBoard(Vec3(0.4, 0.1, 0), false), 2.1, 1e-3);
  EXPECT_TRUE(w->Observe(0));
  push.t = 3.0;
  push.force = Vec3(0, 40, 0);
  w->Apply(push);
  w->Update(OnBoard(Vec3(0.5, 0.1, 0), false), 3.1, 1e-3);
  EXPECT_FALSE(w->Observe(0));
  Vec3 eraser;
  ASSERT_TRUE(w->Target("eraser", eraser));
  EXPECT_LT((eraser - Vec3(0.5, 0.22, 0.02)).norm(), 1e-12);  // thrown 12 cm along the push
  w->OnReached("eraser", 4.0);
  w->Update(OnBoard(Vec3(0.5, 0.22, 0), false), 4.1, 1e-3);
  EXPECT_FALSE(w->Observe(0));  // the gripper is closing
  w->Update(OnBoard(Vec3(0.5, 0.22, 0), false), 4.31, 1e-3);
  EXPECT_TRUE(w->Observe(0));
  EXPECT_EQ(w->stats().drops, 1);
  EXPECT_EQ(w->stats().pickups, 1);
  WorldEvent bad;
  bad.kind = WorldEvent::Kind::kStain;
  bad.position = Vec3(2, 0, 0);
  std::string why;
  EXPECT_FALSE(w->Accepts(bad, why));
  EXPECT_NE(why.find("on the board"), std::string::npos);
}

TEST(Mannequin, TowelDriesAndThePersonLeavesAfterSqueezing) {
  auto w = MakeWorld("mannequin");
  ASSERT_TRUE(w);
  PlantState s;
  EXPECT_TRUE(w->Observe(0));  // wet
  w->Update(s, 29.9, 1e-3);
  EXPECT_TRUE(w->Observe(0));
  w->Update(s, 30.0, 1e-3);
  EXPECT_FALSE(w->Observe(0));  // dry after 30 s
  w->OnReached("dip", 31.0);
  EXPECT_TRUE(w->Observe(0));
  w->Update(s, 60.5, 1e-3);
  EXPECT_TRUE(w->Observe(0));  // 29.5 s after the dip
  WorldEvent person;
  person.kind = WorldEvent::Kind::kPerson;
  person.value = "enter";
  w->Apply(person);
  EXPECT_TRUE(w->Observe(3));
  w->OnReached("bowl", 40.0);
  w->Update(s, 41.0, 1e-3);
  EXPECT_TRUE(w->Observe(3));
  w->Update(s, 42.0, 1e-3);
  EXPECT_FALSE(w->Observe(3));
  EXPECT_EQ(w->stats().squeezes, 1);
  // The surfaces: on the legs' top line the distance is 0, outside positive.
  const auto surfaces = w->Surfaces();
  ASSERT_EQ(surfaces.size(), 3u);
  EXPECT_NEAR(surfaces[0].distance(Vec3(0.42, -0.3, 0.22)), 0.0, 1e-12);
  EXPECT_NEAR(surfaces[0].distance(Vec3(0.42, -0.3, 0.25)), 0.03, 1e-12);
  EXPECT_LT((surfaces[0].normal(Vec3(0.42, -0.3, 0.25)) - Vec3::UnitZ()).norm(), 1e-12);
  EXPECT_NEAR(surfaces[2].distance(Vec3(0.45, 0.12, 0.25)), 0.0, 1e-12);
}

}  // namespace
}  // namespace rtlplan::sim
