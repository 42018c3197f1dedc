#include "rtlplan/logic/word.h"

#include <gtest/gtest.h>

#include "rtlplan/testing/testing.h"

#include "rtlplan/logic/parser.h"

namespace rtlplan::logic {
namespace {

bool Eval(std::string_view formula, std::string_view word) {
  Result<LassoWord> w = ParseWord(word);
  EXPECT_TRUE(w.ok()) << Render(w.diagnostics(), word);
  return Evaluate(ParseOrThrow(formula), w.value());
}

TEST(Evaluate, EveryOperatorOnSmallLassos) {
  EXPECT_TRUE(Eval("a", "a; cycle{{}}"));
  EXPECT_FALSE(Eval("a", "{}; cycle{a}"));
  EXPECT_TRUE(Eval("X a", "{}; cycle{a}"));
  EXPECT_TRUE(Eval("F a", "{}; {}; cycle{{}; a}"));
  EXPECT_FALSE(Eval("F a", "!a; cycle{{}}"));
  EXPECT_TRUE(Eval("G a", "a; cycle{a}"));
  EXPECT_FALSE(Eval("G a", "a; cycle{a; {}}"));
  EXPECT_TRUE(Eval("GF a", "cycle{{}; {}; a}"));
  EXPECT_FALSE(Eval("FG a", "cycle{{}; a}"));
  EXPECT_TRUE(Eval("FG a", "{}; cycle{a}"));
  EXPECT_TRUE(Eval("a U b", "a; a; cycle{b}"));
  EXPECT_FALSE(Eval("a U b", "a; {}; cycle{b}"));
  EXPECT_FALSE(Eval("a U b", "cycle{a}"));
  EXPECT_TRUE(Eval("a W b", "cycle{a}"));
  EXPECT_TRUE(Eval("a R b", "cycle{b}"));
  EXPECT_TRUE(Eval("a R b", "b; a & b; cycle{{}}"));
  EXPECT_FALSE(Eval("a R b", "b; a; cycle{{}}"));
  EXPECT_FALSE(Eval("a M b", "cycle{b}"));
  EXPECT_TRUE(Eval("a M b", "b; cycle{a & b}"));
  EXPECT_TRUE(Eval("a -> b", "{}; cycle{{}}"));
  EXPECT_TRUE(Eval("a <-> X a", "a; cycle{a}"));
  EXPECT_TRUE(Eval("a xor b", "b; cycle{{}}"));
  EXPECT_TRUE(Eval("true", "cycle{{}}"));
  EXPECT_FALSE(Eval("false", "cycle{{}}"));
  EXPECT_FALSE(Eval("unknown_prop", "cycle{a}"));
}

TEST(Evaluate, AllPositions) {
  Result<LassoWord> w = ParseWord("{}; cycle{a; {}}");
  ASSERT_TRUE(w.ok());
  EXPECT_EQ(EvaluateAllPositions(ParseOrThrow("a"), w.value()),
            (std::vector<bool>{false, true, false}));
  EXPECT_EQ(EvaluateAllPositions(ParseOrThrow("X a"), w.value()),
            (std::vector<bool>{true, false, true}));
}

TEST(Evaluate, RejectsAnEmptyCycle) {
  LassoWord w;
  RTLPLAN_EXPECT_THROW_MESSAGE(Evaluate(Formula::True(), w), std::invalid_argument, "the word's cycle must not be empty");
}

TEST(Word, ParseAndPrintRoundTrip) {
  Result<LassoWord> w = ParseWord("a & !b; b; cycle{a & b; {}}");
  ASSERT_TRUE(w.ok());
  EXPECT_EQ(w.value().aps, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(w.value().prefix, (std::vector<Letter>{1, 2}));
  EXPECT_EQ(w.value().cycle, (std::vector<Letter>{3, 0}));
  EXPECT_EQ(ToString(w.value()), "a & !b; !a & b; cycle{a & b; !a & !b}");
  Result<LassoWord> again = ParseWord(ToString(w.value()));
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again.value().cycle, w.value().cycle);
}

TEST(Word, ErrorsHavePositions) {
  Result<LassoWord> w = ParseWord("a; b");
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.diagnostics().at(0).message, "a word needs a cycle: add 'cycle{...}' at the end");
  Result<LassoWord> e = ParseWord("a; cycle{b; & }");
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.diagnostics().at(0).location.column, 13);
  EXPECT_EQ(ParseWord("a & !a; cycle{a}").diagnostics().at(0).message,
            "'a' is both true and false in this letter");
  EXPECT_FALSE(ParseWord("cycle{}").ok());
  EXPECT_FALSE(ParseWord("cycle{a} b").ok());
  EXPECT_FALSE(ParseWord("cycle{a").ok());
}

TEST(Word, RandomWordsRespectBounds) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 100; ++i) {
    const LassoWord w = RandomWord({"a", "b", "c"}, 3, 4, rng);
    EXPECT_LE(w.prefix.size(), 3u);
    EXPECT_GE(w.cycle.size(), 1u);
    EXPECT_LE(w.cycle.size(), 4u);
    for (Letter l : w.cycle) EXPECT_LT(l, 8u);
  }
}

}  // namespace
}  // namespace rtlplan::logic
