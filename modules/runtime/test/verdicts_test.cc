// Verdicts a robot's owner would sign, each on the run that showed the
// problem: a whiteboard that chattered, a reach a keep-out blocked, a push that pinned
// the tool against a keep-out, mannequin visits nobody finished, events after the end of
// a run cut short, and the built-in hold.
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "rtlplan/runtime/recorder.h"
#include "rtlplan/runtime/report.h"
#include "rtlplan/runtime/runner.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::runtime {
namespace {

std::filesystem::path Scratch(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() /
                 ("rtlplan_verdicts_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

Scenario LoadExample(const std::string& name) {
  auto sc = LoadScenarioFile((testing::SourceDir() / name).string());
  EXPECT_TRUE(sc.ok()) << Render(sc.diagnostics(), "");
  return sc.value();
}

RunResult RunScenario(const Scenario& sc, const RunOptions& options = {}) {
  auto runner = Runner::Create(sc);
  EXPECT_TRUE(runner.ok()) << Render(runner.diagnostics(), "");
  return runner.value()->Run(options);
}

const Verdict* Find(const std::vector<Verdict>& verdicts, const std::string& name) {
  for (const Verdict& v : verdicts) {
    if (v.name == name) return &v;
  }
  return nullptr;
}

// The whiteboard with a stain where wiping carries the pad across at_stain's 5 cm and
// back: without hysteresis the planner switched sp -> wstain -> sp ... 20 times in half a
// second (its stain at (0.4477, -0.0019) at 3.71 s; since reaches get at least
// the switch's blend as their t*, these three do it, hundreds of times), which the
// switching verdict fails; with the scene's default hysteresis (off beyond 2 x within)
// none of them chatters, and every verdict holds.
TEST(Verdicts, ChatteringFailsTheSwitchingVerdictAndHysteresisRemovesIt) {
  for (const Vec3& at : {Vec3(0.40, -0.2, 0), Vec3(0.40, -0.0019, 0), Vec3(0.46, -0.2, 0),
                         Vec3(0.447704, -0.00193197, 0)}) {
    Scenario sc = LoadExample("examples/whiteboard.yaml");
    for (sim::WorldEvent& e : sc.scripted) {
      if (e.kind != sim::WorldEvent::Kind::kStain) continue;
      e.t = 3.71;
      e.position = at;
      e.radius = 0.03;
    }
    DrawEvents(sc);
    const int at_stain = sc.scene.ObservationIndex("at_stain");
    ASSERT_GE(at_stain, 0);
    sim::Observation& near = sc.scene.observations[static_cast<std::size_t>(at_stain)];
    EXPECT_DOUBLE_EQ(near.leave, 2 * near.within);  // the scene file's default
    const std::string where = "stain at " + std::to_string(at.x()) + ", " + std::to_string(at.y());
    if (at.x() < 0.447) {  // the three that chatter without it
      Scenario off = sc;
      off.scene.observations[static_cast<std::size_t>(at_stain)].leave = near.within;
      const RunResult r = RunScenario(off);
      const std::vector<Verdict> v = r.Verdicts();
      ASSERT_NE(Find(v, "switching"), nullptr);
      EXPECT_FALSE(Find(v, "switching")->holds) << where << "\n" << Summary(r);
      EXPECT_GE(r.switching.most_in_a_second, 10) << where << "\n" << Summary(r);
      ASSERT_TRUE(r.switching.shortest_back.has_value()) << where;
      EXPECT_LT(*r.switching.shortest_back, r.limits.dwell) << where;
      EXPECT_FALSE(r.all_hold()) << where;
    }
    const RunResult r = RunScenario(sc);
    EXPECT_LE(r.switching.most_in_a_second, 3) << where << "\n" << Summary(r);
    for (const Verdict& v : r.Verdicts())
      EXPECT_TRUE(v.holds) << where << ": " << v.name << ": " << v.detail;
    if (at.x() > 0.447) {
      // A scenario may tighten the limits: 1 switch a second is more than this run does.
      sc.limits.switch_rate = 1;
      const std::vector<Verdict> tight = RunScenario(sc).Verdicts();
      EXPECT_FALSE(Find(tight, "switching")->holds);
    }
  }
}

// A test bench built in code around the tool's start (the ready pose puts it at
// (0.307, 0, 0.470)): one reach, a hold, and the obstacles a test places.
struct Bench {
  Scenario sc;
  std::filesystem::path dir;
  explicit Bench(const std::string& name, const std::string& controllable,
                 const std::string& formula) {
    dir = Scratch(name);
    const auto spec = dir / "spec.yaml";
    std::ofstream(spec) << "task: " << name << "\n"
                        << "uncontrollable:\n  done: the task is done\n"
                        << "controllable:\n"
                        << controllable << "formula: " << formula << "\n";
    sc.source = (dir / "scenario.yaml").string();
    sc.spec = spec.string();
    sc.scene_path = (dir / "scene.yaml").string();
    sc.scene.name = name;
    sc.scene.flags.push_back({.name = "done"});
    sc.scene.observations.push_back(
        {.name = "done", .kind = sim::Observation::Kind::kFlag, .of = "done"});
    sc.duration = 8.0;
  }
  void Obstacle(const std::string& name, const sim::Shape& shape, double margin) {
    sim::Body b;
    b.name = name;
    b.shape = shape;
    b.obstacle = margin;
    sc.scene.bodies.push_back(b);
  }
};

sim::Shape Capsule(const Vec3& center, const Vec3& axis, double half_length, double radius) {
  sim::Shape s;
  s.kind = sim::Shape::Kind::kCapsule;
  s.center = center;
  s.axis = axis;
  s.half_length = half_length;
  s.radius = radius;
  return s;
}

// A capsule across the straight line from the start to the target stops the reach at its
// barrier (the CBF's local minimum): the missed reach is reported stuck, with the keep-out
// that holds it. A via point beside the capsule routes the tool round it in time.
TEST(Verdicts, ABlockedReachIsReportedStuckAndAViaPointRoutesItRound) {
  const Vec3 start(0.30689, 0.0, 0.47028), target(0.55, 0.0, 0.25);
  const Vec3 middle = 0.5 * (start + target);
  for (const bool via : {false, true}) {
    std::ostringstream go;
    go << "  go: {reach: [0.55, 0.0, 0.25], speed: 0.1"
       << (via ? ", via: [[" + std::to_string(middle.x()) + ", 0.25, " +
                     std::to_string(middle.z()) + "]]"
               : std::string())
       << "}\n  wait: hold\n";
    Bench bench(via ? "via" : "blocked", go.str(), "G(!done -> go) & G(done -> wait)");
    // Two pipes side by side across the line (in its vertical plane), 10 cm apart: their
    // keep-outs overlap into a notch the tool runs into and rests in (one round pipe alone
    // lets it slide off round it within a second).
    const Vec3 along = (target - start).normalized();
    const Vec3 across = along.cross(Vec3::UnitY()).normalized();
    bench.Obstacle("pipe_a", Capsule(middle + 0.05 * across, Vec3::UnitY(), 0.1, 0.04), 0.02);
    bench.Obstacle("pipe_b", Capsule(middle - 0.05 * across, Vec3::UnitY(), 0.1, 0.04), 0.02);
    const RunResult r = RunScenario(bench.sc);
    ASSERT_FALSE(r.reaches.empty());
    const ReachEpisode& first = r.reaches.front();
    const std::vector<Verdict> v = r.Verdicts();
    const Verdict* deadlines = Find(v, "STL deadlines");
    ASSERT_NE(deadlines, nullptr);
    if (!via) {
      EXPECT_FALSE(first.met());
      EXPECT_GE(first.stuck_at, 0.0) << deadlines->detail;
      ASSERT_GE(first.stuck_by, 0);
      ASSERT_LT(static_cast<std::size_t>(first.stuck_by), r.obstacle_names.size());
      EXPECT_EQ(r.obstacle_names[static_cast<std::size_t>(first.stuck_by)].rfind("pipe_", 0), 0u);
      EXPECT_NEAR(first.stuck_clearance, 0.0, 0.01);
      EXPECT_GT(first.stuck_distance, 0.1);
      EXPECT_FALSE(deadlines->holds);
      EXPECT_NE(deadlines->detail.find("go (from 0.00 s) stuck 0.19"), std::string::npos)
          << deadlines->detail;
      EXPECT_NE(deadlines->detail.find("held by the barrier of 'pipe_"), std::string::npos)
          << deadlines->detail;
    } else {
      EXPECT_TRUE(first.met()) << deadlines->detail;
      EXPECT_LT(first.stuck_at, 0.0);
      EXPECT_TRUE(deadlines->holds) << deadlines->detail;
      EXPECT_TRUE(Find(v, "safety barriers")->holds) << Find(v, "safety barriers")->detail;
      // Its deadline is the path's length through the via point at the speed.
      const double path = (Vec3(middle.x(), 0.25, middle.z()) - start).norm() +
                          (target - Vec3(middle.x(), 0.25, middle.z())).norm();
      EXPECT_NEAR(first.deadline, path / 0.1, 0.01);
    }
  }
}

// A fixed target beside a box but below its top (the box keeps the tool above the plane
// of its top everywhere) is a located warning when the scenario loads.
TEST(Verdicts, ATargetInsideAKeepOutIsAWarningAtLoad) {
  Bench bench("table", "  go: {reach: [0.55, 0.0, 0.15]}\n  wait: hold\n", "G(!done -> go)");
  sim::Shape box;
  box.kind = sim::Shape::Kind::kBox;
  box.center = Vec3(0.5, 0.35, 0.1);
  box.half = Vec3(0.1, 0.1, 0.1);
  bench.Obstacle("table", box, 0.02);
  auto runner = Runner::Create(bench.sc);
  ASSERT_TRUE(runner.ok()) << Render(runner.diagnostics(), "");
  const std::string text = Render(runner.diagnostics(), "");
  EXPECT_NE(text.find("spec.yaml:5:3: warning: reach 'go': its target [0.55, 0, 0.15] lies 0.07 m "
                      "inside the keep-out of obstacle 'table'"),
            std::string::npos)
      << text;
}

// A push that drives the tool into a keep-out is the push's doing: reported with the push,
// not judged unless the scenario says so. The built-in hold pulls the tool back to where
// it was chosen, which recovers the push.
TEST(Verdicts, AViolationAPushDroveIsBlamedOnThePushAndTheHoldReturns) {
  Bench bench("stand", "  wait: hold\n  go: {reach: [0.5, 0.0, 0.4]}\n", "G(!done -> wait)");
  const Vec3 start(0.30689, 0.0, 0.47028);
  sim::Shape ball;
  ball.kind = sim::Shape::Kind::kSphere;
  ball.center = start + Vec3(0.08, 0, 0);
  ball.radius = 0.05;
  bench.Obstacle("ball", ball, 0.02);  // 1 cm from the tool
  sim::WorldEvent push;
  push.kind = sim::WorldEvent::Kind::kPush;
  push.t = 1.0;
  push.force = Vec3(40, 0, 0);
  push.duration = 0.3;
  bench.sc.events = {push};
  bench.sc.duration = 4.0;
  const RunResult r = RunScenario(bench.sc);
  ASSERT_TRUE(r.pushed_violation.has_value()) << Summary(r);
  EXPECT_LT(r.pushed_violation->barrier, -1e-4);
  EXPECT_EQ(r.pushed_violation->push, 0);
  EXPECT_GE(r.pushed_violation->t, 1.0);
  EXPECT_GE(r.min_barrier_controller, 0.0);
  const std::vector<Verdict> verdicts = r.Verdicts();
  const Verdict* safety = Find(verdicts, "safety barriers");
  ASSERT_NE(safety, nullptr);
  EXPECT_TRUE(safety->holds) << safety->detail;
  EXPECT_NE(safety->detail.find("a push drove it to"), std::string::npos) << safety->detail;
  EXPECT_NE(safety->detail.find("the 40 N push at 1.00 s"), std::string::npos) << safety->detail;
  EXPECT_TRUE(r.all_hold()) << Summary(r);
  // The hold's pose: back within 1 cm of where it was chosen.
  ASSERT_EQ(r.pushes.size(), 1u);
  EXPECT_GE(r.pushes[0].recovered_at, 1.3) << Summary(r);
  EXPECT_LT((r.log.back().x - start).norm(), 0.005);
  // Judged when the scenario asks.
  bench.sc.limits.judge_pushed = true;
  const std::vector<Verdict> judged = RunScenario(bench.sc).Verdicts();
  EXPECT_FALSE(Find(judged, "safety barriers")->holds);
}

// The mannequin's seeds: a visit that began while the robot still waited at the bowl
// (chosen again, already met) was never served, and an entry while present cancelled the
// leaving of one being served. A person who comes while the tool waits at the bowl is
// served there now, and an entry while present changes nothing (and says so: the world's
// tests). Every verdict holds on every one of them.
TEST(Verdicts, TheMannequinVisitsOfIssue26AreServed) {
  Scenario sc = LoadExample("examples/mannequin.yaml");
  sc.scripted.erase(std::remove_if(sc.scripted.begin(), sc.scripted.end(),
                                   [](const sim::WorldEvent& e) { return e.t > 0; }),
                    sc.scripted.end());
  sc.random = RandomEvents{};
  sc.random.push = 3;
  sc.random.choose = 3;
  sc.random.set = 2;
  sc.random.enter = 2;
  sc.random.dry = 1;
  for (const std::uint64_t seed : {20028, 20044, 20054, 20063, 20065, 20081}) {
    sc.random.seed = seed;
    DrawEvents(sc);
    const RunResult r = RunScenario(sc);
    for (const Verdict& v : r.Verdicts())
      EXPECT_TRUE(v.holds) << "seed " << seed << ": " << v.name << ": " << v.detail << "\n"
                           << Summary(r);
    if (seed == 20028) {  // the second visit came while the tool still waited at the bowl
      const auto served = std::find_if(r.goals.begin(), r.goals.end(), [](const auto& g) {
        return g.what == "person served on each visit";
      });
      ASSERT_NE(served, r.goals.end());
      EXPECT_EQ(served->total, 2);
      EXPECT_EQ(served->achieved, 2);
    }
  }
}

// A run cut short lists and judges only the events it reached, and says so.
TEST(Verdicts, ARunCutShortListsNoLaterEventsAndSaysSo) {
  const Scenario sc = LoadExample("examples/whiteboard.yaml");
  RunOptions o;
  o.duration = 5.0;
  const RunResult r = RunScenario(sc, o);
  int later = 0;
  for (const sim::WorldEvent& e : sc.events) later += e.t > 5.0;
  ASSERT_GT(later, 0);
  EXPECT_EQ(r.events_not_reached, later);
  for (const sim::WorldEvent& e : r.events) EXPECT_LE(e.t, 5.0);
  EXPECT_EQ(r.events.size() + static_cast<std::size_t>(later), sc.events.size());
  EXPECT_TRUE(r.pushes.empty());  // the push at 40 s did not happen
  const std::string notes = RunNotes(r);
  EXPECT_NE(notes.find("cut short: 5.0 s of the scenario's 60.0 s"), std::string::npos) << notes;
  const std::vector<Verdict> verdicts = r.Verdicts();
  const Verdict* pushes = Find(verdicts, "pushes recovered");
  ASSERT_NE(pushes, nullptr);
  EXPECT_EQ(pushes->detail.find("not judged"), std::string::npos) << pushes->detail;
  // The report's event table likewise.
  const std::string md = testing::ReadFile(WriteReport(r, Scratch("cut").string()));
  EXPECT_EQ(md.find("push"), md.find("pushes recovered")) << "no push listed";
}

// The scenario's limits, with units, and their errors at their place.
TEST(Verdicts, LimitsAreReadWithTheirUnits) {
  const std::string dir = (testing::SourceDir() / "examples").string();
  auto ok = LoadScenario(
      "spec: whiteboard/whiteboard.yaml\nscene: whiteboard/scene.yaml\n"
      "limits: {switch_rate: 2/s, dwell: 200 ms, pushed_barriers: judge, stuck: 0.5 s}\n",
      dir + "/limits.yaml");
  ASSERT_TRUE(ok.ok()) << Render(ok.diagnostics(), "");
  EXPECT_DOUBLE_EQ(ok.value().limits.switch_rate, 2.0);
  EXPECT_DOUBLE_EQ(ok.value().limits.dwell, 0.2);
  EXPECT_TRUE(ok.value().limits.judge_pushed);
  EXPECT_DOUBLE_EQ(ok.value().limits.stuck_after, 0.5);
  const std::string bad =
      "spec: whiteboard/whiteboard.yaml\nscene: whiteboard/scene.yaml\n"
      "limits: {switch_rate: 2/h, dwell: -1, pushed_barriers: maybe}\n";
  auto r = LoadScenario(bad, dir + "/limits.yaml");
  ASSERT_FALSE(r.ok());
  const std::string text = Render(r.diagnostics(), bad);
  EXPECT_NE(text.find("limits.yaml:3:23: error: 'switch_rate' is a number, optionally with its "
                      "unit (/s, /min): got '2/h'"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("limits.yaml:3:35: error: 'dwell' must be within [0, 3600] (got -1)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("limits.yaml:3:56: error: 'pushed_barriers' is report"), std::string::npos)
      << text;
}

}  // namespace
}  // namespace rtlplan::runtime
