// The world of a scene: stains swept away by the pad in contact (not by a timer),
// the camera's latency, a holdable dropped by a hard push and picked up by a
// completed reach, timers, flags with latency, people who leave after being served
// and whose bodies move and are obstacles, and contact surfaces from the shapes.
#include "rtlplan/sim/scene_world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_scenes.h"

namespace rtlplan::sim {
namespace {

PlantState OnBoard(const Vec3& xy, bool contact) {
  PlantState s;
  s.x = Vec3(xy.x(), xy.y(), 0.02);
  s.contact_surface = contact ? 0 : -1;
  s.contact_force = contact ? Vec3(0, 0, 8) : Vec3::Zero();
  return s;
}

int Goal(const World& w, const std::string& what, bool achieved) {
  for (const WorldGoal& g : w.Goals()) {
    if (g.what == what) return achieved ? g.achieved : g.total;
  }
  return -1;
}

TEST(SceneWorld, StainsGoOnlyWhenSweptInContact) {
  auto w = MakeSceneWorld(test::BoardScene());
  WorldEvent e;
  e.kind = WorldEvent::Kind::kStain;
  e.name = "board";
  e.t = 1.0;
  e.position = Vec3(0.45, 0.2, 0);
  e.radius = 0.04;
  std::string why;
  ASSERT_TRUE(w->Accepts(e, why)) << why;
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
  EXPECT_EQ(Goal(*w, "stains removed on board", true), 0);
  // Wiping circles over it in contact does.
  EXPECT_TRUE(w->Observe(3));  // near the stain
  for (int k = 0; k < 4000 && Goal(*w, "stains removed on board", true) == 0; ++k, t += 1e-3) {
    const double phi = 2 * std::numbers::pi * k / 1000.0;
    w->Update(OnBoard(Vec3(0.45 + 0.02 * std::cos(phi), 0.2 + 0.02 * std::sin(phi), 0), true), t,
              1e-3);
  }
  EXPECT_EQ(Goal(*w, "stains removed on board", true), 1);
  EXPECT_EQ(Goal(*w, "stains removed on board", false), 1);
  EXPECT_TRUE(w->Observe(2));  // the camera still sees it for 0.3 s
  for (int k = 0; k < 400; ++k, t += 1e-3) w->Update(OnBoard(Vec3(0.3, -0.3, 0), false), t, 1e-3);
  EXPECT_FALSE(w->Observe(2));
  // A stain off the board is refused, with the board's extent.
  e.position = Vec3(2, 0, 0);
  EXPECT_FALSE(w->Accepts(e, why));
  EXPECT_NE(why.find("a stain must lie on the board (x 0.25..0.65 m"), std::string::npos) << why;
}

TEST(SceneWorld, AHardPushDropsTheHoldableAndAReachPicksItUp) {
  auto w = MakeSceneWorld(test::BoardScene());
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
  EXPECT_EQ(Goal(*w, "eraser picked up after each drop", false), 1);
  EXPECT_EQ(Goal(*w, "eraser picked up after each drop", true), 1);
  // A choice.
  WorldEvent right;
  right.kind = WorldEvent::Kind::kChoose;
  right.name = "side";
  right.value = "right";
  w->Apply(right);
  EXPECT_FALSE(w->Observe(1));
  right.value = "up";
  std::string why;
  EXPECT_FALSE(w->Accepts(right, why));
  EXPECT_EQ(why, "choice 'side' is one of left or right");
}

TEST(SceneWorld, TimersFlagsAndPeople) {
  auto w = MakeSceneWorld(test::BodyScene());
  PlantState s;
  s.x = Vec3(0.4, 0.0, 0.3);
  EXPECT_TRUE(w->Observe(0));  // wet
  w->Update(s, 29.9, 1e-3);
  EXPECT_TRUE(w->Observe(0));
  w->Update(s, 30.0, 1e-3);
  EXPECT_FALSE(w->Observe(0));  // dry after 30 s
  w->OnReached("dip", 31.0);
  EXPECT_TRUE(w->Observe(0));
  w->Update(s, 60.5, 1e-3);
  EXPECT_TRUE(w->Observe(0));  // 29.5 s after the dip
  WorldEvent dry;
  dry.kind = WorldEvent::Kind::kDry;
  dry.name = "towel";
  w->Apply(dry);
  EXPECT_FALSE(w->Observe(0));
  // A flag with a latency of 0.5 s.
  WorldEvent set;
  set.kind = WorldEvent::Kind::kSet;
  set.name = "back";
  w->Apply(set);
  w->Update(s, 61.0, 1e-3);
  EXPECT_FALSE(w->Observe(1));
  w->Update(s, 61.49, 1e-3);
  EXPECT_FALSE(w->Observe(1));
  w->Update(s, 61.5, 1e-3);
  EXPECT_TRUE(w->Observe(1));
  // The person comes, is served and leaves 2 s later; their hand is an obstacle.
  WorldEvent enter;
  enter.kind = WorldEvent::Kind::kEnter;
  enter.name = "person";
  w->Apply(enter);
  EXPECT_TRUE(w->Observe(2));
  EXPECT_FALSE(w->Observe(3));  // the hand is not in the region yet
  const std::vector<Obstacle> obstacles = w->Obstacles();
  ASSERT_EQ(obstacles.size(), 2u);  // the legs and the hand
  EXPECT_TRUE(obstacles[1].person);
  EXPECT_NEAR(w->DistanceToPeople(Vec3(0.8, -0.1, 0.5)), 0.15, 1e-12);
  // It moves into the region over 1 s.
  WorldEvent move;
  move.kind = WorldEvent::Kind::kMove;
  move.name = "person/hand";
  move.t = 62.0;
  move.position = Vec3(0.5, 0.0, 0.3);
  move.duration = 1.0;
  std::string why;
  ASSERT_TRUE(w->Accepts(move, why)) << why;
  w->Apply(move);
  w->Update(s, 62.5, 1e-3);
  EXPECT_LT((w->ObstacleShape(1).center - Vec3(0.65, -0.05, 0.3)).norm(), 1e-12);
  w->Update(s, 63.0, 1e-3);
  EXPECT_TRUE(w->Observe(3));
  Vec3 hand;
  ASSERT_TRUE(w->Target("hand", hand));
  EXPECT_LT((hand - Vec3(0.5, 0.0, 0.35)).norm(), 1e-12);
  w->OnReached("bowl", 64.0);
  w->Update(s, 65.0, 1e-3);
  EXPECT_TRUE(w->Observe(2));
  w->Update(s, 66.0, 1e-3);
  EXPECT_FALSE(w->Observe(2));
  EXPECT_EQ(Goal(*w, "person served on each visit", true), 1);
  EXPECT_EQ(Goal(*w, "person served on each visit", false), 1);
  EXPECT_GT(w->ObstacleShape(1).center.z(), 50.0);  // gone: no barrier near the arm
}

TEST(SceneWorld, AHeldObjectIsHandedToTheServedPersonAndRestocked) {
  Scene scene = test::BodyScene();
  Holdable cup;
  cup.name = "cup";
  cup.picked_by = "cup";
  cup.handed_to = "person";
  cup.restock = Vec3(0.3, 0.3, 0.1);
  scene.holdables.push_back(cup);
  scene.targets.push_back({.name = "cup", .kind = Target::Kind::kHoldable, .of = "cup"});
  scene.people[0].served_by = "hand";
  scene.observations.push_back({.name = "cup", .kind = Observation::Kind::kHolding, .of = "cup"});
  auto w = MakeSceneWorld(scene);
  const int holding = static_cast<int>(scene.observations.size()) - 1;
  const std::string goal = "cup picked up after each drop and each handover";
  PlantState s;
  s.x = Vec3(0.4, 0.0, 0.3);
  EXPECT_TRUE(w->Observe(holding));
  w->OnReached("hand", 1.0);  // nobody there: nothing is handed over
  EXPECT_TRUE(w->Observe(holding));
  WorldEvent enter;
  enter.kind = WorldEvent::Kind::kEnter;
  enter.name = "person";
  w->Apply(enter);
  w->OnReached("hand", 2.0);
  w->Update(s, 2.001, 1e-3);
  EXPECT_FALSE(w->Observe(holding));
  Vec3 at;
  ASSERT_TRUE(w->Target("cup", at));
  EXPECT_LT((at - Vec3(0.3, 0.3, 0.1)).norm(), 1e-12);  // the next one waits on the shelf
  EXPECT_EQ(Goal(*w, goal, false), 1);
  EXPECT_EQ(Goal(*w, goal, true), 0);
  // Served again while they leave: nothing more is handed (nothing is held).
  w->OnReached("hand", 2.5);
  EXPECT_EQ(Goal(*w, goal, false), 1);
  w->OnReached("cup", 3.0);
  w->Update(s, 3.31, 1e-3);
  EXPECT_TRUE(w->Observe(holding));
  EXPECT_EQ(Goal(*w, goal, true), 1);
  // Without a restock the object is gone and draws nowhere near the scene.
  scene.holdables.back().restock.reset();
  auto gone = MakeSceneWorld(scene);
  gone->Apply(enter);
  gone->OnReached("hand", 1.0);
  ASSERT_TRUE(gone->Target("cup", at));
  EXPECT_GT(at.z(), 50.0);
  EXPECT_EQ(Goal(*gone, "cup picked up after each drop", false), 0);
}

TEST(SceneWorld, ContactSurfacesFromTheShapes) {
  auto w = MakeSceneWorld(test::BodyScene());
  const auto surfaces = w->Surfaces();
  ASSERT_EQ(surfaces.size(), 2u);
  // The legs: on their top line the distance is 0, above positive, the normal up.
  EXPECT_NEAR(surfaces[0].distance(Vec3(0.42, -0.3, 0.22)), 0.0, 1e-12);
  EXPECT_NEAR(surfaces[0].distance(Vec3(0.42, -0.3, 0.25)), 0.03, 1e-12);
  EXPECT_LT((surfaces[0].normal(Vec3(0.42, -0.3, 0.25)) - Vec3::UnitZ()).norm(), 1e-12);
  EXPECT_EQ(surfaces[0].distance(Vec3(0.42, 0.3, 0.22)), 1.0);  // beyond their length
  // The back's ridge, and a point beside it along the normal.
  EXPECT_NEAR(surfaces[1].distance(Vec3(0.45, 0.12, 0.25)), 0.0, 1e-12);
  const Vec3 on(0.45, 0.18, 0.25 - 1.5 * 0.06 * 0.06);
  const Vec3 n = surfaces[1].normal(on);
  EXPECT_NEAR(surfaces[1].distance(on + 0.001 * n), 0.001, 1e-5);
}

// Hysteresis: a near observation turns on within `within` and off only beyond `leave`
// (default twice `within`), so that a motion run on arrival that carries the tool across
// one radius and back does not make it flicker (the whiteboard that chattered 20 times in
// half a second).
TEST(SceneWorld, ANearObservationTurnsOffOnlyBeyondItsLeaveDistance) {
  Scene scene = test::BodyScene();
  scene.observations.push_back(
      {.name = "at_dip", .kind = Observation::Kind::kNear, .of = "dip", .within = 0.05});
  const Vec3 dip(0.66, -0.08, 0.1);
  const int near = static_cast<int>(scene.observations.size()) - 1;
  for (const double leave : {0.05, 0.10}) {
    scene.observations.back().leave = leave;
    auto w = MakeSceneWorld(scene);
    PlantState s;
    double t = 0.0;
    auto at = [&](double d) {
      s.x = dip + Vec3(d, 0, 0);
      t += 1e-3;
      w->Update(s, t, 1e-3);
      return w->Observe(near);
    };
    EXPECT_FALSE(at(0.2));
    EXPECT_FALSE(at(0.06));
    EXPECT_TRUE(at(0.049));
    EXPECT_EQ(at(0.07), leave > 0.07) << leave;  // inside leave, beyond within
    EXPECT_EQ(at(0.09), leave > 0.09) << leave;
    EXPECT_FALSE(at(0.11)) << leave;
    EXPECT_FALSE(at(0.07)) << leave;  // once off, on again only within `within`
    EXPECT_TRUE(at(0.04)) << leave;
  }
}

// Debounce: a change is reported only once it lasted the debounce time; a shorter
// flicker is never seen. It comes before the latency.
TEST(SceneWorld, ADebouncedObservationIgnoresFlickersShorterThanItsTime) {
  Scene scene = test::BodyScene();
  scene.observations.push_back(
      {.name = "gesture", .kind = Observation::Kind::kFlag, .of = "back", .debounce = 0.1});
  const int obs = static_cast<int>(scene.observations.size()) - 1;
  auto w = MakeSceneWorld(scene);
  PlantState s;
  WorldEvent set;
  set.kind = WorldEvent::Kind::kSet;
  set.name = "back";
  double t = 0.0;
  auto run = [&](double seconds) {
    for (int k = 0; k < static_cast<int>(std::lround(seconds * 1e3)); ++k) {
      t += 1e-3;
      w->Update(s, t, 1e-3);
    }
  };
  EXPECT_EQ(w->Apply(set), nullptr);
  run(0.05);
  set.flag = false;
  EXPECT_EQ(w->Apply(set), nullptr);  // 50 ms up: a flicker
  run(0.2);
  EXPECT_FALSE(w->Observe(obs));
  set.flag = true;
  w->Apply(set);
  run(0.099);
  EXPECT_FALSE(w->Observe(obs));
  run(0.002);
  EXPECT_TRUE(w->Observe(obs));  // lasted 0.1 s
  // With a latency too: seen `latency` after the debounce.
  scene.observations.back().latency = 0.3;
  w = MakeSceneWorld(scene);
  t = 0.0;
  w->Apply(set);
  run(0.39);
  EXPECT_FALSE(w->Observe(obs));
  run(0.02);
  EXPECT_TRUE(w->Observe(obs));
}

// Events that find nothing to change say why and change nothing: an entry while present
// starts no visit and does not cancel the one being served (the mannequin's seed 20028:
// a person re-entered while leaving, stayed for ever and was never counted served).
TEST(SceneWorld, AnEventThatChangesNothingSaysWhyAndAVisitBeingServedGoesOn) {
  Scene scene = test::BodyScene();
  scene.people[0].served_by = "bowl";
  auto w = MakeSceneWorld(scene);
  const std::string goal = "person served on each visit";
  PlantState s;
  WorldEvent enter;
  enter.kind = WorldEvent::Kind::kEnter;
  enter.name = "person";
  WorldEvent leave = enter;
  leave.kind = WorldEvent::Kind::kLeave;
  EXPECT_STREQ(w->Apply(leave), "the person is not present");
  EXPECT_EQ(w->Apply(enter), nullptr);
  w->OnReached("bowl", 1.0);  // served: leaves 2 s later
  EXPECT_STREQ(w->Apply(enter), "the person is already present");
  w->Update(s, 2.5, 1e-3);
  EXPECT_EQ(Goal(*w, goal, false), 1);
  w->Update(s, 3.01, 1e-3);
  EXPECT_EQ(Goal(*w, goal, true), 1);  // left as they were going to: served
  EXPECT_EQ(Goal(*w, goal, false), 1);
  WorldEvent drop;
  drop.kind = WorldEvent::Kind::kDrop;
  drop.name = "eraser";
  EXPECT_STREQ(w->Apply(drop), "no such holdable");
  WorldEvent dry;
  dry.kind = WorldEvent::Kind::kDry;
  dry.name = "towel";
  EXPECT_EQ(w->Apply(dry), nullptr);
  EXPECT_STREQ(w->Apply(dry), "the timer is not running");
}

// A person who comes while the tool already waits at the reach that serves them (the
// planner chooses it again, already met) is served there.
TEST(SceneWorld, APersonWhoComesWhileTheToolWaitsAtTheServingReachIsServed) {
  Scene scene = test::BodyScene();
  scene.people[0].served_by = "bowl";
  auto w = MakeSceneWorld(scene);
  PlantState s;
  w->OnReached("bowl", 1.0);  // nobody there yet
  WorldEvent enter;
  enter.kind = WorldEvent::Kind::kEnter;
  enter.name = "person";
  EXPECT_EQ(w->Apply(enter), nullptr);
  w->OnStillAt("bowl", 2.0);
  w->OnStillAt("bowl", 2.5);  // once: the visit is being served
  w->Update(s, 4.01, 1e-3);
  EXPECT_EQ(Goal(*w, "person served on each visit", true), 1);
  EXPECT_EQ(Goal(*w, "person served on each visit", false), 1);
}

}  // namespace
}  // namespace rtlplan::sim
