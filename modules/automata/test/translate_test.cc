#include "rtlplan/automata/translate.h"

#include <gtest/gtest.h>

#include "rtlplan/logic/parser.h"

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

}  // namespace
}  // namespace rtlplan::automata
