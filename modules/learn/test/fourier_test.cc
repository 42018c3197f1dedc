// The Fourier method on the synthetic demos of every motion of the example recipe
// files: fit, cycle, period, the report and the plot, and the model file it writes.
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <numbers>

#include "example_patterns.h"
#include "rtlplan/ds/motion_model.h"
#include "rtlplan/ds/npy.h"
#include "rtlplan/learn/evaluate.h"
#include "rtlplan/learn/learn.h"
#include "rtlplan/learn/synthetic.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::learn {
namespace {

TEST(LearnFourier, FitsEveryMotionWithAnAttractingCycle) {
  const std::vector<MotionPattern> patterns = test::ExamplePatterns();
  ASSERT_EQ(patterns.size(), 6u);
  for (const MotionPattern& m : patterns) {
    const auto demos = GenerateDemonstrations(m, 3, 1);
    const ds::FourierCurve curve = LearnFourier(demos, {.harmonics = 20, .gain = 20.0});
    const MotionReport r = EvaluateMotion(curve, demos, {.perturbation = 0.03, .starts = 6});
    for (const double e : r.rmse) EXPECT_LT(e, 0.005) << m.name;
    EXPECT_LT(r.path_distance_max, 0.006) << m.name;
    EXPECT_EQ(r.diverged, 0) << m.name;
    EXPECT_NEAR(r.period, r.demo_period, 0.01 * r.demo_period) << m.name;
  }
}

TEST(LearnFourier, DemosStartingAnywhereOnTheLoopAreAlignedInPhase) {
  const auto demos = GenerateDemonstrations(test::ExamplePattern("wipe_right"), 2, 3);
  // The second demo starts 60 of its 199 intervals later on the loop.
  ds::Demonstration late = demos[1];
  const std::size_t n = late.position.size() - 1;
  for (std::size_t i = 0; i < n; ++i) late.position[i] = demos[1].position[(i + 60) % n];
  late.position[n] = late.position[0];
  // late(φ) = demo(φ + 60/199), so late lags by 1 − 60/199 (late(φ + shift) = demo(φ)).
  EXPECT_NEAR(PhaseShift(demos[0], late), 1.0 - 60.0 / 199.0, 1.0 / 256 + 1.0 / 199);
  EXPECT_NEAR(PhaseShift(demos[0], demos[1]), 0.0, 2.0 / 256);
  const std::vector<ds::Demonstration> mixed = {demos[0], late};
  const auto rmse = [&](bool align) {
    const ds::FourierCurve c = LearnFourier(mixed, {.harmonics = 15, .align_phases = align});
    const MotionReport r = EvaluateMotion(c, mixed, {.starts = 2, .periods = 1});
    return std::max(r.rmse[0], r.rmse[1]);
  };
  EXPECT_LT(rmse(true), 0.005);
  EXPECT_GT(rmse(false), 0.02);  // fitted as one curve, the two phases blur the loop
}

TEST(LearnFourier, ReportPlotAndModelFile) {
  const auto demos = GenerateDemonstrations(test::ExamplePattern("wipe_right"), 2, 5);
  const ds::FourierCurve curve = LearnFourier(demos, {.harmonics = 12});
  const MotionReport r = EvaluateMotion(curve, demos, {.starts = 3, .periods = 2});
  const std::string text = FormatReport(r);
  EXPECT_NE(text.find("RMSE"), std::string::npos);
  EXPECT_NE(text.find("period"), std::string::npos);
  const std::string svg = PlotSvg(curve, demos, r, "wipe_right & co <test>");
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_EQ(std::count(svg.begin(), svg.end(), '<') - std::count(svg.begin(), svg.end(), '>'), 0);
  EXPECT_NE(svg.find("&amp; co &lt;test&gt;"), std::string::npos);
  EXPECT_GE(std::count(svg.begin(), svg.end(), 'p'), 5);
  const auto dir = std::filesystem::temp_directory_path() /
                   ("rtlplan_fourier_model_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  ds::SaveMotionModel((dir / "wipe").string(), curve, "{\"method\": \"fourier\"}");
  const auto back = ds::LoadMotionModel((dir / "wipe.json").string());
  ASSERT_TRUE(back.ok());
  EXPECT_LT(
      (back.value().motion->Velocity(demos[0].position[10]) - curve.Velocity(demos[0].position[10]))
          .norm(),
      1e-12);
}

TEST(Learn, TheWholeCallChecksFitsReportsAndRecords) {
  const auto demos = GenerateDemonstrations(test::ExamplePattern("wipe_right"), 2, 5);
  LearnOptions o;
  o.method = "fourier";
  o.harmonics = 12;
  const auto r = Learn(demos, o);
  ASSERT_TRUE(r.ok()) << r.diagnostics()[0].message;
  const LearnedModel& m = r.value();
  EXPECT_EQ(m.method, "fourier");
  ASSERT_EQ(m.report.rmse.size(), 2u);
  for (const double e : m.report.rmse) EXPECT_LT(e, 0.005);
  EXPECT_NE(m.training_json.find("\"harmonics\":12"), std::string::npos);
  EXPECT_NE(m.training_json.find("\"rmse_m\""), std::string::npos);
  // Bad options and demos are diagnostics, never a throw.
  const std::vector<std::function<void(LearnOptions&)>> wrong = {[](LearnOptions& b) { b.method = "spline"; },
                                                                 [](LearnOptions& b) { b.harmonics = -1; },
                                                                 [](LearnOptions& b) { b.gain = std::nan(""); },
                                                                 [](LearnOptions& b) { b.batch = 0; },
                                                                 [](LearnOptions& b) { b.push_sigma = -1; },
                                                                 [](LearnOptions& b) { b.look_ahead = 100000; }};
  for (const auto& make : wrong) {
    LearnOptions bad = o;
    make(bad);
    EXPECT_EQ(CheckLearnOptions(bad).size(), 1u);
    const auto f = Learn(demos, bad);
    ASSERT_FALSE(f.ok());
    EXPECT_FALSE(f.diagnostics().empty());
  }
  EXPECT_FALSE(Learn({}, o).ok());
  auto uneven = demos;
  uneven[1] = ds::Resample(uneven[1], 50);
  EXPECT_FALSE(Learn(uneven, o).ok());
  auto short_demos = demos;
  for (auto& d : short_demos) d = ds::Resample(d, 8);  // fewer than 2H+1 samples for H = 12
  const auto f = Learn(short_demos, o);
  ASSERT_FALSE(f.ok());
}

TEST(Learn, DemosGivenTwiceAreLearnedFromOnce) {
  const auto demos = GenerateDemonstrations(test::ExamplePattern("wipe_right"), 2, 5);
  std::vector<ds::Demonstration> three = {demos[0], demos[1], demos[0]};
  three[2].source = "again.npy";
  ASSERT_EQ(DuplicateDemos(three), (std::vector<std::pair<std::size_t, std::size_t>>{{0, 2}}));
  LearnOptions o;
  o.method = "fourier";
  o.harmonics = 12;
  const auto r = Learn(three, o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value().report.rmse.size(), 2u);  // judged against the two distinct demos
  ASSERT_EQ(r.value().warnings.size(), 1u);
  EXPECT_NE(r.value().warnings[0].find("again.npy is the same demonstration as"),
            std::string::npos);
  EXPECT_FALSE(r.value().bad_fit);
  EXPECT_TRUE(DuplicateDemos(demos).empty());
}

TEST(Learn, BadFitsAreNamed) {
  MotionReport r;
  r.rmse = {0.002, 0.004};
  r.period = 10.1;
  r.demo_period = 10.0;
  r.perturbed.resize(12);
  const LearnOptions o;  // 10 mm, 2 %
  EXPECT_TRUE(FitProblems(r, o).empty());
  r.rmse[1] = 0.013;
  r.period = 10.3;
  r.diverged = 2;
  const auto p = FitProblems(r, o);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_NE(p[0].find("demo 1 is 13.00 mm"), std::string::npos) << p[0];
  EXPECT_NE(p[1].find("3.0 % off"), std::string::npos) << p[1];
  EXPECT_NE(p[2].find("2 of 12 pushed starts diverged"), std::string::npos) << p[2];
  r = MotionReport{};
  r.rmse = {0.001};
  r.demo_period = 4;
  ASSERT_EQ(FitProblems(r, o).size(), 1u);  // no period found
  // One harmonic cannot draw the wiping loop: Learn says so.
  const auto demos = GenerateDemonstrations(test::ExamplePattern("wipe_right"), 1, 5);
  LearnOptions one;
  one.method = "fourier";
  one.harmonics = 1;
  const auto bad = Learn(demos, one);
  ASSERT_TRUE(bad.ok());
  EXPECT_TRUE(bad.value().bad_fit);
  EXPECT_FALSE(bad.value().warnings.empty());
}

// A stroke like wiping a back: 40 cm across with a bow, at rest at both ends, 3 s.
ds::Demonstration Stroke() {
  ds::Demonstration d;
  d.source = "stroke.csv";
  d.duration = 3.0;
  for (int i = 0; i < 200; ++i) {
    const double s = i / 199.0, u = 0.5 - 0.5 * std::cos(std::numbers::pi * s);
    d.position.emplace_back(0.45 + 0.05 * std::sin(std::numbers::pi * u), -0.2 + 0.4 * u, 0.3);
  }
  return d;
}

TEST(Learn, OpenStrokesRunOnceByDefaultOrThereAndBackOrClosedWithAWarning) {
  const ds::Demonstration stroke = Stroke();
  double gap = 0, length = 0;
  EXPECT_TRUE(OpenStroke(stroke, &gap, &length));
  EXPECT_NEAR(gap, 0.4, 1e-9);
  const auto loops = GenerateDemonstrations(test::ExamplePattern("wipe_right"), 1, 3);
  EXPECT_FALSE(OpenStroke(loops[0]));
  const ds::Demonstration cycle = ThereAndBack(stroke);
  EXPECT_EQ(cycle.position.size(), 200u);
  EXPECT_NEAR(cycle.duration, 6.0, 1e-12);
  EXPECT_LT((cycle.position.front() - cycle.position.back()).norm(), 1e-9);
  EXPECT_LT((cycle.position[100] - stroke.position.back()).norm(), 0.01);
  // The default: what a one-way demonstration shows, the stroke run once, whatever the
  // method, judged against the stroke in its duration.
  for (const char* method : {"fourier", "node"}) {
    LearnOptions o;
    o.method = method;
    const auto once = Learn({stroke}, o);
    ASSERT_TRUE(once.ok()) << method;
    EXPECT_EQ(once.value().method, "stroke") << method;
    ASSERT_FALSE(once.value().notes.empty());
    EXPECT_NE(once.value().notes[0].find("open stroke (its end is 40.0 cm from its start"),
              std::string::npos)
        << once.value().notes[0];
    EXPECT_NE(once.value().notes[0].find("learned as a stroke run once"), std::string::npos);
    EXPECT_TRUE(once.value().report.open);
    EXPECT_NEAR(once.value().report.demo_period, 3.0, 1e-12);
    EXPECT_LT(once.value().report.rmse[0], 0.001);
  }
  // There and back, asked for: the cycle, judged in its period 2T.
  LearnOptions o;
  o.method = "fourier";
  o.stroke = "there-and-back";
  const auto back = Learn({stroke}, o);
  ASSERT_TRUE(back.ok());
  ASSERT_FALSE(back.value().notes.empty());
  EXPECT_NE(back.value().notes[0].find("learned as the cycle there and back"), std::string::npos)
      << back.value().notes[0];
  EXPECT_FALSE(back.value().report.open);
  EXPECT_NEAR(back.value().report.demo_period, 6.0, 1e-12);
  EXPECT_LT(back.value().report.rmse[0], 0.004);
  EXPECT_NEAR(back.value().report.period, 6.0, 0.03);
  // After T from the stroke's start the tool is at its end.
  const auto path = ds::Rollout([&](const Vec3& x) { return back.value().motion->Velocity(x); },
                                stroke.position.front(), 1e-3, 3000);
  EXPECT_LT((path.back() - stroke.position.back()).norm(), 2e-3);
  EXPECT_FALSE(back.value().bad_fit);
  o.stroke = "loop";
  const auto closed = Learn({stroke}, o);
  ASSERT_TRUE(closed.ok());
  ASSERT_FALSE(closed.value().warnings.empty());
  EXPECT_NE(closed.value().warnings[0].find("learned as a closed loop"), std::string::npos);
  o.stroke = "sideways";
  EXPECT_FALSE(Learn({stroke}, o).ok());
  // A stroke and a loop together: refused (run once and a cycle are different motions).
  for (const char* how : {"auto", "there-and-back"}) {
    o.stroke = how;
    const auto mixed = Learn({stroke, loops[0]}, o);
    ASSERT_FALSE(mixed.ok());
    EXPECT_NE(mixed.diagnostics()[0].message.find("some demos are open strokes"),
              std::string::npos);
  }
  // Closed demos get no note about strokes.
  o.stroke = "auto";
  const auto loop = Learn(loops, o);
  ASSERT_TRUE(loop.ok());
  for (const std::string& n : loop.value().notes)
    EXPECT_EQ(n.find("open stroke"), std::string::npos) << n;
}

// A stroke run once (--stroke once): it follows the stroke at the demo's pace and comes
// to rest at its end, from its start and from pushed starts; the model file keeps it.
TEST(Learn, AStrokeRunOnceFollowsTheStrokeAndRestsAtItsEnd) {
  const ds::Demonstration stroke = Stroke();
  LearnOptions o;
  o.method = "fourier";
  o.stroke = "once";
  const auto r = Learn({stroke}, o);
  ASSERT_TRUE(r.ok()) << r.diagnostics()[0].message;
  const LearnedModel& m = r.value();
  EXPECT_EQ(m.method, "stroke");
  ASSERT_EQ(m.notes.size(), 2u);
  EXPECT_NE(m.notes[0].find("learned as a stroke run once"), std::string::npos) << m.notes[0];
  EXPECT_NE(m.notes[1].find("chosen by held-out error"), std::string::npos) << m.notes[1];
  EXPECT_TRUE(m.report.open);
  ASSERT_EQ(m.report.rmse.size(), 1u);
  EXPECT_LT(m.report.rmse[0], 0.001);  // 0.53 mm when measured (the issue asks 8 mm at most)
  EXPECT_LT(m.report.end_error, 0.002);
  EXPECT_EQ(m.report.diverged, 0);
  EXPECT_FALSE(m.bad_fit) << (m.warnings.empty() ? "" : m.warnings[0]);
  EXPECT_FALSE(m.motion->reference().periodic);
  // Half-way in time, the rollout is half-way along the stroke; after 2T it rests at the end.
  auto field = [&](const Vec3& x) { return m.motion->Velocity(x); };
  const auto path = ds::Rollout(field, stroke.position.front(), 1e-3, 6000);
  EXPECT_LT((path[1500] - stroke.position[100]).norm(), 0.01);
  EXPECT_LT((path.back() - stroke.position.back()).norm(), 1e-3);
  EXPECT_LT(m.motion->Velocity(path.back()).norm(), 1e-2);
  EXPECT_NE(FormatReport(m.report).find("at rest at the stroke's end"), std::string::npos);
  // Saved and loaded: the same field.
  const auto dir = std::filesystem::temp_directory_path() /
                   ("rtlplan_stroke_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  ds::SaveMotionModel((dir / "stroke").string(), *m.motion, m.training_json);
  const auto loaded = ds::LoadMotionModel((dir / "stroke.json").string());
  ASSERT_TRUE(loaded.ok()) << loaded.diagnostics()[0].message;
  EXPECT_EQ(loaded.value().method, "stroke");
  for (int i = 0; i < 200; i += 17) {
    const Vec3 x = stroke.position[static_cast<std::size_t>(i)] + Vec3(0.01, -0.02, 0.005);
    EXPECT_LT((loaded.value().motion->Velocity(x) - m.motion->Velocity(x)).norm(), 1e-9);
  }
  // Judged again from disk, as rtlplan model eval does: the same report.
  const auto judged = EvaluateModel(*loaded.value().motion, {stroke}, o);
  ASSERT_TRUE(judged.ok());
  EXPECT_NEAR(judged.value().report.rmse[0], m.report.rmse[0], 1e-9);
  EXPECT_TRUE(judged.value().report.open);
  std::filesystem::remove_all(dir);
  // A closed loop is not a stroke: "once" leaves it a loop.
  const auto loops = GenerateDemonstrations(test::ExamplePattern("wipe_right"), 1, 3);
  const auto loop = Learn(loops, o);
  ASSERT_TRUE(loop.ok());
  EXPECT_EQ(loop.value().method, "fourier");
  EXPECT_FALSE(loop.value().report.open);
}

// A loop recorded as real ones are: its end 3 cm from its start (the authors' second
// wiping_right demo ends 3.1 cm from it). The curve is fitted to it as it is, its start
// held: it follows the demo as recorded within 3 mm over the whole period and within
// 1.5 mm away from the seam (the last samples, where the recording is 3 cm from where
// the loop goes on, cost the rest), with its period, and says so.
TEST(Learn, ALoopWhoseEndMissesItsStartCostsAccuracyOnlyAtItsSeam) {
  std::vector<ds::Demonstration> demos = test::GappedWipeRight(0.03);
  const ds::Demonstration& d = demos.front();
  const std::size_t n = d.position.size();
  ASSERT_FALSE(OpenStroke(d));
  LearnOptions o;
  o.method = "fourier";
  const auto learned = Learn(demos, o);
  ASSERT_TRUE(learned.ok());
  const MotionReport& r = learned.value().report;
  EXPECT_LT(r.rmse[0], 0.003);  // against the demo as recorded
  double away = 0;
  const std::size_t seam = n / 20;
  for (std::size_t i = seam; i + seam < n; ++i)
    away += (r.one_period[0][i] - d.position[i]).squaredNorm();
  EXPECT_LT(std::sqrt(away / static_cast<double>(n - 2 * seam)), 0.0015);
  EXPECT_NEAR(r.period, d.duration, 0.005 * d.duration);
  ASSERT_FALSE(learned.value().notes.empty());
  EXPECT_NE(learned.value().notes[0].find("ends 3.0 cm from its start: the curve is fitted to it "
                                          "as recorded"),
            std::string::npos)
      << learned.value().notes[0];
  EXPECT_LT((learned.value().demos[0].position.back() - d.position.back()).norm(), 1e-12)
      << "the report's demo is the recorded one";
  // Its start not held, the rollout starts out of phase, and is a worse fit everywhere.
  FourierLearnOptions loose;
  loose.start_weight = 1.0;
  const MotionReport free = EvaluateMotion(LearnFourier(demos, loose), demos, {.starts = 2});
  EXPECT_GT(free.rmse[0], r.rmse[0]);
}

TEST(Learn, ImportedWeightsGetTheirPeriodAndReferenceFromTheirDemo) {
  // The shipped wipe_right model's weights, in the authors' layout, under an .eqx name.
  const auto root = rtlplan::testing::SourceDir();
  const auto dir = std::filesystem::temp_directory_path() /
                   ("rtlplan_import_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto eqx = dir / "wipe_right.eqx";
  std::filesystem::copy_file(root / "examples/models/wipe_right.npy", eqx,
                             std::filesystem::copy_options::overwrite_existing);
  const auto demo = ds::LoadDemonstrations((root / "examples/demos/wipe_right_1.csv").string());
  ASSERT_TRUE(demo.ok());
  const auto imported = ImportNode(eqx.string(), demo.value()[0]);
  ASSERT_TRUE(imported.ok()) << imported.diagnostics()[0].message;
  const LearnedModel& m = imported.value();
  const auto shipped = ds::LoadMotionModel((root / "examples/models/wipe_right.json").string());
  ASSERT_TRUE(shipped.ok());
  const auto& original = dynamic_cast<const ds::LearnedMotion&>(*shipped.value().motion);
  const auto& mine = dynamic_cast<const ds::LearnedMotion&>(*m.motion);
  // Same field per normalised time; the period is the demo's.
  EXPECT_NEAR(mine.duration(), demo.value()[0].duration, 1e-12);
  const Vec3 x = demo.value()[0].position[40];
  EXPECT_LT((mine.NormalisedVelocity(x) - original.NormalisedVelocity(x)).norm(), 1e-12);
  EXPECT_LT((mine.reference().position[0] - demo.value()[0].position[0]).norm(), 1e-12);
  // Judged like a learned model: the shipped model's own figure on this demo.
  const auto judged = EvaluateModel(original, {demo.value()[0]});
  ASSERT_TRUE(judged.ok());
  ASSERT_EQ(m.report.rmse.size(), 1u);
  EXPECT_LT(m.report.rmse[0], 0.005);
  EXPECT_NEAR(m.report.rmse[0], judged.value().report.rmse[0], 2e-4);
  EXPECT_FALSE(m.bad_fit);
  // A full-pose network (7 -> 6) with weights that barely move it; a file that is no weights.
  std::vector<ds::NpyArray> full;
  for (const auto& [rows, cols] : {std::pair{64, 7}, {64, 64}, {64, 64}, {6, 64}}) {
    full.push_back(
        {{rows, cols}, std::vector<double>(static_cast<std::size_t>(rows * cols), 0.01)});
    full.push_back({{rows}, std::vector<double>(static_cast<std::size_t>(rows), 0.0)});
  }
  ASSERT_TRUE(ds::WriteNpyFile((dir / "full.eqx").string(), full));
  // A full-pose network (7 → 6) takes a demo with quaternions; this one stands still
  // (zero weights), which is a bad fit, said so.
  const auto still = ImportNode((dir / "full.eqx").string(), demo.value()[0]);
  ASSERT_TRUE(still.ok()) << still.diagnostics()[0].message;
  EXPECT_TRUE(still.value().motion->full_pose());
  EXPECT_TRUE(still.value().bad_fit);
  ds::Demonstration positions = demo.value()[0];
  positions.orientation.clear();
  const auto refused = ImportNode((dir / "full.eqx").string(), positions);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.diagnostics()[0].message.find("quaternions"), std::string::npos);
  EXPECT_FALSE(
      ImportNode((root / "examples/models/wipe_right.json").string(), demo.value()[0]).ok());
}

}  // namespace
}  // namespace rtlplan::learn
