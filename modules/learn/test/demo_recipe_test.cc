// Demo recipe files: the example files reproduce the six paths the generator had
// built in (kept here, as they were, as the independent answer), and every kind of
// mistake in a recipe file is an error at its line and column.
#include "rtlplan/learn/demo_recipe.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "example_patterns.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::learn {
namespace {

constexpr double kPi = std::numbers::pi;

// The previous generator's paths and periods, verbatim (modules/learn/src/synthetic.cc
// before recipe files): an enum's switch, here a switch on the name.
double OldLift(double phi) {
  const double s = std::max(0.0, -std::sin(phi));
  return s * s;
}

Vec3 OldPath(const std::string& name, double phi) {
  constexpr double kBoardZ = 0.02;
  if (name == "wipe_left" || name == "wipe_right") {
    const double side = name == "wipe_left" ? -1.0 : 1.0;
    return {0.44 + 0.13 * std::sin(3 * phi), side * (0.28 - 0.18 * std::cos(phi)),
            kBoardZ + 0.15 * OldLift(phi)};
  }
  if (name == "wipe_stain") {
    return {0.45 + 0.03 * std::sin(3 * phi), 0.15 - 0.03 * std::cos(phi),
            kBoardZ + 0.06 * OldLift(phi)};
  }
  if (name == "legs") {
    const double theta = 0.6 * std::sin(3 * phi), r = 0.07 + 0.06 * OldLift(phi);
    return {0.42 + r * std::sin(theta), -0.3 - 0.2 * std::cos(phi), 0.15 + r * std::cos(theta)};
  }
  if (name == "hands") {
    const double theta = 0.9 * std::sin(4 * phi), r = 0.035 + 0.06 * OldLift(phi);
    return {0.4 - 0.12 * std::cos(phi), 0.38 + r * std::sin(theta), 0.3 + r * std::cos(theta)};
  }
  if (name == "back") {
    const double y = 0.12 + 0.06 * std::sin(2 * phi);
    return {0.45 - 0.15 * std::cos(phi), y,
            0.25 - 1.5 * (y - 0.12) * (y - 0.12) + 0.08 * OldLift(phi)};
  }
  ADD_FAILURE() << "no old path '" << name << "'";
  return Vec3::Zero();
}

const std::map<std::string, double> kOldDurations = {{"wipe_left", 14.7}, {"wipe_right", 11.6},
                                                     {"wipe_stain", 6.0}, {"legs", 7.3},
                                                     {"hands", 13.4},     {"back", 5.4}};

TEST(DemoRecipe, ExampleFilesReproduceTheOldPaths) {
  const std::vector<MotionPattern> patterns = test::ExamplePatterns();
  std::vector<std::string> names;
  for (const MotionPattern& m : patterns) names.push_back(m.name);
  EXPECT_EQ(names, (std::vector<std::string>{"wipe_left", "wipe_right", "wipe_stain", "legs",
                                             "hands", "back"}));
  for (const MotionPattern& m : patterns) {
    ASSERT_TRUE(kOldDurations.count(m.name)) << m.name;
    EXPECT_EQ(m.duration, kOldDurations.at(m.name)) << m.name;
    // Many phases over a period, and some beyond it (the paths are 2π-periodic).
    double worst = 0;
    for (int i = -500; i <= 4500; ++i) {
      const double phi = 2 * kPi * i / 4000.0;
      worst = std::max(worst, (PatternPoint(m, phi) - OldPath(m.name, phi)).norm());
    }
    EXPECT_LE(worst, 1e-12) << m.name;
    for (int i = 0; i <= 100; ++i)
      EXPECT_LE((NominalPath(m, i / 100.0) - OldPath(m.name, 2 * kPi * i / 100.0)).norm(), 1e-12);
  }
}

TEST(DemoRecipe, ReadsEveryFieldAndTheDefaults) {
  const auto r = LoadDemoRecipes(R"(motions:
  a:
    duration: 2.5
    strokes: {center: [1, 2, 3], stroke: [0.1, 0.2, 0], count: 4, travel: [0, 0, 0.3]}
  b-2:
    duration: 600
    wrap: {center: [0, 0, 1], travel: [0, 0, 0], side: [0, 2, 0], up: [0, 0, -3],
           radius: 2, sweep: 3.141592653589793, count: 20, lift: 0}
  c:
    duration: 1
    wrap: {center: [0, 0, 1], travel: [0.5, 0, 0], side: [0, 1, 0], radius: 0.1, sweep: 0, count: 1}
)",
                                 "r.yaml");
  ASSERT_TRUE(r.ok()) << Render(r.diagnostics(), "");
  EXPECT_TRUE(r.diagnostics().empty());
  const auto& m = r.value();
  ASSERT_EQ(m.size(), 3u);
  const auto& a = std::get<StrokesShape>(m[0].shape);
  EXPECT_EQ(m[0].duration, 2.5);
  EXPECT_EQ(a.center, Vec3(1, 2, 3));
  EXPECT_EQ(a.stroke, Vec3(0.1, 0.2, 0));
  EXPECT_EQ(a.count, 4);
  EXPECT_EQ(a.travel, Vec3(0, 0, 0.3));
  EXPECT_EQ(a.lift, 0.0);
  EXPECT_EQ(a.curvature_x, 0.0);
  EXPECT_EQ(a.curvature_y, 0.0);
  EXPECT_EQ(m[1].name, "b-2");
  const auto& b = std::get<WrapShape>(m[1].shape);
  EXPECT_EQ(b.side, Vec3(0, 1, 0));  // directions, normalised
  EXPECT_EQ(b.up, Vec3(0, 0, -1));
  EXPECT_EQ(b.radius, 2.0);
  EXPECT_EQ(b.count, 20);
  EXPECT_EQ(std::get<WrapShape>(m[2].shape).up, Vec3(0, 0, 1));  // the default
  for (const MotionPattern& p : m) {
    for (const auto& d : GenerateDemonstrations(p, 1, 1, 20)) {
      for (const Vec3& x : d.position) EXPECT_TRUE(x.allFinite());
    }
  }
}

// One mistake: exactly one error, at `line`:`column`, whose message holds `fragment`.
void ExpectError(const std::string& yaml, int line, int column, const std::string& fragment) {
  SCOPED_TRACE(yaml);
  const auto r = LoadDemoRecipes(yaml, "recipe.yaml");
  EXPECT_FALSE(r.ok());
  std::vector<Diagnostic> errors;
  for (const Diagnostic& d : r.diagnostics()) {
    if (d.severity == Severity::kError) errors.push_back(d);
  }
  ASSERT_EQ(errors.size(), 1u) << Render(r.diagnostics(), yaml);
  EXPECT_EQ(errors[0].source, "recipe.yaml");
  EXPECT_EQ(errors[0].location.line, line) << Render(errors, yaml);
  EXPECT_EQ(errors[0].location.column, column) << Render(errors, yaml);
  EXPECT_NE(errors[0].message.find(fragment), std::string::npos) << Render(errors, yaml);
}

// A valid strokes motion and a valid wrap motion, to break one field at a time.
constexpr const char* kStrokes =
    "    strokes: {center: [0.4, 0, 0.02], stroke: [0.1, 0, 0], count: 3, travel: [0, 0.1, 0]}\n";

TEST(DemoRecipe, UnknownKeysAreLocated) {
  ExpectError("motions:\n  a:\n    duration: 1\n" + std::string(kStrokes) + "seed: 3\n", 5, 1,
              "unknown key 'seed' in the recipe file (expected motions)");
  ExpectError("motions:\n  a:\n    duration: 1\n    speed: 2\n" + std::string(kStrokes), 4, 5,
              "unknown key 'speed' in motion 'a'");
  ExpectError(
      "motions:\n  a:\n    duration: 1\n    strokes: {center: [0.4, 0, 0.02], stroke: [0.1, 0, 0], "
      "count: 3, travel: [0, 0.1, 0], lifts: 0.1}\n",
      4, 91, "unknown key 'lifts' in 'strokes'");
  ExpectError(
      "motions:\n  a:\n    duration: 1\n    wrap: {center: [0, 0, 0], travel: [0, 0.1, 0], side: "
      "[1, 0, 0], radius: 0.1, sweep: 0.5, count: 2, axis: [0, 1, 0]}\n",
      4, 104, "unknown key 'axis' in 'wrap'");
}

TEST(DemoRecipe, MissingPartsAreLocated) {
  ExpectError("# nothing\n", 1, 1, "a demo recipe file is a mapping");
  ExpectError("{}\n", 1, 1, "the recipe file needs 'motions'");
  ExpectError("motions: {}\n", 1, 10, "'motions' maps each motion's name");
  ExpectError("motions:\n  a:\n" + std::string(kStrokes), 3, 5, "motion 'a' needs 'duration'");
  ExpectError("motions:\n  a:\n    duration: 3\n", 3, 5,
              "motion 'a' needs a shape: 'strokes' or 'wrap'");
  ExpectError(
      "motions:\n  a:\n    duration: 3\n    strokes: {center: [0, 0, 0], count: 1, travel: [0, 1, "
      "0]}\n",
      4, 14, "'strokes' needs 'stroke'");
  ExpectError(
      "motions:\n  a:\n    duration: 3\n    wrap: {center: [0, 0, 0], travel: [0, 1, 0], side: [1, "
      "0, 0], sweep: 1, count: 1}\n",
      4, 11, "'wrap' needs 'radius'");
  ExpectError("motions:\n  a: 3\n", 2, 6, "motion 'a' is a mapping");
  ExpectError("motions:\n  a:\n    duration: 3\n    strokes: [1, 2]\n", 4, 14,
              "'strokes' is {center");
}

TEST(DemoRecipe, TwoShapesAreRefused) {
  ExpectError(
      "motions:\n  a:\n    duration: 1\n" + std::string(kStrokes) +
          "    wrap: {center: [0, 0, 0], travel: [0, 0.1, 0], side: [1, 0, 0], radius: 0.1, "
          "sweep: 0.5, count: 2}\n",
      5, 11, "motion 'a' has two shapes ('strokes' and 'wrap')");
}

TEST(DemoRecipe, NumbersOutOfRangeOrNotFiniteAreLocated) {
  const std::string head = "motions:\n  a:\n    duration: 1\n";
  ExpectError("motions:\n  a:\n    duration: .nan\n" + std::string(kStrokes), 3, 15,
              "'duration' must be a number (got '.nan')");
  ExpectError("motions:\n  a:\n    duration: .inf\n" + std::string(kStrokes), 3, 15,
              "'duration' must be a number");
  ExpectError("motions:\n  a:\n    duration: 0\n" + std::string(kStrokes), 3, 15,
              "'duration' must be positive");
  ExpectError("motions:\n  a:\n    duration: 600.5\n" + std::string(kStrokes), 3, 15,
              "'duration' must lie in [0, 600] s (got 600.5)");
  ExpectError(head +
                  "    strokes: {center: [10.5, 0, 0], stroke: [0.1, 0, 0], count: 3, travel: [0, "
                  "0.1, 0]}\n",
              4, 24, "'center' must lie in [-10, 10] m (got 10.5)");
  ExpectError(head +
                  "    strokes: {center: [0, 0, 1e400], stroke: [0.1, 0, 0], count: 3, travel: [0, "
                  "0.1, 0]}\n",
              4, 30, "'center' must lie in [-10, 10] m");
  ExpectError(head +
                  "    strokes: {center: [0, 0, 0], stroke: [1.5, 1.5, 0], count: 3, travel: [0, "
                  "0.1, 0]}\n",
              4, 42, "'stroke' is 2.121 m long; at most 2 m");
  ExpectError(
      head + "    strokes: {center: [0, 0, 0], stroke: [0.1, 0], count: 3, travel: [0, 0.1, 0]}\n",
      4, 42, "'stroke' must be a list of 3 numbers");
  ExpectError(
      head +
          "    strokes: {center: [0, 0, 0], stroke: [0.1, 0, 0], count: 0, travel: [0, 0.1, 0]}\n",
      4, 62, "'count' must lie in [1, 20] (got 0)");
  ExpectError(
      head +
          "    strokes: {center: [0, 0, 0], stroke: [0.1, 0, 0], count: 21, travel: [0, 0.1, 0]}\n",
      4, 62, "'count' must lie in [1, 20] (got 21)");
  ExpectError(head +
                  "    strokes: {center: [0, 0, 0], stroke: [0.1, 0, 0], count: 2.5, travel: [0, "
                  "0.1, 0]}\n",
              4, 62, "'count' must be a whole number (got '2.5')");
  ExpectError(head +
                  "    strokes: {center: [0, 0, 0], stroke: [0.1, 0, 0], count: 3, travel: [0, "
                  "0.1, 0], lift: -0.01}\n",
              4, 92, "'lift' must lie in [0, 2] m (got -0.01)");
  ExpectError(head +
                  "    strokes: {center: [0, 0, 0], stroke: [0.1, 0, 0], count: 3, travel: [0, "
                  "0.1, 0], curvature: [0, 101]}\n",
              4, 101, "'curvature' must lie in [-100, 100] 1/m (got 101)");
  const std::string wrap = "    wrap: {center: [0, 0, 0], travel: [0, 0.1, 0], side: [1, 0, 0], ";
  ExpectError(head + wrap + "radius: 0, sweep: 0.5, count: 2}\n", 4, 77,
              "'radius' must be positive");
  ExpectError(head + wrap + "radius: 2.5, sweep: 0.5, count: 2}\n", 4, 77,
              "'radius' must lie in [0, 2] m");
  ExpectError(head + wrap + "radius: 0.1, sweep: 3.2, count: 2}\n", 4, 89,
              "'sweep' must lie in [0, 3.14159] rad (got 3.2)");
  ExpectError(head + wrap + "radius: 0.1, sweep: 0.5, count: 2, lift: 3}\n", 4, 110,
              "'lift' must lie in [0, 2] m (got 3)");
}

TEST(DemoRecipe, BadNamesAreLocated) {
  const std::string body = "\n    duration: 1\n" + std::string(kStrokes);
  ExpectError("motions:\n  wipe left:" + body, 2, 3, "a motion's name has 1 to 64 characters");
  ExpectError("motions:\n  ../up:" + body, 2, 3, "a motion's name has 1 to 64 characters");
  ExpectError("motions:\n  \"\":" + body, 2, 3, "a motion's name has 1 to 64 characters");
  ExpectError("motions:\n  " + std::string(65, 'x') + ":" + body, 2, 3,
              "a motion's name has 1 to 64 characters");
  EXPECT_TRUE(LoadDemoRecipes("motions:\n  " + std::string(64, 'x') + ":" + body, "r").ok());
  ExpectError("motions:\n  all:" + body, 2, 3, "'all' is not a motion's name");
  // A name given twice (yaml-cpp would keep both).
  ExpectError("motions:\n  a:" + body + "  a:" + body, 5, 3,
              "key 'a' is given twice in this mapping (first at line 2)");
}

TEST(DemoRecipe, AtMost64Motions) {
  std::string yaml = "motions:\n";
  for (int i = 0; i < 65; ++i)
    yaml += "  m" + std::to_string(i) +
            ": {duration: 1, strokes: {center: [0, 0, 0], stroke: [0.1, 0, 0], count: 1, travel: "
            "[0, 0.1, 0]}}\n";
  ExpectError(yaml, 2, 3, "more than 64 motions");
  yaml.erase(yaml.rfind("  m64"));
  const auto r = LoadDemoRecipes(yaml, "r.yaml");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.value().size(), 64u);
}

TEST(DemoRecipe, WrapDirectionsMustBeNonZeroAndPerpendicular) {
  const std::string head = "motions:\n  a:\n    duration: 1\n    wrap: {center: [0, 0, 0], ";
  const std::string tail = "radius: 0.1, sweep: 0.5, count: 2}\n";
  ExpectError(head + "travel: [0, 0.1, 0], side: [0, 0, 0], " + tail, 4, 58,
              "'side' is a direction and must not be zero");
  ExpectError(head + "travel: [0, 0.1, 0], side: [1, 0, 0], up: [0, 0, 0], " + tail, 4, 73,
              "'up' is a direction and must not be zero");
  // side along up: no plane to swing in.
  ExpectError(head + "travel: [0, 0.1, 0], side: [1, 0, 1], " + tail, 4, 58,
              "'side' must be perpendicular to 'up' (by default [0, 0, 1])");
  // side with a component along the axis: the pad would leave the limb's surface.
  ExpectError(head + "travel: [0, 0.1, 0], side: [1, 0.01, 0], " + tail, 4, 58,
              "'side' must be perpendicular to 'travel' (the axis)");
  // up (given, or the default) with a component along the axis: the same.
  ExpectError(head + "travel: [0, 0.1, 0], side: [1, 0, 0], up: [0, 1, 1], " + tail, 4, 73,
              "'up' must be perpendicular to 'travel' (the axis)");
  ExpectError(head + "travel: [0, 0, 0.1], side: [1, 0, 0], " + tail, 4, 39,
              "'up' (by default [0, 0, 1]) must be perpendicular to 'travel' (the axis)");
  // A limb along z is wrapped with an up across it; directions need not be unit.
  EXPECT_TRUE(LoadDemoRecipes(
                  head + "travel: [0, 0, 0.1], side: [3, 0, 0], up: [0, -2, 0], " + tail, "r.yaml")
                  .ok());
}

TEST(DemoRecipe, PathsThatDoNotMoveAreRefused) {
  ExpectError(
      "motions:\n  a:\n    duration: 1\n    strokes: {center: [0, 0, 0], stroke: [0, 0, 0], "
      "count: 1, travel: [0, 0, 0], lift: 0.1}\n",
      4, 14, "this path does not move: 'stroke' and 'travel' are both zero");
  ExpectError(
      "motions:\n  a:\n    duration: 1\n    wrap: {center: [0, 0, 0], travel: [0, 0, 0], "
      "side: [1, 0, 0], radius: 0.1, sweep: 0, count: 1}\n",
      4, 11, "this path does not move: 'sweep' and 'travel' are both zero");
}

TEST(DemoRecipe, EveryMistakeIsReportedInOnePass) {
  const auto r = LoadDemoRecipes(R"(motions:
  a:
    duration: -1
    strokes: {center: [0, 0, 0], stroke: [0.1, 0, 0], count: 30, travel: [0, 0.1, 0]}
  b:
    duration: 2
    wrap: {center: [0, 0, 0], travel: [0, 0.1, 0], side: [0, 0, 0], radius: 0.1, sweep: 9, count: 1}
)",
                                 "two.yaml");
  ASSERT_FALSE(r.ok());
  std::vector<std::pair<int, int>> places;
  for (const Diagnostic& d : r.diagnostics())
    places.emplace_back(d.location.line, d.location.column);
  EXPECT_EQ(places, (std::vector<std::pair<int, int>>{{3, 15}, {4, 62}, {7, 58}, {7, 89}}))
      << Render(r.diagnostics(), "");
}

TEST(DemoRecipe, SyntaxErrorsAndUnreadableFilesAreLocated) {
  ExpectError("motions:\n  a: {duration: 1\n", 3, 1, "YAML syntax");
  ExpectError("motions: {}\n---\nmotions: {}\n", 3, 1, "a second YAML document");
  const auto r = LoadDemoRecipesFile("/nonexistent/demos.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.diagnostics()[0].source, "/nonexistent/demos.yaml");
  EXPECT_NE(r.diagnostics()[0].message.find("cannot open"), std::string::npos)
      << r.diagnostics()[0].message;
}

// How the demos were recorded (recording:) and what a model of them must reach (check:).
TEST(DemoRecipe, ReadsRecordingsAndChecks) {
  const auto r = LoadDemoRecipes(std::string("motions:\n  a:\n    duration: 1\n") + kStrokes +
                                     "    recording: {speed_ratio: 14, pauses: 2, pause_samples: "
                                     "3, gap: [0.005, 0.03], samples: 100, rest: true}\n"
                                     "    check: {rmse: 0.003, period_error: 0.005}\n"
                                     "  b:\n    duration: 2\n" +
                                     kStrokes +
                                     "    recording: {extent: [0.25, 0.75], gap: 0}\n"
                                     "    check: {orientation_rmse: 0.02}\n",
                                 "r.yaml");
  ASSERT_TRUE(r.ok()) << Render(r.diagnostics(), "");
  const RecordingShape& a = *r.value()[0].recording;
  EXPECT_EQ(a.speed_ratio, 14.0);
  EXPECT_EQ(a.pauses, 2);
  EXPECT_EQ(a.pause_samples, 3);
  EXPECT_EQ(a.gap_min, 0.005);
  EXPECT_EQ(a.gap_max, 0.03);
  EXPECT_EQ(a.samples, 100);
  EXPECT_TRUE(a.rest);
  EXPECT_FALSE(a.open());
  EXPECT_EQ(r.value()[0].check->rmse, 0.003);
  EXPECT_EQ(r.value()[0].check->period_error, 0.005);
  EXPECT_EQ(r.value()[0].check->orientation_rmse, 0.0);
  const RecordingShape& b = *r.value()[1].recording;
  EXPECT_EQ(b.speed_ratio, 1.0);  // the defaults
  EXPECT_EQ(b.pauses, 0);
  EXPECT_EQ(b.extent_begin, 0.25);
  EXPECT_EQ(b.extent_end, 0.75);
  EXPECT_TRUE(b.open());
  EXPECT_FALSE(r.value()[0].turn);
  const std::string head = std::string("motions:\n  a:\n    duration: 1\n") + kStrokes;
  ExpectError(head + "    recording: {speed_ratio: 0.5}\n", 5, 30,
              "'speed_ratio' must lie in [1, 100]");
  ExpectError(head + "    recording: {extent: [0.5, 0.2]}\n", 5, 25, "'extent' is [begin, end]");
  ExpectError(head + "    recording: {extent: [0, 0.5], gap: 0.01}\n", 5, 40,
              "an open stroke ('extent' less than a period) has no gap");
  ExpectError(head + "    recording: {gap: [0.03, 0.01]}\n", 5, 22, "'gap' is [min, max]");
  ExpectError(head + "    recording: {pauses: 10, pause_samples: 20}\n", 5, 16,
              "at most 100 repeated samples");
  ExpectError(head + "    recording: {tremor: 1}\n", 5, 17, "unknown key 'tremor' in 'recording'");
  ExpectError(head + "    check: {rmse: 0}\n", 5, 19, "'rmse' must lie in [1e-06, 1]");
  ExpectError(head + "    check: {period: 0.1}\n", 5, 13, "unknown key 'period' in 'check'");
}

}  // namespace
}  // namespace rtlplan::learn
