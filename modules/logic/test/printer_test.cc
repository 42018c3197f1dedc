#include "rtlplan/logic/printer.h"

#include <gtest/gtest.h>

#include "rtlplan/logic/parser.h"

namespace rtlplan::logic {
namespace {

std::string Spot(std::string_view text) { return ToString(ParseOrThrow(text)); }

TEST(Printer, SpotSyntaxUsesMinimalParentheses) {
  EXPECT_EQ(Spot("(a U b) U c"), "(a U b) U c");
  EXPECT_EQ(Spot("a U (b U c)"), "a U b U c");
  EXPECT_EQ(Spot("(a -> b) -> c"), "(a -> b) -> c");
  EXPECT_EQ(Spot("a -> (b -> c)"), "a -> b -> c");
  EXPECT_EQ(Spot("(a | b) & c"), "c & (a | b)");
  EXPECT_EQ(Spot("a | b & c"), "a | b & c");
  EXPECT_EQ(Spot("(a xor b) xor c"), "a xor b xor c");
  EXPECT_EQ(Spot("a xor (b xor c)"), "a xor (b xor c)");
  EXPECT_EQ(Spot("F (c U d)"), "F(c U d)");
  EXPECT_EQ(Spot("(F c) U d"), "Fc U d");
  EXPECT_EQ(Spot("G (a -> F b)"), "G(a -> Fb)");
  EXPECT_EQ(Spot("! (a & b)"), "!(a & b)");
  EXPECT_EQ(Spot("X X !a"), "XX!a");
  EXPECT_EQ(Spot("true U false"), "1 U 0");
}

TEST(Printer, QuotesNamesTheLexerWouldReadOtherwise) {
  EXPECT_EQ(QuoteApName("wipe_left"), "wipe_left");
  EXPECT_EQ(QuoteApName("Fetch"), "\"Fetch\"");
  EXPECT_EQ(QuoteApName("Xy"), "\"Xy\"");
  EXPECT_EQ(QuoteApName("U"), "\"U\"");
  EXPECT_EQ(QuoteApName("xor"), "\"xor\"");
  EXPECT_EQ(QuoteApName("wipe left"), "\"wipe left\"");
  EXPECT_EQ(QuoteApName("2a"), "\"2a\"");
  EXPECT_EQ(QuoteApName("say \"hi\""), "\"say \\\"hi\\\"\"");
  EXPECT_EQ(ToString(Formula::F(Formula::Ap("Fetch"))), "F\"Fetch\"");
  EXPECT_EQ(ParseOrThrow(ToString(Formula::F(Formula::Ap("Fetch")))),
            Formula::F(Formula::Ap("Fetch")));
}

TEST(Printer, SpinSyntaxIsFullyParenthesisedAndExpandsWAndM) {
  EXPECT_EQ(ToString(ParseOrThrow("G(a -> F b)"), Syntax::kSpin), "[](a -> <>b)");
  EXPECT_EQ(ToString(ParseOrThrow("a R b"), Syntax::kSpin), "(a V b)");
  EXPECT_EQ(ToString(ParseOrThrow("a W b"), Syntax::kSpin), "((a U b) || []a)");
  EXPECT_EQ(ToString(ParseOrThrow("a M b"), Syntax::kSpin), "(b U (a && b))");
  EXPECT_EQ(ToString(ParseOrThrow("a xor b"), Syntax::kSpin), "!(a <-> b)");
  EXPECT_EQ(ToString(ParseOrThrow("a & b | !c"), Syntax::kSpin), "(!c || (a && b))");
  EXPECT_EQ(ToString(ParseOrThrow("true"), Syntax::kSpin), "true");
}

TEST(Printer, UnicodeSyntaxForPeople) {
  EXPECT_EQ(ToString(ParseOrThrow("G(hot -> stir) & G(!hot -> F press)"), Syntax::kUnicode),
            "□(hot → stir) ∧ □(¬hot → ◇press)");
  EXPECT_EQ(ToString(ParseOrThrow("X a xor b <-> 1"), Syntax::kUnicode), "◯a ⊕ b ↔ ⊤");
}

TEST(Printer, SyntaxNames) {
  Syntax s = Syntax::kSpot;
  EXPECT_TRUE(ParseSyntaxName("spin", s));
  EXPECT_EQ(s, Syntax::kSpin);
  EXPECT_FALSE(ParseSyntaxName("lbt", s));
}

}  // namespace
}  // namespace rtlplan::logic
