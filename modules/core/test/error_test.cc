#include "rtlplan/core/error.h"

#include <gtest/gtest.h>

#include "rtlplan/testing/testing.h"

namespace rtlplan {
namespace {

void Configure(double lambda, int rows) {
  RTLPLAN_THROW_UNLESS(lambda > 0.0, lambda);
  RTLPLAN_THROW_UNLESS(rows <= 16, rows, lambda);
}

TEST(ThrowUnless, MessageNamesFunctionConditionAndValues) {
  try {
    Configure(-1.0, 3);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "Configure: condition 'lambda > 0.0' failed (lambda = -1)");
  }
  try {
    Configure(2.0, 20);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "Configure: condition 'rows <= 16' failed (rows = 20, lambda = 2)");
  }
  EXPECT_NO_THROW(Configure(1.0, 16));
}

TEST(ThrowUnless, WithoutValues) {
  auto f = [] { RTLPLAN_THROW_UNLESS(1 + 1 == 3); };
  RTLPLAN_EXPECT_THROW_MESSAGE(f(), std::invalid_argument, "condition '1 + 1 == 3' failed");
}

TEST(DemandDeathTest, AbortsWithTheCondition) {
  EXPECT_DEATH(RTLPLAN_DEMAND(2 < 1), "invariant '2 < 1' violated");
}

}  // namespace
}  // namespace rtlplan
