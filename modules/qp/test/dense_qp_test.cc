#include "rtlplan/qp/dense_qp.h"

#include <gtest/gtest.h>

#include "qp_test_util.h"

namespace rtlplan::qp {
namespace {

// QP (9) with one CBF row: the projection of 0 onto a half-space.
TEST(DenseQp, OneRowIsTheProjection) {
  DenseQp<3, 1> q(3, 1);
  q.a.row(0) << 1, 2, 2;  // aᵀv >= 3
  q.lo[0] = 3;
  ASSERT_EQ(q.Solve(), SolveStatus::kSolved);
  EXPECT_NEAR(q.x[0], 1.0 / 3, 1e-15);
  EXPECT_NEAR(q.x[1], 2.0 / 3, 1e-15);
  EXPECT_EQ(q.num_active(), 1);
  EXPECT_NEAR(q.row_multiplier(0), 1.0 / 3, 1e-15);  // x = mu a
  q.lo[0] = -1;                                      // satisfied by 0: nothing active
  ASSERT_EQ(q.Solve(), SolveStatus::kSolved);
  EXPECT_EQ(q.x.norm(), 0.0);
  EXPECT_EQ(q.num_active(), 0);
}

// QP (8): min |v|² + λη² with a CBF row that fights the CLF row; safety wins, η > 0.
TEST(DenseQp, ClfRelaxationYieldsToTheBarrier) {
  DenseQp<4, 2> q(4, 2);
  const double lambda = 10;
  q.h << 2, 2, 2, 2 * lambda;
  q.a.row(0) << 1, 0, 0, 0;  // CBF: v_x >= 0.5
  q.lo[0] = 0.5;
  q.a.row(1) << 1, 0, 0, -1;  // CLF: v_x - η <= -0.2
  q.hi[1] = -0.2;
  ASSERT_EQ(q.Solve(), SolveStatus::kSolved);
  EXPECT_NEAR(q.x[0], 0.5, 1e-12);
  EXPECT_NEAR(q.x[3], 0.7, 1e-12);
  EXPECT_LE(test::KktResidual(q), 1e-12);
}

TEST(DenseQp, BoxBoundsAndInfeasibility) {
  DenseQp<3, 1> q(3, 1);
  q.a.row(0) << 1, 1, 1;
  q.lo[0] = 3;
  q.ub.fill(0.8);  // |v_i| <= 0.8 cannot reach 3
  EXPECT_EQ(q.Solve(), SolveStatus::kInfeasible);
  q.ub.fill(1.5);
  ASSERT_EQ(q.Solve(), SolveStatus::kSolved);
  EXPECT_NEAR(q.x.sum(), 3.0, 1e-12);
  q.ub.fill(kInf);
  q.ub[0] = 0.5;  // one bound active
  ASSERT_EQ(q.Solve(), SolveStatus::kSolved);
  EXPECT_NEAR(q.x[0], 0.5, 1e-12);
  EXPECT_NEAR(q.x[1], 1.25, 1e-12);
  EXPECT_LE(test::KktResidual(q), 1e-12);
}

TEST(DenseQp, RejectsSizesBeyondCapacity) {
  try {
    DenseQp<3, 2> q(4, 1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "Resize: condition 'n >= 1 && n <= kMaxVars' failed (n = 4, kMaxVars = 3)");
  }
}

}  // namespace
}  // namespace rtlplan::qp
