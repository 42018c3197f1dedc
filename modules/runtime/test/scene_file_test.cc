// Scene files: every example scene loads; every kind of mistake is reported at its
// line and column; events in the one vocabulary read the same from YAML and from
// the JSON the logs write (exact round trip).
#include "rtlplan/runtime/scene_file.h"

#include <gtest/gtest.h>

#include <set>

#include "rtlplan/motion/motion_planner.h"
#include "rtlplan/runtime/events.h"
#include "rtlplan/runtime/scenario.h"
#include "rtlplan/sim/scene_world.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::runtime {
namespace {

TEST(SceneFile, TheExampleScenesLoadWithoutWarnings) {
  for (const char* name :
       {"examples/whiteboard/scene.yaml", "examples/mannequin/scene.yaml",
        "fuzz/corpus/scene_load/seed.yaml", "apps/dashboard/test/data/hostile_scene.yaml"}) {
    const auto r = LoadSceneFile((testing::SourceDir() / name).string());
    ASSERT_TRUE(r.ok()) << name << ": " << Render(r.diagnostics(), "");
    EXPECT_TRUE(r.diagnostics().empty()) << name << ": " << Render(r.diagnostics(), "");
    EXPECT_FALSE(r.value().observations.empty()) << name;
    const auto world = sim::MakeSceneWorld(r.value());
    EXPECT_EQ(world->observation_names().size(), r.value().observations.size()) << name;
  }
}

TEST(SceneFile, MistakesComeWithLineAndColumn) {
  const std::string path = (testing::SourceDir() / "examples/x/scene.yaml").string();
  const std::string board =
      "bodies:\n"
      "  board:\n"
      "    box: {center: [0.45, 0, 0.015], half: [0.2, 0.5, 0.005]}\n"
      "    contact: true\n"
      "    wipeable: true\n";  // lines 1..5
  struct Case {
    std::string text;
    int line, column;
    std::string expect;
  };
  const std::vector<Case> cases = {
      {"scene: a\nplanets: 3\n", 2, 1, "unknown key 'planets'"},
      {"scene: a\nscene: b\n", 2, 1, "given twice"},
      {"bodies:\n  b: {box: {center: [0, 0, 0], half: [1, 1, 1]}, sphere: {center: [0, 0, 0], "
       "radius: 1}}\n",
       2, 58, "has two shapes"},
      {"bodies:\n  b: {color: [1, 0, 0]}\n", 2, 6, "needs a shape"},
      {"bodies:\n  b: {box: {center: [0, 0, 0], half: [1, -1, 1]}}\n", 2, 38,
       "three positive half extents"},
      {"bodies:\n  b: {box: {center: [0, 0, 1e9], half: [1, 1, 1]}}\n", 2, 28,
       "must lie in [-10, 10]"},
      {"bodies:\n  b: {box: {center: [0, 0, .nan], half: [1, 1, 1]}}\n", 2, 28, "must be a number"},
      {"bodies:\n  b: {box: {center: [0, 0], half: [1, 1, 1]}}\n", 2, 21, "list of 3 numbers"},
      {"bodies:\n  b: {plane: {point: [0, 0, 0], normal: [0, 0, 0]}}\n", 2, 41,
       "'normal' must not be zero"},
      {"bodies:\n  b: {sphere: {center: [0, 0, 0], radius: 0}}\n", 2, 43,
       "'radius' must be positive"},
      {"bodies:\n  b: {sphere: {center: [0, 0, 0]}}\n", 2, 15, "'sphere' needs 'radius'"},
      {"bodies:\n  b: {sphere: {center: [0, 0, 0], radius: 1}, contact: true, wipeable: true}\n", 2,
       72, "only a box's or a patch's top can be wiped"},
      {"bodies:\n  b: {box: {center: [0, 0, 0], half: [1, 1, 1]}, wipeable: true}\n", 2, 60,
       "must be a contact surface"},
      {"bodies:\n  b: {box: {center: [0, 0, 0], half: [5, 5, 1]}, contact: true, wipeable: {cell: "
       "0.001}}\n",
       2, 75, "coverage map would have"},
      {"bodies:\n  b: {patch: {center: [0, 0, 0], half: [1, 1]}, obstacle: true}\n", 2, 59,
       "a patch cannot be an obstacle"},
      {"bodies:\n  b: {sphere: {center: [0, 0, 0], radius: 1}, color: [2, 0, 0]}\n", 2, 55,
       "must lie in [0, 1]"},
      {"bodies:\n  a/b: {sphere: {center: [0, 0, 0], radius: 1}}\n", 2, 3, "no '/'"},
      {"bodies:\n  b: {sphere: {center: [0, 0, 0], radius: 1}, obstacle: {margin: 5}}\n", 2, 66,
       "'margin' must lie in [-1, 1]"},
      {"workspace: {min: [1, 0, 0], max: [0, 1, 1]}\n", 1, 12, "min must lie below its max"},
      {board + "holdables:\n  eraser: {lands_on: floor}\n", 7, 22,
       "'floor' is not one of the scene's bodies (board)"},
      {board + "targets:\n  t: {stain: board, holdable: x}\n", 7, 6,
       "one of point, stain, holdable or person"},
      {board + "targets:\n  t: {person: nobody}\n", 7, 15,
       "'nobody' is not one of the scene's people (it has none)"},
      {board + "observations:\n  o: {near: t}\n", 7, 13, "'t' is not one of the scene's targets"},
      {board + "observations:\n  o: {dirty: board, flag: f}\n", 7, 6, "has one provider"},
      {board + "choices:\n  side: {options: [left, right]}\nobservations:\n  o: {choice: side, is: "
               "up}\n",
       9, 25, "choice 'side' has no option 'up'"},
      {board + "choices:\n  side: {options: [left, right]}\nobservations:\n  o: {choice: side}\n",
       9, 6, "says which option"},
      {board + "targets:\n  t: {point: [0, 0, 0]}\nobservations:\n  o: {near: t, within: 0.05, "
               "leave: 0.02}\n",
       9, 37,
       "'leave' (0.02 m) is where a near observation turns off again: at least its 'within'"},
      {board + "observations:\n  o: {dirty: board, leave: 0.1}\n", 7, 28,
       "'leave' is for near observations only"},
      {board + "observations:\n  o: {dirty: board, debounce: -1}\n", 7, 31, "must lie in [0, 60]"},
      {"choices:\n  side: {options: [left]}\n", 2, 9, "2 to 16"},
      {"choices:\n  side: {options: [left, left]}\n", 2, 26, "distinct"},
      {"choices:\n  side: {options: [a, b], initial: c}\n", 2, 36, "must be one of the options"},
      {"timers:\n  t: {duration: 0}\n", 2, 17, "'duration' must be positive"},
      {"timers:\n  t: {duration: 1e9}\n", 2, 17, "must lie in [0, 3600]"},
      {"people:\n  p: {present: true}\n", 2, 6, "needs at least one body"},
      {"people:\n  p:\n    bodies:\n      hand: {sphere: {center: [0, 0, 0], radius: 0.1}, "
       "contact: true}\n",
       4, 13, "not a contact surface"},
      {"people:\n  p:\n    bodies:\n      hand: {sphere: {center: [0, 0, 0], radius: 0.1}}\n"
       "targets:\n  t: {person: p, body: foot}\n",
       6, 24, "person 'p' has no body 'foot'"},
      {"bodies:\n  b: {box: {center: [0, 0, 0], half: [1, 1, 1]}}\nrandom:\n  stain: b\n", 4, 10,
       "body 'b' is not wipeable"},
      {board + "random:\n  push: {force: [20, 5]}\n", 7, 17, "low <= high"},
      {board + "random:\n  comets: 3\n", 7, 3, "unknown key 'comets'"},
      {"bodies: [1, 2]\n", 1, 9, "maps names to their descriptions"},
      {"scene: [unclosed\n", 2, 1, "YAML syntax"},
  };
  for (const Case& c : cases) {
    const auto r = LoadScene(c.text, path);
    ASSERT_FALSE(r.ok()) << c.expect;
    const Diagnostic* d = nullptr;
    for (const Diagnostic& x : r.diagnostics()) {
      if (d == nullptr && x.message.find(c.expect) != std::string::npos) d = &x;
    }
    ASSERT_NE(d, nullptr) << c.expect << " not in:\n" << Render(r.diagnostics(), "");
    EXPECT_EQ(d->location.line, c.line) << c.expect << ": " << d->message;
    EXPECT_EQ(d->location.column, c.column) << c.expect << ": " << d->message;
    EXPECT_EQ(d->source, path);
  }
}

// Hysteresis and debounce as read: `leave` defaults to twice `within`.
TEST(SceneFile, ObservationsHaveHysteresisAndDebounce) {
  const auto r = LoadScene(
      "targets:\n  t: {point: [0.4, 0, 0.2]}\nflags:\n  f: {}\nobservations:\n"
      "  a: {near: t, within: 0.03}\n  b: {near: t, within: 0.03, leave: 0.045}\n"
      "  c: {flag: f, debounce: 0.2, latency: 0.1}\n",
      "scene.yaml");
  ASSERT_TRUE(r.ok()) << Render(r.diagnostics(), "");
  const auto& o = r.value().observations;
  ASSERT_EQ(o.size(), 3u);
  EXPECT_DOUBLE_EQ(o[0].leave, 0.06);
  EXPECT_DOUBLE_EQ(o[1].leave, 0.045);
  EXPECT_DOUBLE_EQ(o[2].debounce, 0.2);
  EXPECT_DOUBLE_EQ(o[2].latency, 0.1);
}

TEST(SceneFile, MoreObstaclesThanTheMotionPlannerTakesAreRefused) {
  std::string text = "bodies:\n";
  for (int i = 0; i <= motion::kMaxBarriers; ++i) {
    text += "  b" + std::to_string(i) + ": {sphere: {center: [0, 0, " + std::to_string(i) +
            "], radius: 0.1}, obstacle: true}\n";
  }
  const auto r = LoadScene(text, "scene.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(Render(r.diagnostics(), "").find("the motion planner takes at most 8"),
            std::string::npos)
      << Render(r.diagnostics(), "");
  // Placed on the ninth obstacle, not on the scene's first line.
  EXPECT_EQ(r.diagnostics()[0].location, (SourceLocation{10, 60})) << Render(r.diagnostics(), "");
}

// Every event a scene's random schedule can draw, written as the logs write it
// (EventJson, JSON being YAML) and read back as a scenario event: the same event.
TEST(Events, TheLogsJsonReadsBackAsTheSameEvent) {
  const std::string dir = (testing::SourceDir() / "fuzz/corpus/scene_load").string();
  const auto scene = LoadSceneFile(dir + "/seed.yaml");
  ASSERT_TRUE(scene.ok()) << Render(scene.diagnostics(), "");
  RandomEvents r;
  r.seed = 11;
  r.stain = r.push = r.choose = r.drop = r.set = r.enter = r.dry = 3;
  std::vector<sim::WorldEvent> drawn = DrawRandomEvents(r, scene.value(), 60);
  sim::WorldEvent move;
  move.kind = sim::WorldEvent::Kind::kMove;
  move.t = 1.0 / 3.0;
  move.name = "person/hand";
  move.position = Vec3(0.1 + 1e-12, -0.2, 0.3);
  move.duration = 2.5;
  drawn.push_back(move);
  sim::WorldEvent leave;
  leave.kind = sim::WorldEvent::Kind::kLeave;
  leave.t = 59.5;
  leave.name = "person";
  drawn.push_back(leave);
  std::set<sim::WorldEvent::Kind> kinds;
  std::string yaml =
      "spec: ../../../examples/whiteboard/whiteboard.yaml\nscene: seed.yaml\nevents:\n";
  for (const sim::WorldEvent& e : drawn) {
    yaml += "  - " + EventJson(e) + "\n";
    kinds.insert(e.kind);
  }
  EXPECT_EQ(kinds.size(), 9u);  // every kind
  const auto sc = LoadScenario(yaml, dir + "/scenario.yaml");
  ASSERT_TRUE(sc.ok()) << Render(sc.diagnostics(), "") << yaml;
  ASSERT_EQ(sc.value().scripted.size(), drawn.size());
  for (std::size_t i = 0; i < drawn.size(); ++i) {
    const sim::WorldEvent &a = drawn[i], &b = sc.value().scripted[i];
    EXPECT_EQ(a.t, b.t) << EventJson(a);
    EXPECT_EQ(a.kind, b.kind) << EventJson(a);
    EXPECT_EQ(a.name, b.name) << EventJson(a);
    EXPECT_EQ(a.value, b.value) << EventJson(a);
    EXPECT_EQ(a.flag, b.flag) << EventJson(a);
    if (a.kind == sim::WorldEvent::Kind::kStain || a.kind == sim::WorldEvent::Kind::kMove) {
      EXPECT_EQ(a.position.x(), b.position.x()) << EventJson(a);
      EXPECT_EQ(a.position.y(), b.position.y()) << EventJson(a);
    }
    if (a.kind == sim::WorldEvent::Kind::kMove) {
      EXPECT_EQ(a.position.z(), b.position.z());
    }
    if (a.kind == sim::WorldEvent::Kind::kStain) {
      EXPECT_EQ(a.radius, b.radius) << EventJson(a);
    }
    if (a.kind == sim::WorldEvent::Kind::kPush) {
      EXPECT_EQ(a.force, b.force) << EventJson(a);
      EXPECT_EQ(a.duration, b.duration) << EventJson(a);
    }
  }
}

}  // namespace
}  // namespace rtlplan::runtime
