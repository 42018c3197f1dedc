// Property tests of the logic module, seeded (RTLPLAN_SEED) with a count from
// RTLPLAN_PROPERTY_N; a failure prints the seed that reproduces it.
#include <gtest/gtest.h>

#include "rtlplan/logic/parser.h"
#include "rtlplan/logic/printer.h"
#include "rtlplan/logic/random.h"
#include "rtlplan/logic/simplify.h"
#include "rtlplan/logic/word.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::logic {
namespace {

RandomFormulaOptions Options(std::mt19937_64& rng) {
  RandomFormulaOptions o;
  o.aps = NumberedAps(1 + static_cast<int>(rng() % 4));
  o.tree_size = 1 + static_cast<int>(rng() % 24);
  return o;
}

TEST(LogicProperty, PrintThenParseIsTheIdentity) {
  const testing::PropertyRun run(10000);
  for (int i = 0; i < run.count(); ++i) {
    auto rng = run.rng(i);
    const Formula f = RandomFormula(Options(rng), rng);
    const std::string text = ToString(f);
    const ParseResult r = Parse(text);
    ASSERT_TRUE(r.ok()) << run.Reproduce(i) << "\n" << Render(r.diagnostics, r.input);
    ASSERT_EQ(r.formula, f) << run.Reproduce(i) << "\nprinted: " << text
                            << "\nreparsed: " << ToString(r.formula);
  }
}

TEST(LogicProperty, SimplifyAndNnfPreserveMeaningOnLassoWords) {
  const testing::PropertyRun run(10000);
  int shrunk = 0;
  for (int i = 0; i < run.count(); ++i) {
    auto rng = run.rng(i);
    const RandomFormulaOptions o = Options(rng);
    const Formula f = RandomFormula(o, rng);
    const Formula s = Simplify(f);
    const Formula n = ToNnf(f);
    if (s.tree_size() < f.tree_size()) ++shrunk;
    // Each formula is checked on two words: 10,000 cases give 20,000 pairs.
    for (int k = 0; k < 2; ++k) {
      const LassoWord w = RandomWord(o.aps, 3, 4, rng);
      const bool expected = Evaluate(f, w);
      ASSERT_EQ(Evaluate(s, w), expected)
          << run.Reproduce(i) << "\nformula:    " << ToString(f) << "\nsimplified: " << ToString(s)
          << "\nword:       " << ToString(w);
      ASSERT_EQ(Evaluate(n, w), expected)
          << run.Reproduce(i) << "\nformula: " << ToString(f) << "\nnnf:     " << ToString(n)
          << "\nword:    " << ToString(w);
    }
  }
  // The simplifier must actually do something on random formulas.
  EXPECT_GT(shrunk, run.count() / 10);
}

TEST(LogicProperty, SimplifiedFormulasRoundTripAndAreStable) {
  const testing::PropertyRun run(3000);
  for (int i = 0; i < run.count(); ++i) {
    auto rng = run.rng(i);
    const Formula s = Simplify(RandomFormula(Options(rng), rng));
    ASSERT_EQ(ParseOrThrow(ToString(s)), s) << run.Reproduce(i);
    ASSERT_EQ(Simplify(s), s) << run.Reproduce(i) << "\n"
                              << ToString(s) << "\n"
                              << ToString(Simplify(s));
  }
}

TEST(LogicProperty, NegationNnfIsTheComplement) {
  const testing::PropertyRun run(3000);
  for (int i = 0; i < run.count(); ++i) {
    auto rng = run.rng(i);
    const RandomFormulaOptions o = Options(rng);
    const Formula f = RandomFormula(o, rng);
    const Formula neg = NegateNnf(f);
    const LassoWord w = RandomWord(o.aps, 3, 4, rng);
    ASSERT_NE(Evaluate(f, w), Evaluate(neg, w)) << run.Reproduce(i) << "\n" << ToString(f);
  }
}

TEST(LogicProperty, RandomFormulasAreDeterministicForASeed) {
  RandomFormulaOptions o;
  o.tree_size = 20;
  std::mt19937_64 r1(5), r2(5);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(RandomFormula(o, r1), RandomFormula(o, r2));
}

}  // namespace
}  // namespace rtlplan::logic
