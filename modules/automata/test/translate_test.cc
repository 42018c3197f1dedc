#include "rtlplan/automata/translate.h"

#include <gtest/gtest.h>

#include <random>

#include "rtlplan/automata/product.h"
#include "rtlplan/logic/parser.h"
#include "rtlplan/logic/word.h"

namespace rtlplan::automata {
namespace {

Automaton T(std::string_view text, bool state_based = true) {
  TranslateOptions o;
  o.state_based = state_based;
  return Translate(logic::ParseOrThrow(text), o);
}

bool Acc(const Automaton& a, std::string_view word) {
  Result<logic::LassoWord> w = logic::ParseWord(word);
  EXPECT_TRUE(w.ok());
  return Accepts(a, w.value());
}

TEST(Translate, SmallClassics) {
  const Automaton u = T("a U b");
  EXPECT_EQ(u.num_states(), 2u);
  EXPECT_TRUE(Acc(u, "a; a; cycle{b}"));
  EXPECT_FALSE(Acc(u, "cycle{a}"));
  const Automaton gf = T("G F a");
  EXPECT_EQ(gf.num_states(), 2u);
  EXPECT_TRUE(Acc(gf, "cycle{{}; a}"));
  EXPECT_FALSE(Acc(gf, "a; cycle{{}}"));
  EXPECT_EQ(T("G F a", false).num_states(), 1u);
  const Automaton fg = T("F G a");
  EXPECT_EQ(fg.num_states(), 2u);
  EXPECT_TRUE(Acc(fg, "{}; cycle{a}"));
  EXPECT_FALSE(Acc(fg, "cycle{a; {}}"));
  EXPECT_EQ(T("G a").num_states(), 1u);
  EXPECT_EQ(T("true").num_states(), 1u);
  const Automaton f = T("false");
  EXPECT_EQ(f.num_edges(), 0u);
  EXPECT_FALSE(Acc(f, "cycle{a}"));
}

TEST(Translate, ThePapersFig3Spec) {
  const Automaton a = T("G(h -> s) & G(!h -> F p)");
  EXPECT_LE(a.num_states(), 3u);
  EXPECT_TRUE(Acc(a, "h & s; cycle{h & s}"));
  EXPECT_TRUE(Acc(a, "h & s; cycle{p}"));
  EXPECT_FALSE(Acc(a, "h; cycle{h & s}"));
  EXPECT_FALSE(Acc(a, "h & s; cycle{{}}"));
}

TEST(Translate, GeneralizedAcceptanceKeepsOneSetPerEventuality) {
  const Automaton a = T("G F a & G F b", false);
  EXPECT_FALSE(a.state_based());
  EXPECT_EQ(a.num_acc_sets(), 2);
  EXPECT_EQ(a.num_states(), 1u);
  EXPECT_TRUE(Acc(a, "cycle{a; b}"));
  EXPECT_FALSE(Acc(a, "cycle{a}"));
}

TEST(Translate, LabelsPrintInSpotSyntax) {
  const Automaton a = T("a & X b");
  ASSERT_GE(a.num_states(), 1u);
  EXPECT_EQ(LabelToString(a.out(a.initial()).at(0).label, a.aps()), "a");
}

// An eventuality implied only through a delay must stay in the automaton's
// states. With F b dropped from "F b & G F(a & F b)" (G F(a & F b) implies F b, but only
// in the long run), a run could postpone F b forever and accept (a !b)^w.
TEST(Translate, Issue18ImpliedEventualitiesStayInStates) {
  for (const bool sb : {true, false}) {
    const Automaton gf = T("G F(a & F b)", sb);
    EXPECT_FALSE(Acc(gf, "cycle{a & !b}")) << sb;
    EXPECT_FALSE(Acc(gf, "cycle{a & !b; !a & !b}")) << sb;
    EXPECT_TRUE(Acc(gf, "cycle{a; b}")) << sb;
    const Automaton dac = T("G(p0 -> F(p1 & X F p2))", sb);
    EXPECT_FALSE(Acc(dac, "p0 & p1 & !p2; cycle{p0 & !p1 & !p2; !p0 & p1 & !p2}")) << sb;
    EXPECT_TRUE(Acc(dac, "p0 & p1; cycle{p2}")) << sb;
  }
}

// Edges between SCCs carry no mark, so that simulation prunes the edge into
// the part where G e started before !a in favour of the self-loop that waits.
TEST(Translate, Issue18EdgesBetweenSccsArePrunedInFavourOfSiblings) {
  const Automaton a = T("F !a & F G e");
  EXPECT_EQ(a.num_states(), 3u);
  EXPECT_TRUE(Acc(a, "a & e; !a; cycle{e}"));
  EXPECT_FALSE(Acc(a, "cycle{a & e}"));
  EXPECT_FALSE(Acc(a, "!a; cycle{e; !e}"));
}

// A transient initial state with the language of a state on a cycle is
// replaced by it (G(c & X(...)) whose successor is equivalent to G c & G F a).
TEST(Translate, Issue18StartsInAnEquivalentStateOfACycle) {
  const Automaton a = T("G(c & X(c | FG(a W e) -> G((1 <-> d) & (!e <-> b)) R a M c))");
  EXPECT_LE(a.num_states(), 3u);
  EXPECT_TRUE(Acc(a, "cycle{a & c; c}"));
  EXPECT_FALSE(Acc(a, "c; cycle{c}"));
  EXPECT_FALSE(Acc(a, "cycle{a & c; a}"));
}

// A transient initial state whose edges a state on a cycle can take over goes
// (the language only grows, and the translator checks it stays within the formula's);
// then states merge wherever the language allows: 5 states before either step, 3 after.
TEST(Translate, Issue18ATransientInitialStateIsAbsorbedAndStatesMerge) {
  const Automaton a = T("GF b | FG !d");
  EXPECT_EQ(a.num_states(), 3u);
  EXPECT_TRUE(Acc(a, "d; cycle{b; !b}"));
  EXPECT_TRUE(Acc(a, "cycle{d & !b; b}"));
  EXPECT_TRUE(Acc(a, "b & d; !b & d; cycle{!b & !d}"));
  EXPECT_FALSE(Acc(a, "b; cycle{!b & d; !b}"));
  EXPECT_FALSE(Acc(a, "cycle{d & !b}"));
}

// Against the exact evaluator on random lasso words.
void ExpectSameLanguage(const Automaton& a, std::string_view text) {
  const logic::Formula f = logic::ParseOrThrow(text);
  std::mt19937_64 rng(7);
  for (int k = 0; k < 400; ++k) {
    const logic::LassoWord w = logic::RandomWord(a.aps(), 4, 4, rng);
    ASSERT_EQ(Accepts(a, w), logic::Evaluate(f, w)) << text << " on " << logic::ToString(w);
  }
  // And exactly, L(a) ⊆ L(f): no word of the unreduced tableau of !f.
  TranslateOptions plain;
  plain.state_based = false;
  plain.simplify = false;
  plain.simulation = false;
  plain.wdba = false;
  plain.try_variants = false;
  EXPECT_TRUE(IsEmpty(Product(a, Translate(logic::Formula::Not(f), plain, a.aps())))) << text;
}

// X a | X b kept apart or merged into X(a | b), whichever translates smaller.
TEST(Translate, Issue18NextStepsUnderOrAreMergedWhenThatIsSmaller) {
  // Kept apart: 10 states; merged, G(X(G p1 & XX p2 | F !p1 & XX !p2)): 8.
  const char* merged = "!p1 W !F(XXXp2 xor XGp1)";
  EXPECT_LE(T(merged).num_states(), 8u);
  ExpectSameLanguage(T(merged), merged);
  // Merged: 7 states; kept apart: 6 (the default).
  const char* apart = "G(p0 & XFp1 -> XF(p1 & Fp2))";
  EXPECT_LE(T(apart).num_states(), 6u);
  ExpectSameLanguage(T(apart), apart);
  ExpectSameLanguage(T("GF b | FG !d"), "GF b | FG !d");
}

// Exact state merges (each kept only when the automaton still has no word of the
// negation). Dwyer et al.'s response chain pattern: 16 states with simulation alone, 9.
TEST(Translate, Issue18StatesMergeWhereTheLanguageAllows) {
  const char* chain =
      "G(p0 -> (p1 & X(!p2 U p3) -> X(!p2 U (p3 & Fp4))) U (p2 | G(p1 & X(!p2 U p3) -> "
      "X(!p2 U (p3 & Fp4)))))";
  EXPECT_LE(T(chain).num_states(), 9u);
  ExpectSameLanguage(T(chain), chain);
  const char* precedence = "G(p0 & Fp1 -> (p2 & X(!p1 U p3) -> X(!p1 U (p3 & Fp4))) U p1)";
  EXPECT_LE(T(precedence).num_states(), 8u);  // 12 before
  ExpectSameLanguage(T(precedence), precedence);
}

}  // namespace
}  // namespace rtlplan::automata
