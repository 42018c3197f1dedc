#include <gtest/gtest.h>

#include "rtlplan/qp/dense_qp.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::qp {
namespace {

TEST(DenseQp, SolveDoesNotAllocate) {
  DenseQp<7, 7> q(7, 5);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  auto fill = [&] {
    for (int i = 0; i < 5; ++i) {
      for (int j = 0; j < 7; ++j) q.a(i, j) = u(rng);
      q.lo[i] = u(rng);
    }
    q.lb.fill(-0.5);
    q.ub.fill(0.5);
  };
  fill();
  q.Solve();
  testing::AllocationGuard guard;
  for (int k = 0; k < 10000; ++k) {
    fill();
    q.Solve();
  }
  EXPECT_EQ(guard.count(), 0u);
}

}  // namespace
}  // namespace rtlplan::qp
