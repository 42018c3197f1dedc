// The synthetic demonstrations of the example recipes: deterministic, one closed
// period each, human-like variation of the right size, on the surfaces they belong to.
#include "rtlplan/learn/synthetic.h"

#include <gtest/gtest.h>

#include <numbers>

#include "example_patterns.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::learn {
namespace {

TEST(Synthetic, DemosAreDeterministicClosedAndVaried) {
  const std::vector<MotionPattern> patterns = test::ExamplePatterns();
  ASSERT_EQ(patterns.size(), 6u);
  for (const MotionPattern& m : patterns) {
    const auto a = GenerateDemonstrations(m, 3, 42);
    const auto b = GenerateDemonstrations(m, 3, 42);
    const auto c = GenerateDemonstrations(m, 3, 43);
    ASSERT_EQ(a.size(), 3u);
    for (std::size_t d = 0; d < 3; ++d) {
      ASSERT_EQ(a[d].position.size(), 200u);
      EXPECT_EQ(a[d].source, m.name + "#" + std::to_string(d));
      EXPECT_EQ(a[d].position, b[d].position);  // same seed, same demo
      EXPECT_EQ(a[d].duration, b[d].duration);
      EXPECT_NE(a[d].position, c[d].position);  // another seed, another demo
      EXPECT_NEAR(a[d].duration, m.duration, 0.15 * m.duration);
      // Closed: the last sample within a few mm of the first (tremor and offset only).
      EXPECT_LT((a[d].position.back() - a[d].position.front()).norm(), 0.004) << m.name;
      // Near the nominal path everywhere (warp, offset, scale, tremor: < 2 cm).
      double worst = 0;
      for (int i = 0; i < 200; ++i)
        worst = std::max(worst, (a[d].position[i] - NominalPath(m, i / 199.0)).norm());
      EXPECT_LT(worst, 0.02) << m.name;
      EXPECT_GT(worst, 0.0002) << m.name;  // not a copy of the nominal path
    }
    // Demos of the same motion differ from each other by millimetres, not centimetres.
    double spread = 0;
    for (int i = 0; i < 200; ++i)
      spread = std::max(spread, (a[0].position[i] - a[1].position[i]).norm());
    EXPECT_GT(spread, 0.0005);
    EXPECT_LT(spread, 0.03);
  }
}

// The seed of a motion's draws mixes the caller's seed with the FNV-1a hash of its
// name: the same name and seed give the same demos, another name or seed others.
TEST(Synthetic, SeedMixesTheNameByFnv1a) {
  // The published FNV-1a 64-bit test vectors.
  EXPECT_EQ(Fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(Fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(Fnv1a64("foobar"), 0x85944171f73967e8ULL);
  EXPECT_EQ(DemoSeed("wipe_left", 1), DemoSeed("wipe_left", 1));
  EXPECT_NE(DemoSeed("wipe_left", 1), DemoSeed("wipe_left", 2));
  EXPECT_NE(DemoSeed("wipe_left", 1), DemoSeed("wipe_right", 1));
  // SplitMix64(SplitMix64(1) ^ Fnv1a64("wipe_left")), computed apart (Python), so that
  // a change of the mixing (which would change every demo) is seen.
  EXPECT_EQ(DemoSeed("wipe_left", 1), 0xa83d3be6e4c939a8ULL);

  // The same path under two names: other noise, the same shape.
  MotionPattern a = test::ExamplePattern("wipe_stain");
  MotionPattern b = a;
  b.name = "wipe_stain_copy";
  const auto da = GenerateDemonstrations(a, 2, 7), db = GenerateDemonstrations(b, 2, 7);
  const auto da2 = GenerateDemonstrations(a, 2, 7);
  EXPECT_EQ(da[1].position, da2[1].position);
  EXPECT_NE(da[0].position, db[0].position);
  EXPECT_EQ(db[0].source, "wipe_stain_copy#0");
}

TEST(Synthetic, BoardWipingIsInContactThenLifted) {
  const auto demos = GenerateDemonstrations(test::ExamplePattern("wipe_left"), 1, 7);
  int contact = 0, lifted = 0;
  for (const Vec3& p : demos[0].position) {
    EXPECT_LT(p.y(), 0.0);  // the left half of the board
    if (std::abs(p.z() - 0.02) < 0.002) ++contact;
    if (p.z() > 0.1) ++lifted;
  }
  EXPECT_GT(contact, 90);
  EXPECT_GT(lifted, 30);
}

TEST(Synthetic, WrapStaysAtTheRadiusInContact) {
  const MotionPattern legs = test::ExamplePattern("legs");
  const WrapShape& w = std::get<WrapShape>(legs.shape);
  // The axis runs along y through (0.42, ·, 0.15); in the contact half the pad is on
  // the cylinder, in the return half off it by lift·Lift(φ).
  for (int i = 0; i <= 1000; ++i) {
    const double phi = 2 * std::numbers::pi * i / 1000.0;
    const Vec3 p = PatternPoint(legs, phi);
    const double r = std::hypot(p.x() - 0.42, p.z() - 0.15);
    const double lift = std::pow(std::max(0.0, -std::sin(phi)), 2);
    EXPECT_NEAR(r, w.radius + w.lift * lift, 1e-12) << phi;
  }
}

// A stir is strokes with n = 1, S = (r, 0, 0), Tr = (0, r, 0) and lift 0: a circle
// (the header's claim).
TEST(Synthetic, StrokesWithOneStrokeAndEqualTravelMakeACircle) {
  MotionPattern stir;
  stir.name = "stir";
  stir.duration = 4.0;
  StrokesShape s;
  s.center = Vec3(0.5, 0.1, 0.05);
  s.stroke = Vec3(0.04, 0, 0);
  s.travel = Vec3(0, 0.04, 0);
  s.count = 1;
  stir.shape = s;
  for (int i = 0; i <= 360; ++i) {
    const double phi = 2 * std::numbers::pi * i / 360.0;
    const Vec3 p = PatternPoint(stir, phi);
    EXPECT_NEAR((p - s.center).norm(), 0.04, 1e-12);
    EXPECT_NEAR(p.x(), 0.5 + 0.04 * std::sin(phi), 1e-12);
    EXPECT_NEAR(p.y(), 0.1 - 0.04 * std::cos(phi), 1e-12);
  }
  EXPECT_EQ(GenerateDemonstrations(stir, 1, 3)[0].position.size(), 200u);
}

TEST(Synthetic, RefusesPatternsOutsideItsBounds) {
  MotionPattern m = test::ExamplePattern("hands");
  RTLPLAN_EXPECT_THROW_MESSAGE(GenerateDemonstrations(m, 0, 1), std::invalid_argument,
                               "count >= 1, samples >= 2");
  MotionPattern slow = m;
  slow.duration = 601;
  RTLPLAN_EXPECT_THROW_MESSAGE(GenerateDemonstrations(slow, 1, 1), std::invalid_argument,
                               "m.duration = 601");
  MotionPattern skew = m;
  std::get<WrapShape>(skew.shape).side = Vec3(0.6, 0.8, 0.0);  // unit, but not ⊥ travel (x)
  RTLPLAN_EXPECT_THROW_MESSAGE(GenerateDemonstrations(skew, 1, 1), std::invalid_argument,
                               "Perpendicular(w.side, w.travel)");
  MotionPattern longer = m;
  std::get<WrapShape>(longer.shape).up = Vec3(0, 0, 2);
  RTLPLAN_EXPECT_THROW_MESSAGE(GenerateDemonstrations(longer, 1, 1), std::invalid_argument,
                               "Unit(w.up)");
  MotionPattern many = test::ExamplePattern("back");
  std::get<StrokesShape>(many.shape).count = 21;
  RTLPLAN_EXPECT_THROW_MESSAGE(GenerateDemonstrations(many, 1, 1), std::invalid_argument,
                               "g->count = 21");
}

// Recorded like a lab's arm: the pace slows at the bends by the ratio asked, the recorder
// repeats samples where the arm paused, a loop's end misses its start by a length within
// the range asked, an open stroke runs one way from rest to rest; the same seed, the same
// demos.
TEST(Synthetic, RecordingsHaveTheirPacePausesGapsAndExtent) {
  MotionPattern m = test::ExamplePattern("wipe_left");
  m.recording = RecordingShape{};
  m.recording->speed_ratio = 14;
  m.recording->pauses = 2;
  m.recording->gap_min = 0.01;
  m.recording->gap_max = 0.02;
  m.recording->samples = 150;
  const auto demos = GenerateDemonstrations(m, 6, 3);
  EXPECT_EQ(GenerateDemonstrations(m, 6, 3)[5].position, demos[5].position);
  for (const ds::Demonstration& d : demos) {
    ASSERT_EQ(d.position.size(), 150u);
    int repeats = 0;
    double slowest = 1e9, fastest = 0;
    for (std::size_t i = 1; i < d.position.size(); ++i) {
      repeats += d.position[i] == d.position[i - 1];
      if (i >= 3) {
        const double pace = (d.position[i] - d.position[i - 3]).norm();
        slowest = std::min(slowest, pace);
        fastest = std::max(fastest, pace);
      }
    }
    EXPECT_EQ(repeats, 2);
    EXPECT_GT(fastest / slowest, 6.0);
    const double gap = (d.position.back() - d.position.front()).norm();
    EXPECT_GE(gap, 0.01 - 0.003);  // the tremor at either end aside
    EXPECT_LE(gap, 0.02 + 0.003);
    // The duration is the recording's: about the period, and longer with the pauses.
    EXPECT_NEAR(d.duration, m.duration, 0.2 * m.duration);
  }
  // One way: the contact half of the strokes, 36 cm across, from rest to rest.
  MotionPattern stroke = test::ExamplePattern("wipe_left");
  stroke.recording = RecordingShape{};
  stroke.recording->extent_end = 0.5;
  const auto one_way = GenerateDemonstrations(stroke, 1, 3).front();
  EXPECT_NEAR((one_way.position.back() - one_way.position.front()).norm(), 0.36, 0.01);
  const double first = (one_way.position[1] - one_way.position[0]).norm();
  const double middle = (one_way.position[101] - one_way.position[100]).norm();
  EXPECT_LT(first, 0.1 * middle);
  for (const Vec3& p : one_way.position) EXPECT_LT(std::abs(p.z() - 0.02), 0.002);  // in contact
  // Out of bounds: refused as setup mistakes.
  stroke.recording->gap_max = 0.5;
  EXPECT_THROW(GenerateDemonstrations(stroke, 1, 3), std::invalid_argument);
}

}  // namespace
}  // namespace rtlplan::learn
