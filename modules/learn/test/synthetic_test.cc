// The synthetic demonstrations: deterministic, one closed period each, human-like
// variation of the right size, on the surfaces they belong to.
#include "rtlplan/learn/synthetic.h"

#include <gtest/gtest.h>

#include "rtlplan/testing/testing.h"

namespace rtlplan::learn {
namespace {

TEST(Synthetic, DemosAreDeterministicClosedAndVaried) {
  for (const MotionKind kind : AllMotionKinds()) {
    const auto a = GenerateDemonstrations(kind, 3, 42);
    const auto b = GenerateDemonstrations(kind, 3, 42);
    const auto c = GenerateDemonstrations(kind, 3, 43);
    ASSERT_EQ(a.size(), 3u);
    EXPECT_EQ(ParseMotionKind(MotionKindName(kind)), kind);
    for (std::size_t d = 0; d < 3; ++d) {
      ASSERT_EQ(a[d].position.size(), 200u);
      EXPECT_EQ(a[d].position, b[d].position);  // same seed, same demo
      EXPECT_NE(a[d].position, c[d].position);  // another seed, another demo
      EXPECT_NEAR(a[d].duration, NominalDuration(kind), 0.15 * NominalDuration(kind));
      // Closed: the last sample within a few mm of the first (tremor and offset only).
      EXPECT_LT((a[d].position.back() - a[d].position.front()).norm(), 0.004)
          << MotionKindName(kind);
      // Near the nominal path everywhere (warp, offset, scale, tremor: < 2 cm).
      double worst = 0;
      for (int i = 0; i < 200; ++i)
        worst = std::max(worst, (a[d].position[i] - NominalPath(kind, i / 199.0)).norm());
      EXPECT_LT(worst, 0.02) << MotionKindName(kind);
      EXPECT_GT(worst, 0.0002) << MotionKindName(kind);  // not a copy of the nominal path
    }
    // Demos of the same motion differ from each other by millimetres, not centimetres.
    double spread = 0;
    for (int i = 0; i < 200; ++i)
      spread = std::max(spread, (a[0].position[i] - a[1].position[i]).norm());
    EXPECT_GT(spread, 0.0005);
    EXPECT_LT(spread, 0.03);
  }
  RTLPLAN_EXPECT_THROW_MESSAGE(ParseMotionKind("juggle"), std::invalid_argument, "unknown motion 'juggle' (known:");
}

TEST(Synthetic, BoardWipingIsInContactThenLifted) {
  const auto demos = GenerateDemonstrations(MotionKind::kWipeLeft, 1, 7);
  int contact = 0, lifted = 0;
  for (const Vec3& p : demos[0].position) {
    EXPECT_LT(p.y(), 0.0);  // the left half of the board
    if (std::abs(p.z() - 0.02) < 0.002) ++contact;
    if (p.z() > 0.1) ++lifted;
  }
  EXPECT_GT(contact, 90);
  EXPECT_GT(lifted, 30);
}

}  // namespace
}  // namespace rtlplan::learn
