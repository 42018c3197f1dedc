#include "rtlplan/logic/simplify.h"

#include <gtest/gtest.h>

#include "rtlplan/logic/parser.h"
#include "rtlplan/logic/printer.h"

namespace rtlplan::logic {
namespace {

std::string S(std::string_view text) { return ToString(Simplify(ParseOrThrow(text))); }
std::string N(std::string_view text) { return ToString(ToNnf(ParseOrThrow(text))); }

TEST(Nnf, PushesNegationsToPropositions) {
  EXPECT_EQ(N("!(a U b)"), "!a R !b");
  EXPECT_EQ(N("!(a W b)"), "!a M !b");
  EXPECT_EQ(N("!G F a"), "FG!a");
  EXPECT_EQ(N("!X(a & b)"), "X(!a | !b)");
  EXPECT_EQ(N("a -> b"), "!a | b");
  EXPECT_EQ(N("!(a -> b)"), "a & !b");
  EXPECT_EQ(N("a <-> b"), "a & b | !a & !b");
  EXPECT_EQ(N("a xor b"), "a & !b | !a & b");
  EXPECT_EQ(N("!(a xor b)"), "a & b | !a & !b");
  EXPECT_EQ(ToString(NegateNnf(ParseOrThrow("G(a -> F b)"))), "F(a & G!b)");
}

TEST(Simplify, Constants) {
  EXPECT_EQ(S("X true"), "1");
  EXPECT_EQ(S("a U false"), "0");
  EXPECT_EQ(S("true U a"), "Fa");
  EXPECT_EQ(S("false R a"), "Ga");
  EXPECT_EQ(S("a W false"), "Ga");
  EXPECT_EQ(S("a M true"), "Fa");
  EXPECT_EQ(S("G false | a"), "a");
  EXPECT_EQ(S("F(a & false)"), "0");
}

TEST(Simplify, IdempotenceAndAbsorption) {
  EXPECT_EQ(S("a U a"), "a");
  EXPECT_EQ(S("a & (a | b)"), "a");
  EXPECT_EQ(S("a | (a & b)"), "a");
  EXPECT_EQ(S("a & !a"), "0");
  EXPECT_EQ(S("Fa | !Fa"), "1");
  EXPECT_EQ(S("G a & F !a"), "0");
}

TEST(Simplify, NestedTemporalOperators) {
  EXPECT_EQ(S("F F a"), "Fa");
  EXPECT_EQ(S("G G a"), "Ga");
  EXPECT_EQ(S("G F G a"), "FGa");
  EXPECT_EQ(S("F G F a"), "GFa");
  EXPECT_EQ(S("X G F a"), "GFa");
  EXPECT_EQ(S("b U F a"), "Fa");
  EXPECT_EQ(S("b R G a"), "Ga");
  EXPECT_EQ(S("F(a U b)"), "Fb");
  EXPECT_EQ(S("G(a R b)"), "Gb");
  EXPECT_EQ(S("G(a W b)"), "G(a | b)");
  EXPECT_EQ(S("a U (a U b)"), "a U b");
  EXPECT_EQ(S("(a U b) U b"), "a U b");
  EXPECT_EQ(S("F X a"), "XFa");
  EXPECT_EQ(S("X a U X b"), "X(a U b)");
}

TEST(Simplify, MergesOverConjunctionsAndDisjunctions) {
  EXPECT_EQ(S("G a & G b"), "G(a & b)");
  EXPECT_EQ(S("F a | F b"), "F(a | b)");
  EXPECT_EQ(S("X a & X b & c"), "c & X(a & b)");
  EXPECT_EQ(S("X a | X b"), "Xa | Xb");
  EXPECT_EQ(S("F G a & F G b"), "FG(a & b)");
  EXPECT_EQ(S("G F a | G F b"), "GF(a | b)");
  EXPECT_EQ(S("(a U c) & (b U c)"), "(a & b) U c");
  EXPECT_EQ(S("(a U b) | (a U c)"), "a U (b | c)");
  EXPECT_EQ(S("(a R b) & (a R c)"), "a R (b & c)");
  EXPECT_EQ(S("(a R c) | (b R c)"), "(a | b) R c");
}

TEST(Simplify, SyntacticImplication) {
  EXPECT_EQ(S("G a & a"), "Ga");
  EXPECT_EQ(S("G a | a"), "a");
  EXPECT_EQ(S("(a U b) & (a | b)"), "a U b");
  EXPECT_EQ(S("G !b & (a U b)"), "0");
  EXPECT_EQ(S("F b | (a U b)"), "Fb");
  EXPECT_EQ(S("G(a & b) & G a"), "G(a & b)");
}

// The simplifier's rewrites (Spot's basic rules, eventual/universal/suspendable operands).
TEST(Simplify, SuspendableParts) {
  EXPECT_EQ(S("F(a & GFb)"), "Fa & GFb");
  EXPECT_EQ(S("G(a | FGb)"), "Ga | FGb");
  EXPECT_EQ(S("GF(a | X b)"), "GF(a | b)");
  EXPECT_EQ(S("FG(a & X b)"), "FG(a & b)");
  EXPECT_EQ(S("G(a & X F b)"), "G(a & Fb)");
  EXPECT_EQ(S("a U (b | GFc)"), "GFc | a U b");
  EXPECT_EQ(S("a R (b & FGc)"), "FGc & a R b");
  EXPECT_EQ(S("X F a W F b"), "Fb | GFa");
  EXPECT_EQ(S("G b W c"), "c | Gb");
}

// Eventual parts (e = F e) leave the right of U and W, universal ones (u = G u) the
// right of R and M, and an eventual left operand makes M a conjunction.
TEST(Simplify, EventualAndUniversalPartsLeaveOperands) {
  EXPECT_EQ(S("a U (b | F c)"), "Fc | a U b");
  EXPECT_EQ(S("a W (b | F c)"), "Fc | a W b");
  EXPECT_EQ(S("a R (b & G c)"), "Gc & a R b");
  EXPECT_EQ(S("a M (b & G c)"), "Gc & a M b");
  EXPECT_EQ(S("X F b M !e"), "!e & XFb");  // the dual of G b W c = c | G b
  // Not where the rule does not hold: a universal part of U's right, an eventual one of R's.
  EXPECT_EQ(S("a U (b & G c)"), "a U (b & Gc)");
  EXPECT_EQ(S("a R (b | F c)"), "a R (b | Fc)");
}

TEST(Simplify, OperandsThatImplyEachOther) {
  EXPECT_EQ(S("(a & b) U a"), "a");
  EXPECT_EQ(S("!a U (a | b)"), "F(a | b)");
  EXPECT_EQ(S("a R (a & b)"), "a & b");
  EXPECT_EQ(S("a M !a"), "0");
  EXPECT_EQ(S("a | (!a & b)"), "a | b");
  EXPECT_EQ(S("G(!c & F c)"), "0");
  EXPECT_EQ(S("F b | F(a & X F b)"), "Fb");  // F(a & X F b) implies F b
}

TEST(Simplify, ThePapersFig3Formula) {
  EXPECT_EQ(S("G(h -> s) & G(!h -> F p)"), "G((h | Fp) & (!h | s))");
}

TEST(Simplify, IsIdempotent) {
  for (const char* text : {"G(a -> X(b U c)) & F G !d", "(a W b) M (X c R d)", "!(a <-> F b)"}) {
    const Formula once = Simplify(ParseOrThrow(text));
    EXPECT_EQ(Simplify(once), once) << text;
  }
}

}  // namespace
}  // namespace rtlplan::logic
