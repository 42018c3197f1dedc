// The allocation counter itself: it once hooked only operator new, so
// an Eigen temporary or a malloc counted 0 and an alloc test could pass anyway.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdlib>
#include <vector>

#include "rtlplan/testing/testing.h"

namespace rtlplan::testing {
namespace {

// Keeps the optimiser from dropping the allocations under test.
void Use(const void* p) { asm volatile("" : : "g"(p) : "memory"); }

TEST(AllocationCounter, CountsEveryWayToTheHeap) {
  if (kSanitized) {
    // AddressSanitizer interposes the C allocator itself: only operator new is counted
    // (alloc_counter.cc). The release build, which runs this test too, counts them all.
    GTEST_SKIP() << "a sanitized build counts operator new only";
  }
  {
    AllocationGuard g;
    Eigen::VectorXd v(1000);
    Use(v.data());
    EXPECT_GE(g.count(), 1u);
  }
  {
    AllocationGuard g;
    void* p = std::malloc(64);
    Use(p);
    std::free(p);
    EXPECT_EQ(g.count(), 1u);
  }
  {
    AllocationGuard g;
    void* p = std::calloc(8, 8);
    Use(p);
    p = std::realloc(p, 256);
    Use(p);
    std::free(p);
    EXPECT_EQ(g.count(), 2u);
  }
  {
    AllocationGuard g;
    void* p = nullptr;
    ASSERT_EQ(posix_memalign(&p, 64, 128), 0);
    Use(p);
    std::free(p);
    void* q = std::aligned_alloc(64, 128);
    Use(q);
    std::free(q);
    EXPECT_EQ(g.count(), 2u);
  }
  {
    AllocationGuard g;
    std::vector<int> v(10);
    Use(v.data());
    EXPECT_EQ(g.count(), 1u);  // operator new, counted once
  }
  {
    AllocationGuard g;
    const Eigen::Matrix3d m = Eigen::Matrix3d::Identity() * 2.0;
    Use(&m);
    EXPECT_EQ(g.count(), 0u);  // fixed-size Eigen stays on the stack
  }
}

}  // namespace
}  // namespace rtlplan::testing
