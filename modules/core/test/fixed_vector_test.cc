#include "rtlplan/core/fixed_vector.h"

#include <gtest/gtest.h>

#include "rtlplan/core/math.h"
#include "rtlplan/core/result.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan {
namespace {

TEST(FixedVector, PushPopAndIterate) {
  FixedVector<int, 4> v{1, 2};
  EXPECT_EQ(v.size(), 2u);
  v.push_back(3);
  EXPECT_TRUE(v.try_push_back(4));
  EXPECT_TRUE(v.full());
  EXPECT_FALSE(v.try_push_back(5));
  int sum = 0;
  for (int x : v) sum += x;
  EXPECT_EQ(sum, 10);
  v.pop_back();
  EXPECT_EQ(v.back(), 3);
  v.resize(1);
  EXPECT_EQ(v, (FixedVector<int, 4>{1}));
  v.clear();
  EXPECT_TRUE(v.empty());
}

TEST(FixedVectorDeathTest, OverflowIsAnInvariantViolation) {
  FixedVector<int, 1> v{1};
  EXPECT_DEATH(v.push_back(2), "invariant 'size_ < N' violated");
}

TEST(AllocationGuard, CountsAllocations) {
  testing::AllocationGuard guard;
  int* volatile p = new int(3);
  delete p;
  std::vector<int> big(100);
  EXPECT_EQ(guard.count(), 2u);
}

TEST(Math, ClampNormAndClampAbs) {
  EXPECT_NEAR(ClampNorm(Vec3(3, 4, 0), 1.0).norm(), 1.0, 1e-12);
  EXPECT_EQ(ClampNorm(Vec3(0.1, 0, 0), 1.0), Vec3(0.1, 0, 0));
  EXPECT_EQ(Vec3(ClampAbs(Vec3(-5, 0.5, 9), 1.0)), Vec3(-1, 0.5, 1));
}

TEST(Result, OkNeedsAValueAndNoErrors) {
  Result<int> good(3);
  EXPECT_TRUE(good.ok());
  EXPECT_EQ(good.value(), 3);
  Diagnostic warning;
  warning.severity = Severity::kWarning;
  EXPECT_TRUE(Result<int>(3, {warning}).ok());
  Result<int> bad = Result<int>::Failure({Diagnostic{}});
  EXPECT_FALSE(bad.ok());
  RTLPLAN_EXPECT_THROW_MESSAGE((void)bad.value(), std::logic_error, "Result: no value");
}

}  // namespace
}  // namespace rtlplan
