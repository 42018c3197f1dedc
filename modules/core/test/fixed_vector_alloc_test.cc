#include <gtest/gtest.h>

#include "rtlplan/core/fixed_vector.h"
#include "rtlplan/core/math.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan {
namespace {

TEST(FixedVector, NeverAllocates) {
  FixedVector<Vec3, 16> v;
  testing::AllocationGuard guard;
  for (int k = 0; k < 1000; ++k) {
    v.clear();
    for (int i = 0; i < 16; ++i) v.push_back(Vec3::Constant(i));
  }
  EXPECT_EQ(guard.count(), 0u);
  EXPECT_EQ(v[15].x(), 15.0);
}

}  // namespace
}  // namespace rtlplan
