// The closed loop end to end on the kinematic plant: the paper's two scenarios,
// with their verdicts, and seeded random event schedules with zero violations.
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "rtlplan/ds/motion_model.h"
#include "rtlplan/runtime/report.h"
#include "rtlplan/runtime/runner.h"
#include "rtlplan/sim/mujoco_sim.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::runtime {
namespace {

// A folder of this test process's own: the suite runs tests in parallel (ctest -j), and
// two suites may share a machine, so a fixed /tmp name would be written by several at once.
std::filesystem::path Scratch(const std::string& name) {
  return std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
}

RunResult RunFile(const std::string& name, const RunOptions& options = {}) {
  auto sc = LoadScenarioFile((testing::SourceDir() / name).string());
  EXPECT_TRUE(sc.ok()) << Render(sc.diagnostics(), "");
  auto runner = Runner::Create(sc.value());
  EXPECT_TRUE(runner.ok()) << Render(runner.diagnostics(), "");
  return runner.value()->Run(options);
}

// Every verdict of the run holds; the failing ones are named, with the report.
// A goal the world counted: (achieved, total), or (-1, -1) when it has none such.
std::pair<int, int> Goal(const RunResult& r, const std::string& what) {
  for (const sim::WorldGoal& g : r.goals) {
    if (g.what == what) return {g.achieved, g.total};
  }
  return {-1, -1};
}

void ExpectClean(const RunResult& r, const std::string& what) {
  if (!r.all_hold()) {
    const auto dir = Scratch("rtlplan_failed_run");
    std::cout << "report of the failed run: " << WriteReport(r, dir.string()) << "\n";
    WriteLog(r, (dir / "log.csv").string());
  }
  for (const Verdict& v : r.Verdicts())
    EXPECT_TRUE(v.holds) << what << ": " << v.name << ": " << v.detail;
}

// The report's verdict figures agree with its own tables (never "STL deadlines met:
// 1 of 1" printed above a table that says "interrupted").
void ExpectReportConsistent(const RunResult& r, const std::string& what) {
  const auto dir = Scratch("rtlplan_report_check");
  const std::string md = testing::ReadFile(WriteReport(r, dir.string()));
  // Rows of the reach table: met ones show a time and a margin.
  const std::size_t table = md.find("## Reach tasks (STL)");
  ASSERT_NE(table, std::string::npos);
  const std::size_t end = md.find("\n## ", table + 1);
  std::istringstream rows(md.substr(table, end - table));
  std::string line;
  int met = 0, judged = 0, rows_seen = 0;
  while (std::getline(rows, line)) {
    if (line.rfind("| ", 0) != 0 || line.find("| behaviour |") == 0) continue;
    ++rows_seen;
    if (line.find("not judged") != std::string::npos) continue;
    ++judged;
    if (line.find("missed") == std::string::npos) ++met;
  }
  EXPECT_EQ(rows_seen, static_cast<int>(r.reaches.size())) << what;
  EXPECT_EQ(met, r.reaches_met()) << what;
  EXPECT_EQ(judged, r.reaches_judged()) << what;
  const std::string figures = "| STL deadlines | " +
                              std::string(r.deadlines_met() ? "**yes**" : "**no**") + " | " +
                              std::to_string(met) + " of " + std::to_string(judged) + " met";
  EXPECT_NE(md.find(figures), std::string::npos) << what << ": " << figures;
  // Pushes: the table's recovered rows and the verdict's count.
  int recovered = 0, judged_pushes = 0;
  for (const PushRecovery& p : r.pushes) {
    recovered += p.recovered_at >= 0;
    judged_pushes += p.judged;
  }
  EXPECT_NE(md.find("| pushes recovered | " +
                    std::string(recovered == judged_pushes ? "**yes**" : "**no**") + " | " +
                    std::to_string(recovered) + " of " + std::to_string(judged_pushes)),
            std::string::npos)
      << what;
}

// Every figure of the report is a figure a paper can take: axes labelled with their
// units, ticks on both axes, a legend where there are several things, and a PDF beside
// each SVG with the same texts.
TEST(Report, EveryFigureHasAxesLabelsWithUnitsTicksAndAPdf) {
  RunOptions options;
  options.duration = 14.0;
  const RunResult r = RunFile("examples/kitchen.yaml", options);
  const auto dir = Scratch("rtlplan_report_figures");
  WriteReport(r, dir.string(), {.width_in = 3.5, .pdf = true});
  struct Expect {
    const char* file;
    std::vector<const char*> labels;  // axis labels, each with its unit
  };
  for (const Expect& e : std::vector<Expect>{
           {"path", {">x (m)</text>", ">y (m)</text>", ">person 'cook'</text>", ">stains</text>"}},
           {"timeline", {">time (s)</text>", ">hold</text>", ">stir</text>"}},
           {"barriers", {">time (s)</text>", ">B(x) (m)</text>", ">B(x, t) (m²)</text>"}},
           {"lyapunov", {">time (s)</text>", ">|e| = √V (m)</text>", ">η (m²/s)</text>"}},
           {"force", {">time (s)</text>", ">|F| (N)</text>"}},
       }) {
    SCOPED_TRACE(e.file);
    const std::string svg = testing::ReadFile(dir / (std::string(e.file) + ".svg"));
    for (const char* label : e.labels) EXPECT_NE(svg.find(label), std::string::npos) << label;
    // 3.5 in wide, 7.5 pt text: set at its size in one column.
    EXPECT_NE(svg.find("width=\"252pt\""), std::string::npos);
    EXPECT_NE(svg.find("font-size=\"7.5\""), std::string::npos);
    // Ticks: at least three labelled on the time axis of every time plot.
    if (std::string(e.file) != "path") {
      int ticks = 0;
      for (const char* t : {">0</text>", ">2</text>", ">4</text>", ">5</text>", ">6</text>",
                            ">8</text>", ">10</text>", ">12</text>", ">14</text>"})
        ticks += svg.find(t) != std::string::npos;
      EXPECT_GE(ticks, 3);
    }
    const std::string pdf = testing::ReadFile(dir / (std::string(e.file) + ".pdf"));
    EXPECT_EQ(pdf.rfind("%PDF-1.4", 0), 0u);
    EXPECT_NE(pdf.find("%%EOF"), std::string::npos);
    EXPECT_TRUE(pdf.find("(time \\(s\\)) Tj") != std::string::npos ||
                pdf.find("(x \\(m\\)) Tj") != std::string::npos);
  }
}

TEST(ClosedLoop, WhiteboardFig4) {
  const RunResult r = RunFile("examples/whiteboard.yaml");
  std::cout << Summary(r);
  ExpectClean(r, "whiteboard");
  EXPECT_EQ(Goal(r, "stains removed on board"), std::make_pair(1, 1));
  EXPECT_EQ(Goal(r, "eraser picked up after each drop"), std::make_pair(1, 1));
  EXPECT_GT(r.world.contact_time, 20.0);  // wiping is done in contact
  // The sequence of Fig. 4: left, right, to the stain, wipe it, right, to the eraser, ...
  std::vector<std::string> order;
  for (const auto& [t, b] : r.switches) {
    const std::string name = b < 0 ? "hold" : r.behaviours[static_cast<std::size_t>(b)];
    if (order.empty() || order.back() != name) order.push_back(name);
  }
  const std::vector<std::string> want = {"wleft",  "wright", "sp",     "wstain",
                                         "wright", "ep",     "wright", "wleft"};
  EXPECT_EQ(order, want);
  int recovered = 0;
  for (const auto& p : r.pushes) recovered += p.recovered_at >= 0;
  EXPECT_EQ(recovered, static_cast<int>(r.pushes.size()));
}

// A stroke run once (ds::StrokeMotion, what `rtlplan learn --stroke once` makes) in
// closed loop: the kitchen's scoop bound to a 40 cm stroke, from the ready pose; the
// tool comes onto it, runs it and rests at its end.
TEST(ClosedLoop, AStrokeRunOnceRestsAtItsEnd) {
  const std::filesystem::path dir = Scratch("rtlplan_stroke_loop");
  std::filesystem::create_directories(dir);
  std::vector<Vec3> stroke;
  for (int i = 0; i < 200; ++i) {
    const double u = 0.5 - 0.5 * std::cos(std::numbers::pi * i / 199.0);
    stroke.emplace_back(0.45 + 0.05 * std::sin(std::numbers::pi * u), -0.2 + 0.4 * u, 0.3);
  }
  ds::SaveMotionModel((dir / "stroke").string(), ds::StrokeMotion(stroke, 3.0, 20.0));
  const std::string root = testing::SourceDir().string();
  {
    std::ofstream f(dir / "scenario.yaml");
    f << "name: a stroke run once\nspec: " << root
      << "/examples/kitchen/kitchen.yaml\nscene: " << root
      << "/examples/kitchen/scene.yaml\nduration: 7\nmotions:\n  stir: " << root
      << "/examples/models/stir.json\n  scoop: " << (dir / "stroke.json").string()
      << "\n  wipe_spill: {model: " << root << "/examples/models/wipe_spill.json, at: spill}\n";
  }
  auto sc = LoadScenarioFile((dir / "scenario.yaml").string());
  ASSERT_TRUE(sc.ok()) << Render(sc.diagnostics(), "");
  auto runner = Runner::Create(sc.value());
  ASSERT_TRUE(runner.ok()) << Render(runner.diagnostics(), "");
  const RunResult r = runner.value()->Run();
  EXPECT_TRUE(r.all_hold()) << Summary(r);
  const int scoop = runner.value()->spec().BehaviourIndex("scoop");
  int rows = 0;
  for (const LogRecord& rec : r.log) {
    if (rec.t < 5.0) continue;
    ++rows;
    EXPECT_EQ(rec.behaviour, scoop) << "t = " << rec.t;
    EXPECT_LT((rec.x - stroke.back()).norm(), 0.005) << "t = " << rec.t;
  }
  EXPECT_GT(rows, 150);
  // On the way: it passed the stroke's middle.
  double closest = 1e9;
  for (const LogRecord& rec : r.log) closest = std::min(closest, (rec.x - stroke[100]).norm());
  EXPECT_LT(closest, 0.01);
  std::filesystem::remove_all(dir);
}

// The cooking task in full pose, on a plant: every verdict holds; scoop, carry and drop
// each reach their orientation (within 0.1 rad) by their deadline, round after round; and
// while the pan is hot the spoon stirs it following the learned turning loop: the tool's
// orientation, from the logged joints through the arm's kinematics, against the loop's
// orientation at the phase of the tool's position, within `stir_tolerance` rad from 2 s
// into each stir. Returns the worst stir error (rad).
double ExpectCooking(const std::string& plant, double stir_tolerance) {
  auto sc = LoadScenarioFile((testing::SourceDir() / "examples/cooking.yaml").string());
  EXPECT_TRUE(sc.ok()) << Render(sc.diagnostics(), "");
  Scenario scenario = sc.value();
  scenario.plant = plant;
  auto runner = Runner::Create(scenario);
  EXPECT_TRUE(runner.ok()) << Render(runner.diagnostics(), "");
  const RunResult r = runner.value()->Run();
  std::cout << Summary(r);
  ExpectClean(r, "cooking on " + plant);
  ExpectReportConsistent(r, "cooking on " + plant);
  std::map<std::string, int> met;
  for (const ReachEpisode& e : r.reaches) {
    EXPECT_NEAR(e.angle_tolerance, 0.1, 1e-12) << e.target;  // every reach has an orientation
    if (e.judged() && e.met()) ++met[r.behaviours[static_cast<std::size_t>(e.behaviour)]];
  }
  EXPECT_GE(met["scoop"], 3) << plant;
  EXPECT_GE(met["carry"], 3) << plant;
  EXPECT_GE(met["drop"], 3) << plant;
  const auto model =
      ds::LoadMotionModel((testing::SourceDir() / "examples/models/pan_stir.json").string());
  EXPECT_TRUE(model.ok());
  const auto& stir = dynamic_cast<const ds::FourierCurve&>(*model.value().motion);
  EXPECT_TRUE(stir.full_pose());
  const control::PandaModel arm(0.12);  // the plants' tool (docs/robot.md)
  int stir_index = -1;
  for (std::size_t b = 0; b < r.behaviours.size(); ++b)
    if (r.behaviours[b] == "stir") stir_index = static_cast<int>(b);
  double since = -1, worst = 0;
  int rows = 0;
  for (const LogRecord& rec : r.log) {
    if (rec.behaviour != stir_index) {
      since = -1;
      continue;
    }
    if (since < 0) since = rec.t;
    if (rec.t < since + 2.0) continue;
    Quat qd;
    Vec3 wd;
    stir.Orientation(stir.ClosestPhase(rec.x), qd, wd);
    const double e = OrientationError(qd, Quat(arm.Kinematics(rec.q).rotation)).norm();
    worst = std::max(worst, e);
    ++rows;
  }
  EXPECT_GT(rows, 2000) << plant;  // two stirs, 14 s and 12 s long, logged every 10 ms
  EXPECT_LT(worst, stir_tolerance) << plant;
  return worst;
}

TEST(ClosedLoop, CookingInFullPose) {
  std::cout << "worst stir error " << ExpectCooking("kinematic", 0.05) << " rad\n";
}

TEST(ClosedLoop, MannequinFig5) {
  const RunResult r = RunFile("examples/mannequin.yaml");
  std::cout << Summary(r);
  ExpectClean(r, "mannequin");
  EXPECT_EQ(Goal(r, "person served on each visit"), std::make_pair(1, 1));
  EXPECT_GT(r.world.contact_time, 10.0);
}

}  // namespace
}  // namespace rtlplan::runtime

namespace rtlplan::runtime {
namespace {

// Seeded random schedules: stains anywhere on the board, drops, pushes, changes of
// mind (whiteboard); gestures, a person, dry towels, pushes (mannequin). Zero
// violations: every verdict of every run holds (the spec on the run's word, every
// deadline met, every barrier non-negative, the world's goals, every push recovered
// from), and each report's figures agree with its tables.
void RandomSchedules(const std::string& file, RandomEvents random) {
  // 50 schedules per task on the release build, 20 under the sanitizers (the dev build).
  const testing::PropertyRun run(50, 20);
  auto loaded = LoadScenarioFile((testing::SourceDir() / file).string());
  ASSERT_TRUE(loaded.ok());
  Scenario sc = loaded.value();
  sc.scripted.erase(std::remove_if(sc.scripted.begin(), sc.scripted.end(),
                                   [](const sim::WorldEvent& e) { return e.t > 0; }),
                    sc.scripted.end());  // keep only the initial choice
  int reaches = 0, pushes = 0;
  for (int i = 0; i < run.count(); ++i) {
    random.seed = run.rng(i)();
    sc.random = random;
    DrawEvents(sc);
    auto r = Runner::Create(sc);
    ASSERT_TRUE(r.ok()) << Render(r.diagnostics(), "");
    const RunResult res = r.value()->Run();
    std::string why = run.Reproduce(i) + "\n" + Summary(res);
    if (!res.all_hold()) {
      const auto dir = Scratch("rtlplan_failed_" + sc.scene.name);
      why += "report: " + WriteReport(res, dir.string());
      WriteLog(res, (dir / "log.csv").string());
    }
    // Every verdict: the spec, deadlines, barriers, the planner, the QPs, the world's
    // goals and every push recovered from.
    for (const Verdict& v : res.Verdicts())
      ASSERT_TRUE(v.holds) << v.name << ": " << v.detail << "\n" << why;
    ExpectReportConsistent(res, why);
    pushes += static_cast<int>(res.pushes.size());
    reaches += res.reaches_met();
  }
  EXPECT_GT(reaches, run.count());  // the schedules exercise the STL tasks
  EXPECT_GT(pushes, run.count());
}

TEST(ClosedLoopProperty, WhiteboardRandomSchedules) {
  RandomEvents r;
  r.stain = 2;
  r.drop = 1;
  r.push = 2;
  r.choose = 3;
  RandomSchedules("examples/whiteboard.yaml", r);
}

TEST(ClosedLoopProperty, MannequinRandomSchedules) {
  RandomEvents r;
  r.set = 1;
  r.enter = 1;
  r.dry = 1;
  r.push = 2;
  r.choose = 3;
  RandomSchedules("examples/mannequin.yaml", r);
}

// Tasks written only as files: the oven rings early, spills, the pan heats and cools,
// the cook's hand comes, wanders and leaves (kitchen); guests come and hold out a hand
// that moves, cups are knocked out (handover).
// Full pose: the pan heats and cools at random and the spoon is pushed (while it scoops,
// carries, tips or stirs); every reach still meets its orientation by its deadline.
TEST(ClosedLoopProperty, CookingRandomSchedules) {
  RandomEvents r;
  r.push = 3;
  r.set = 3;
  RandomSchedules("examples/cooking.yaml", r);
}

TEST(ClosedLoopProperty, KitchenRandomSchedules) {
  RandomEvents r;
  r.stain = 2;
  r.push = 2;
  r.set = 2;
  r.enter = 2;
  r.move = 4;
  r.dry = 1;
  RandomSchedules("examples/kitchen.yaml", r);
}

TEST(ClosedLoopProperty, HandoverRandomSchedules) {
  RandomEvents r;
  r.enter = 3;
  r.move = 4;
  r.drop = 1;
  r.push = 2;
  RandomSchedules("examples/handover.yaml", r);
}

}  // namespace
}  // namespace rtlplan::runtime

namespace rtlplan::runtime {
namespace {

// The same scenarios with full dynamics: MuJoCo, the passive-DS controller, real
// contact (skipped without MuJoCo).
RunResult RunOn(const std::string& file, const std::string& plant, std::uint64_t seed = 0) {
  auto sc = LoadScenarioFile((testing::SourceDir() / file).string());
  EXPECT_TRUE(sc.ok());
  Scenario s = sc.value();
  s.plant = plant;
  if (seed != 0) {
    s.random = RandomEvents{};
    s.random.seed = seed;
    const bool board = s.scene.BodyIndex("board") >= 0;
    s.random.stain = board ? 1 : 0;
    s.random.drop = board ? 1 : 0;
    s.random.push = 2;
    s.random.choose = 2;
    s.random.set = board ? 0 : 1;
    s.random.enter = board ? 0 : 1;
    DrawEvents(s);
  }
  auto runner = Runner::Create(s);
  EXPECT_TRUE(runner.ok()) << Render(runner.diagnostics(), "");
  return runner.value()->Run();
}

TEST(ClosedLoopMujoco, WhiteboardAndMannequin) {
  if (!sim::MujocoAvailable()) GTEST_SKIP() << "built without MuJoCo";
  const RunResult w = RunOn("examples/whiteboard.yaml", "mujoco");
  std::cout << Summary(w);
  ExpectClean(w, "whiteboard on MuJoCo");
  EXPECT_EQ(Goal(w, "stains removed on board"), std::make_pair(1, 1));
  EXPECT_EQ(Goal(w, "eraser picked up after each drop"), std::make_pair(1, 1));
  EXPECT_GT(w.world.contact_time, 20.0);
  const RunResult m = RunOn("examples/mannequin.yaml", "mujoco");
  std::cout << Summary(m);
  ExpectClean(m, "mannequin on MuJoCo");
  EXPECT_EQ(Goal(m, "person served on each visit"), std::make_pair(1, 1));
  EXPECT_GT(m.world.contact_time, 10.0);
}

// The tasks written only as files, scripted and on seeded random schedules.
RunResult RunRandomOn(const std::string& file, RandomEvents random) {
  auto sc = LoadScenarioFile((testing::SourceDir() / file).string());
  EXPECT_TRUE(sc.ok());
  Scenario s = sc.value();
  s.plant = "mujoco";
  s.scripted.clear();
  s.random = random;
  DrawEvents(s);
  auto runner = Runner::Create(s);
  EXPECT_TRUE(runner.ok()) << Render(runner.diagnostics(), "");
  return runner.value()->Run();
}

TEST(ClosedLoopMujoco, CookingInFullPose) {
  if (!sim::MujocoAvailable()) GTEST_SKIP() << "built without MuJoCo";
  std::cout << "worst stir error " << ExpectCooking("mujoco", 0.08) << " rad\n";
}

TEST(ClosedLoopMujoco, KitchenAndHandover) {
  if (!sim::MujocoAvailable()) GTEST_SKIP() << "built without MuJoCo";
  const RunResult k = RunOn("examples/kitchen.yaml", "mujoco");
  ExpectClean(k, "kitchen on MuJoCo");
  EXPECT_EQ(Goal(k, "stains removed on counter"), std::make_pair(1, 1));
  const RunResult h = RunOn("examples/handover.yaml", "mujoco");
  ExpectClean(h, "handover on MuJoCo");
  EXPECT_EQ(Goal(h, "guest served on each visit"), std::make_pair(2, 2));
  EXPECT_EQ(Goal(h, "cup picked up after each drop and each handover"), std::make_pair(3, 3));
}

// Ten seeded random schedules per task on MuJoCo (two on the sanitized dev build), zero
// violations. The mannequin's
// legs and hands are barriers now, so a switch no longer drives the pad into them.
TEST(ClosedLoopMujoco, RandomSchedulesOfEveryTask) {
  if (!sim::MujocoAvailable()) GTEST_SKIP() << "built without MuJoCo";
  const testing::PropertyRun run(10, 2);  // 2 under the sanitizers (the dev build)
  for (int i = 0; i < run.count(); ++i) {
    const std::uint64_t seed = run.rng(i)();
    RandomEvents kr;
    kr.seed = seed;
    kr.stain = 1;
    kr.push = 2;
    kr.set = 2;
    kr.enter = 1;
    kr.move = 3;
    kr.dry = 1;
    ExpectClean(RunRandomOn("examples/kitchen.yaml", kr), "kitchen " + run.Reproduce(i));
    RandomEvents hr;
    hr.seed = seed;
    hr.enter = 2;
    hr.move = 3;
    hr.drop = 1;
    hr.push = 2;
    ExpectClean(RunRandomOn("examples/handover.yaml", hr), "handover " + run.Reproduce(i));
    RandomEvents mr;
    mr.seed = seed;
    mr.set = 1;
    mr.enter = 1;
    mr.dry = 1;
    mr.push = 2;
    mr.choose = 3;
    ExpectClean(RunRandomOn("examples/mannequin.yaml", mr), "mannequin " + run.Reproduce(i));
    RandomEvents cr;
    cr.seed = seed;
    cr.set = 3;
    cr.push = 3;
    ExpectClean(RunRandomOn("examples/cooking.yaml", cr), "cooking " + run.Reproduce(i));
  }
}

TEST(ClosedLoopMujoco, WhiteboardRandomSchedules) {
  if (!sim::MujocoAvailable()) GTEST_SKIP() << "built without MuJoCo";
  const testing::PropertyRun run(10, 2);  // 2 under the sanitizers (the dev build)
  for (int i = 0; i < run.count(); ++i) {
    const RunResult r = RunOn("examples/whiteboard.yaml", "mujoco", run.rng(i)() | 1);
    ExpectClean(r, "whiteboard " + run.Reproduce(i));
  }
}

}  // namespace
}  // namespace rtlplan::runtime
