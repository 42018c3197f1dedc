#include "rtlplan/automata/bdd.h"

#include <gtest/gtest.h>

#include <random>

namespace rtlplan::automata {
namespace {

TEST(Bdd, BasicIdentities) {
  BddManager m;
  const Bdd a = m.Var(0), b = m.Var(1);
  EXPECT_EQ(m.And(a, m.Not(a)), kBddFalse);
  EXPECT_EQ(m.Or(a, m.Not(a)), kBddTrue);
  EXPECT_EQ(m.Not(m.Not(b)), b);
  EXPECT_EQ(m.And(a, b), m.And(b, a));
  EXPECT_EQ(m.Not(m.And(a, b)), m.Or(m.Not(a), m.Not(b)));
  EXPECT_TRUE(m.Implies(m.And(a, b), a));
  EXPECT_FALSE(m.Implies(a, m.And(a, b)));
  EXPECT_EQ(m.NotVar(3), m.Not(m.Var(3)));
  EXPECT_EQ(m.ExistsFrom(m.And(a, m.Var(5)), 2), a);
  EXPECT_EQ(m.ExistsFrom(m.Var(5), 2), kBddTrue);
}

// Random functions over 6 variables: ISOP covers exactly, SatOne satisfies.
TEST(Bdd, IsopIsExactOnRandomFunctions) {
  std::mt19937_64 rng(11);
  for (int round = 0; round < 200; ++round) {
    BddManager m;
    const std::uint64_t table = rng();  // truth table of 6 variables
    Bdd f = kBddFalse;
    for (std::uint64_t x = 0; x < 64; ++x) {
      if (((table >> x) & 1) == 0) continue;
      Cube c{63, x};
      f = m.Or(f, m.FromCube(c));
    }
    const std::vector<Cube> cover = m.Isop(f);
    for (std::uint64_t x = 0; x < 64; ++x) {
      bool in = false;
      for (const Cube& c : cover) in = in || ((x ^ c.value) & c.care) == 0;
      ASSERT_EQ(in, ((table >> x) & 1) != 0) << "round " << round << " x " << x;
      ASSERT_EQ(m.Evaluate(f, x), in);
    }
    // Irredundant: dropping any cube loses a minterm.
    for (std::size_t k = 0; k < cover.size(); ++k) {
      bool needed = false;
      for (std::uint64_t x = 0; x < 64 && !needed; ++x) {
        if (((x ^ cover[k].value) & cover[k].care) != 0) continue;
        bool other = false;
        for (std::size_t j = 0; j < cover.size(); ++j) {
          if (j != k && ((x ^ cover[j].value) & cover[j].care) == 0) other = true;
        }
        needed = !other;
      }
      ASSERT_TRUE(needed) << "round " << round << " cube " << k;
    }
    if (f != kBddFalse) {
      const Cube s = m.SatOne(f);
      ASSERT_TRUE(m.Implies(m.FromCube(s), f));
    }
  }
}

TEST(Bdd, IsopOfConstantsAndLiterals) {
  BddManager m;
  EXPECT_TRUE(m.Isop(kBddFalse).empty());
  ASSERT_EQ(m.Isop(kBddTrue).size(), 1u);
  EXPECT_EQ(m.Isop(kBddTrue)[0], Cube{});
  EXPECT_EQ(m.Isop(m.NotVar(2)), (std::vector<Cube>{Cube{4, 0}}));
}

}  // namespace
}  // namespace rtlplan::automata
