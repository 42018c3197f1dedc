#include "rtlplan/logic/formula.h"

#include <gtest/gtest.h>

#include "rtlplan/testing/testing.h"

#include <thread>

#include "rtlplan/logic/parser.h"
#include "rtlplan/logic/printer.h"

namespace rtlplan::logic {
namespace {

using F = Formula;

TEST(Formula, StructurallyEqualFormulasAreTheSameNode) {
  const F a = F::Ap("a"), b = F::Ap("b");
  const F f1 = F::U(a, F::G(b));
  const F f2 = F::U(F::Ap("a"), F::G(F::Ap("b")));
  EXPECT_EQ(f1, f2);
  EXPECT_EQ(f1.id(), f2.id());
  EXPECT_EQ(f1.hash(), f2.hash());
  EXPECT_FALSE(F::U(a, b) == F::U(b, a));
}

TEST(Formula, ConjunctionsAreFlattenedSortedAndDeduplicated) {
  const F a = F::Ap("a"), b = F::Ap("b"), c = F::Ap("c");
  const F left = F::And(F::And(c, a), F::And(b, a));
  const F right = F::And({b, c, a});
  EXPECT_EQ(left, right);
  ASSERT_EQ(left.num_children(), 3u);
  EXPECT_EQ(left.child(0), a);
  EXPECT_EQ(left.child(2), c);
  EXPECT_EQ(F::And(a, a), a);
  EXPECT_EQ(F::And(a, F::True()), a);
  EXPECT_EQ(F::And(a, F::False()), F::False());
  EXPECT_EQ(F::Or(a, F::True()), F::True());
  EXPECT_EQ(F::Or(std::vector<F>{}), F::False());
  EXPECT_EQ(F::And(std::vector<F>{}), F::True());
}

TEST(Formula, ChildOrderDoesNotDependOnConstructionHistory) {
  // Literals first by name (positive before negative), then larger formulas.
  const F g = F::G(F::Implies(F::Ap("x"), F::F(F::Ap("y"))));
  const F f = F::And({g, F::Not(F::Ap("b")), F::Ap("b"), F::Ap("a")});
  EXPECT_EQ(ToString(f), "a & b & !b & G(x -> Fy)");
}

TEST(Formula, NegationIsAnInvolutionOnConstantsAndNodes) {
  const F a = F::Ap("a");
  EXPECT_EQ(F::Not(F::Not(a)), a);
  EXPECT_EQ(F::Not(F::True()), F::False());
  EXPECT_EQ(F::Not(F::False()), F::True());
  EXPECT_TRUE(F::Not(a).is_literal());
  EXPECT_FALSE(F::Not(F::X(a)).is_literal());
}

TEST(Formula, ClassifiesEventualAndUniversalFormulas) {
  const F a = F::Ap("a");
  EXPECT_TRUE(F::F(a).is_eventual());
  EXPECT_FALSE(F::F(a).is_universal());
  EXPECT_TRUE(F::G(F::F(a)).is_eventual());
  EXPECT_TRUE(F::G(F::F(a)).is_universal());
  EXPECT_TRUE(F::U(a, F::F(a)).is_eventual());
  EXPECT_FALSE(F::U(F::F(a), a).is_eventual());
  EXPECT_TRUE(F::R(a, F::G(a)).is_universal());
  EXPECT_TRUE(F::Not(F::G(a)).is_eventual());
  EXPECT_FALSE(a.is_eventual());
  EXPECT_TRUE(F::And(a, F::Ap("b")).is_boolean());
  EXPECT_FALSE(F::X(a).is_boolean());
  EXPECT_FALSE(F::X(a).is_x_free());
  EXPECT_TRUE(F::G(a).is_x_free());
}

TEST(Formula, SizesAndDepth) {
  const F f = ParseOrThrow("G(a -> F b) & X c");
  EXPECT_EQ(f.tree_size(), 8u);
  EXPECT_EQ(f.depth(), 5u);
  EXPECT_EQ(F::Ap("a").tree_size(), 1u);
}

TEST(Formula, NodesAreReclaimedWithTheirLastHandle) {
  const std::size_t before = LiveNodeCount();
  {
    F f = ParseOrThrow("G(zz_unique_1 -> F zz_unique_2) U (zz_unique_3 W zz_unique_1)");
    EXPECT_GT(LiveNodeCount(), before);
    F copy = f;
    F moved = std::move(copy);
    EXPECT_EQ(moved, f);
    EXPECT_TRUE(copy.is_false());  // a moved-from handle is `false`
  }
  EXPECT_EQ(LiveNodeCount(), before);
}

TEST(Formula, DeepChainsAreFreedWithoutRecursion) {
  const std::size_t before = LiveNodeCount();
  {
    F f = F::Ap("deep_chain_leaf");
    for (int i = 0; i < 200000; ++i) f = F::X(f);
    EXPECT_EQ(f.depth(), 200001u);
  }
  EXPECT_EQ(LiveNodeCount(), before);
}

TEST(Formula, ThreadsBuildTheSameNodes) {
  std::vector<std::uint32_t> ids(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([t, &ids] {
      for (int k = 0; k < 2000; ++k) {
        F f = F::G(F::Implies(F::Ap("thread_a"), F::F(F::Ap("thread_b" + std::to_string(k % 7)))));
        if (k == 1999) ids[t] = F::And(f, F::Ap("thread_a")).hash() % 1000003;
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(ids[0], ids[1]);
  EXPECT_EQ(ids[1], ids[2]);
  EXPECT_EQ(ids[2], ids[3]);
}

TEST(Formula, MakeChecksArity) {
  RTLPLAN_EXPECT_THROW_MESSAGE(F::Make(Op::kU, {F::Ap("a")}), std::invalid_argument, "operator 'U' takes 2 operands, got 1");
  try {
    F::Make(Op::kG, {});
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "Formula::Make: operator 'G' takes 1 operands, got 0");
  }
  RTLPLAN_EXPECT_THROW_MESSAGE(F::Ap(""), std::invalid_argument, "the name must not be empty");
  EXPECT_EQ(F::Make(Op::kAnd, {F::Ap("a"), F::Ap("b")}), F::And(F::Ap("a"), F::Ap("b")));
}

TEST(Formula, AtomicPropositionsAreSortedAndUnique) {
  const F f = ParseOrThrow("G(b -> F a) & (c U b)");
  EXPECT_EQ(AtomicPropositions(f), (std::vector<std::string>{"a", "b", "c"}));
}

}  // namespace
}  // namespace rtlplan::logic

namespace rtlplan::logic {
namespace {

// Regression: a formula with children held by a static is released during static
// destruction, after thread-local objects are gone (run under the asan preset).
Formula g_static_formula;

TEST(Formula, StaticFormulasAreReleasedSafelyAtExit) {
  g_static_formula = ParseOrThrow("G(static_a -> F(static_b & static_c))");
  EXPECT_EQ(g_static_formula.depth(), 5u);
}

}  // namespace
}  // namespace rtlplan::logic
