// The recorder on its own, fed plain tick records as the loop would: reach episodes
// met, interrupted, chosen again and unfinished; pushes recovered from or not; the
// tool's clearance from a person; the run's word; the log's rows. Every figure is
// checked against what the records said, and the verdicts follow from them.
#include "rtlplan/runtime/recorder.h"
#include "rtlplan/runtime/report.h"

#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>

#include "rtlplan/sim/scene_world.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::runtime {
namespace {

struct Fixture {
  Scenario sc;
  spec::Spec sp;
  std::unique_ptr<sim::World> world;
  std::vector<sim::Obstacle> obstacles;
  std::unique_ptr<task::Planner> planner;
  task::Assumptions assumptions;
  int give = -1, carry = -1;
  Fixture() {
    auto loaded = LoadScenarioFile((testing::SourceDir() / "examples/handover.yaml").string());
    EXPECT_TRUE(loaded.ok());
    sc = loaded.value();
    sc.events.clear();
    auto spec = spec::LoadSpecFile(sc.spec);
    EXPECT_TRUE(spec.ok());
    sp = spec.value();
    world = sim::MakeSceneWorld(sc.scene);
    obstacles = world->Obstacles();
    planner = std::make_unique<task::Planner>(task::BuildPlannerConfig(sp).value());
    assumptions = task::Assumptions(sp);
    for (std::size_t i = 0; i < sp.behaviours.size(); ++i) {
      if (sp.behaviours[i].name == "give") give = static_cast<int>(i);
      if (sp.behaviours[i].name == "carry") carry = static_cast<int>(i);
    }
  }
};

TickRecord At(long k, int behaviour, const Vec3& x) {
  TickRecord r;
  r.k = k;
  r.t = static_cast<double>(k) * kLoopPeriod;
  r.behaviour = behaviour;
  r.x = r.x_after = x;
  r.out.barrier = 0.5;
  r.out.lyapunov = 1.0;
  return r;
}

TEST(Recorder, BuildsEpisodesPushesClearanceAndTheLogFromTickRecords) {
  Fixture f;
  ASSERT_GE(f.give, 0);
  ASSERT_GE(f.carry, 0);
  const std::string hand = "hand";
  Recorder rec(f.sp, f.sc, *f.world, f.obstacles, 10.0, 10000, 10, "kinematic");
  const Vec3 target(0.6, 0.0, 0.3);
  long k = 0;
  // A reach from 0.2 m away, met at tick 300 (its t* is 1 s).
  for (; k < 500; ++k) {
    TickRecord r = At(k, f.give, target + Vec3(0.2 * (1.0 - k / 400.0), 0, 0));
    if (k == 0) {
      r.switched = true;
      r.reach_started = true;
      r.reach_target = &hand;
      r.reach_epsilon = 0.05;
      r.reach_deadline = 1.0;
      r.x = target + Vec3(0.2, 0, 0);
    }
    r.reach_position = target;
    r.reach_tracked = k < 300;
    r.reach_reached_at = k >= 300 ? 0.3 : -1;
    if (k == 301) r.reach_chosen_again = true;
    if (k % 5 == 0) {
      r.planned = true;
      r.decision.stepped = k > 0;
      r.decision.letter_behaviour = f.give;
    }
    rec.Record(r);
  }
  // Carrying, pushed at t = 0.6 s for 0.1 s; back on the reference from t = 0.8 s.
  sim::WorldEvent push;
  push.kind = sim::WorldEvent::Kind::kPush;
  push.t = 0.6;
  push.duration = 0.1;
  push.force = Vec3(0, 30, 0);
  rec.Event(push, nullptr);
  for (; k < 1000; ++k) {
    TickRecord r = At(k, f.carry, Vec3(0.45, 0, 0.35));
    r.switched = k == 500;
    r.out.lyapunov = k >= 800 ? 1e-5 : 1e-2;
    r.out.barrier = k == 700 ? -0.003 : 0.5;  // one tick inside a barrier: the push's doing
    rec.Record(r);
  }
  // A second reach, interrupted by a switch at t = 1.2 s; a guest arrives.
  sim::WorldEvent enter;
  enter.kind = sim::WorldEvent::Kind::kEnter;
  enter.name = "guest";
  f.world->Apply(enter);
  for (; k < 1300; ++k) {
    const bool second = k < 1200;
    TickRecord r = At(k, second ? f.give : f.carry, Vec3(0.75, 0.0, 0.3));  // near the torso
    r.reach_started = k == 1000;
    r.reach_target = &hand;
    r.reach_epsilon = 0.05;
    r.reach_deadline = 1.0;
    r.reach_position = target;
    r.reach_tracked = second;
    r.switched = k == 1000 || k == 1200;
    r.reach_interrupted = k == 1200;
    rec.Record(r);
  }
  // A third, unfinished when the run ends at 1.5 s.
  for (; k < 1500; ++k) {
    TickRecord r = At(k, f.give, Vec3(0.45, 0, 0.35));
    r.reach_started = k == 1300;
    r.reach_target = &hand;
    r.reach_epsilon = 0.05;
    r.reach_deadline = 1.0;
    r.reach_position = target;
    r.reach_tracked = true;
    r.switched = k == 1300;
    if (k == 1400) r.out.barrier = -0.002;  // and one under the controller alone
    rec.Record(r);
  }
  const RunResult r = rec.Finish(k, 0.01, *f.planner, f.assumptions, 0, 0, *f.world);
  ASSERT_EQ(r.reaches.size(), 3u);
  EXPECT_EQ(r.reaches[0].target, "hand");
  EXPECT_DOUBLE_EQ(r.reaches[0].reached_at, 0.3);
  EXPECT_EQ(r.reaches[0].repeats, 1);
  EXPECT_NEAR(r.reaches[0].min_distance, 0.2 * (1.0 - 299 / 400.0), 1e-12);  // tracked up to 299
  EXPECT_TRUE(r.reaches[0].met());
  EXPECT_TRUE(r.reaches[1].interrupted);
  EXPECT_TRUE(r.reaches[2].unfinished);
  EXPECT_EQ(r.reaches_judged(), 1);
  EXPECT_TRUE(r.deadlines_met());
  ASSERT_EQ(r.pushes.size(), 1u);
  EXPECT_DOUBLE_EQ(r.pushes[0].recovered_at, 0.8);
  EXPECT_DOUBLE_EQ(r.min_barrier, -0.003);
  EXPECT_DOUBLE_EQ(r.min_barrier_controller, -0.002);
  ASSERT_TRUE(r.pushed_violation.has_value());
  EXPECT_DOUBLE_EQ(r.pushed_violation->barrier, -0.003);
  EXPECT_DOUBLE_EQ(r.pushed_violation->t, 0.7);
  EXPECT_EQ(r.pushed_violation->push, 0);
  EXPECT_EQ(r.switches.size(), 5u);  // at 0, 0.5, 1.0, 1.2 and 1.3 s
  EXPECT_EQ(r.letters.size(), 99u);  // ticks 5, 10, ..., 495
  EXPECT_EQ(r.log.size(), 150u);     // every 10th of 1,500 ticks
  EXPECT_DOUBLE_EQ(r.log[30].t, 0.3);
  // The torso: a capsule of radius 0.15 about x = 0.98, 5 cm margin: 0.75 is 0.08 m off.
  EXPECT_NEAR(r.min_person_distance, 0.08, 1e-12);
  EXPECT_NEAR(r.min_person_clearance, 0.03, 1e-12);
  // The verdicts follow: the controller broke the barrier once, everything else held.
  bool barrier_seen = false;
  for (const Verdict& v : r.Verdicts()) {
    if (v.name == "safety barriers") {
      barrier_seen = true;
      EXPECT_FALSE(v.holds);
    } else if (v.name == "STL deadlines" || v.name == "pushes recovered" ||
               v.name == "distance to people") {
      EXPECT_TRUE(v.holds) << v.name << ": " << v.detail;
    }
  }
  EXPECT_TRUE(barrier_seen);
  EXPECT_FALSE(r.all_hold());
}

}  // namespace
}  // namespace rtlplan::runtime

namespace rtlplan::runtime {
namespace {

// The controller's time per tick: the first tick apart, the distribution over the others,
// the ticks over the 1 ms period counted, the longest slow ones kept longest first with
// their cause, and the sentence on the longest saying why it was long.
TEST(Recorder, TimesTheControllerAndSaysWhyTheLongestTickWasLong) {
  Fixture f;
  Recorder rec(f.sp, f.sc, *f.world, f.obstacles, 2.0, 2000, 10, "kinematic");
  for (long k = 0; k < 2000; ++k) {
    TickRecord r = At(k, f.carry, Vec3(0.45, 0, 0.35));
    r.compute.us = k == 0 ? 900.0f : 1.0f + 0.001f * static_cast<float>(k % 7);
    if (k % 100 == 50) {  // twenty slow ticks: two over the period, preempted
      r.compute.us = k == 1050 || k == 1550 ? 1500.0f + static_cast<float>(k) : 30.0f;
      r.compute.slow = true;
      r.compute.cause = r.compute.us > 1000 ? TickCause::kPreempted : TickCause::kPageFaults;
    }
    rec.Record(r);
  }
  ThreadUsage usage;
  usage.involuntary_switches = 7;
  usage.page_faults = 3;
  const RunResult r = rec.Finish(2000, 0.01, *f.planner, f.assumptions, 0, 0, *f.world, usage);
  const LoopTiming& t = r.timing;
  EXPECT_FLOAT_EQ(t.first_us, 900.0f);  // not in the distribution
  EXPECT_NEAR(t.p50_us, 1.003, 0.004);
  EXPECT_FLOAT_EQ(t.max_us, 3050.0f);
  EXPECT_DOUBLE_EQ(t.max_at, 1.55);
  EXPECT_EQ(t.max_cause, TickCause::kPreempted);
  EXPECT_EQ(t.over_period, 2);
  EXPECT_EQ(t.slow, 20);
  EXPECT_EQ(t.slow_preempted, 2);
  EXPECT_EQ(t.slow_page_faults, 18);
  ASSERT_EQ(t.longest.size(), LoopTiming::kListed);
  EXPECT_FLOAT_EQ(t.longest[0].us, 3050.0f);
  EXPECT_FLOAT_EQ(t.longest[1].us, 2550.0f);
  EXPECT_EQ(t.longest[2].cause, TickCause::kPageFaults);
  EXPECT_EQ(t.involuntary_switches, 7);
  const std::string why = t.Explain();
  EXPECT_NE(why.find("3050.0 µs max at 1.550 s"), std::string::npos) << why;
  EXPECT_NE(why.find("preempted"), std::string::npos) << why;
  EXPECT_NE(why.find("7 involuntary context switches"), std::string::npos) << why;
  // Within 10x the median: said so, and nothing more.
  LoopTiming quiet;
  quiet.p50_us = 1.0;
  quiet.max_us = 9.0;
  EXPECT_NE(quiet.Explain().find("within 10x the median"), std::string::npos);
  quiet.max_us = 15.0;  // over 10x, under the slow threshold: not looked into
  EXPECT_NE(quiet.Explain().find("not looked into"), std::string::npos) << quiet.Explain();
}

// The timer itself: a tick that touches 64 MB of fresh memory for the first time is slow and
// blamed on page faults (or on the OS, had it preempted the thread meanwhile), never on the
// controller; a quick tick is not looked into.
// A behaviour's name with a comma or a quote stays one field of the CSV log.
TEST(Log, ANameWithACommaOrAQuoteIsOneField) {
  RunResult r;
  r.behaviours = {"w,left", "say \"hi\""};
  LogRecord a, b, c;
  a.behaviour = 0;
  b.behaviour = 1;
  c.behaviour = -1;
  r.log = {a, b, c};
  const auto path = std::filesystem::temp_directory_path() /
                    ("rtlplan_log_quoting_" + std::to_string(::getpid()) + ".csv");
  WriteLog(r, path.string());
  const std::string csv = testing::ReadFile(path);
  EXPECT_NE(csv.find(",\"w,left\","), std::string::npos) << csv;
  EXPECT_NE(csv.find(",\"say \"\"hi\"\"\","), std::string::npos) << csv;
  EXPECT_NE(csv.find(",hold,"), std::string::npos) << csv;
  std::filesystem::remove(path);
}

TEST(TickTimer, BlamesASlowTickOnPageFaultsOrTheOsNotTheController) {
  TickTimer timer;
  timer.Arm();
  timer.Begin();
  const TickTimer::Tick quick = timer.End();
  EXPECT_GE(quick.us, 0.0f);
  EXPECT_EQ(quick.slow, quick.us > kSlowTickUs);
  constexpr std::size_t kBytes = std::size_t{64} << 20;
  std::unique_ptr<char[]> fresh(new char[kBytes]);
  timer.Begin();
  for (std::size_t i = 0; i < kBytes; i += 4096) fresh[i] = static_cast<char>(i);
  const TickTimer::Tick tick = timer.End();
  EXPECT_TRUE(tick.slow) << tick.us << " µs";
  EXPECT_NE(tick.cause, TickCause::kController);
  EXPECT_GE(timer.Totals().page_faults, 16384 / 2);
  EXPECT_STREQ(TickCauseName(TickCause::kPreempted), "preempted");
  EXPECT_STREQ(TickCauseName(TickCause::kPageFaults), "page faults");
}

}  // namespace
}  // namespace rtlplan::runtime
