#include "rtlplan/logic/parser.h"

#include <gtest/gtest.h>

#include "rtlplan/logic/printer.h"

namespace rtlplan::logic {
namespace {

using F = Formula;

F P(std::string_view text) { return ParseOrThrow(text); }
const F a = F::Ap("a"), b = F::Ap("b"), c = F::Ap("c"), d = F::Ap("d");

TEST(Parser, EveryOperatorAndSpelling) {
  EXPECT_EQ(P("true"), F::True());
  EXPECT_EQ(P("1"), F::True());
  EXPECT_EQ(P("false"), F::False());
  EXPECT_EQ(P("0"), F::False());
  for (const char* s : {"!a", "~a"}) EXPECT_EQ(P(s), F::Not(a)) << s;
  EXPECT_EQ(P("X a"), F::X(a));
  for (const char* s : {"F a", "<> a", "<>a"}) EXPECT_EQ(P(s), F::F(a)) << s;
  for (const char* s : {"G a", "[] a", "[]a"}) EXPECT_EQ(P(s), F::G(a)) << s;
  for (const char* s : {"a & b", "a && b", "a /\\ b"}) EXPECT_EQ(P(s), F::And(a, b)) << s;
  for (const char* s : {"a | b", "a || b", "a \\/ b"}) EXPECT_EQ(P(s), F::Or(a, b)) << s;
  for (const char* s : {"a -> b", "a => b", "a --> b"}) EXPECT_EQ(P(s), F::Implies(a, b)) << s;
  for (const char* s : {"a <-> b", "a <=> b", "a <--> b"}) EXPECT_EQ(P(s), F::Equiv(a, b)) << s;
  for (const char* s : {"a xor b", "a ^ b"}) EXPECT_EQ(P(s), F::Xor(a, b)) << s;
  EXPECT_EQ(P("a U b"), F::U(a, b));
  EXPECT_EQ(P("a R b"), F::R(a, b));
  EXPECT_EQ(P("a V b"), F::R(a, b));
  EXPECT_EQ(P("a W b"), F::W(a, b));
  EXPECT_EQ(P("a M b"), F::M(a, b));
}

TEST(Parser, PrecedenceTable) {
  // Unary binds tighter than U (Spot parses `F c U d` as `(F c) U d`).
  EXPECT_EQ(P("F c U d"), F::U(F::F(c), d));
  EXPECT_EQ(P("!a U b"), F::U(F::Not(a), b));
  EXPECT_EQ(P("X a R b"), F::R(F::X(a), b));
  // U, R, W, M: right-associative, tighter than &.
  EXPECT_EQ(P("a U b U c"), F::U(a, F::U(b, c)));
  EXPECT_EQ(P("a U b R c"), F::U(a, F::R(b, c)));
  EXPECT_EQ(P("a & b U c"), F::And(a, F::U(b, c)));
  // & tighter than xor, tighter than |, tighter than -> and <->.
  EXPECT_EQ(P("a | b xor c & d"), F::Or(a, F::Xor(b, F::And(c, d))));
  EXPECT_EQ(P("a xor b xor c"), F::Xor(F::Xor(a, b), c));
  EXPECT_EQ(P("a -> b | c"), F::Implies(a, F::Or(b, c)));
  // -> and <-> share a level and are right-associative.
  EXPECT_EQ(P("a -> b -> c"), F::Implies(a, F::Implies(b, c)));
  EXPECT_EQ(P("a <-> b -> c"), F::Equiv(a, F::Implies(b, c)));
  EXPECT_EQ(P("a -> b <-> c"), F::Implies(a, F::Equiv(b, c)));
  // Parentheses override.
  EXPECT_EQ(P("(a -> b) -> c"), F::Implies(F::Implies(a, b), c));
  EXPECT_EQ(P("F (c U d)"), F::F(F::U(c, d)));
  EXPECT_EQ(P("G((y & z) -> F c U d)"),
            F::G(F::Implies(F::And(F::Ap("y"), F::Ap("z")), F::U(F::F(c), d))));
}

TEST(Parser, GluedTemporalLettersAreOperators) {
  EXPECT_EQ(P("Fp0"), F::F(F::Ap("p0")));
  EXPECT_EQ(P("GFa"), F::G(F::F(a)));
  EXPECT_EQ(P("FGp3"), F::F(F::G(F::Ap("p3"))));
  EXPECT_EQ(P("FX(a)"), F::F(F::X(a)));
  EXPECT_EQ(P("G!a"), F::G(F::Not(a)));
  EXPECT_EQ(P("aUb"), F::Ap("aUb"));  // only whole words are binary operators
}

// As in Spot, F, G or X followed by a digit starts a proposition ("X0" is
// not X false), and the printer never writes such a glued constant.
TEST(Parser, OperatorLetterAndDigitIsAPropositionAsInSpot) {
  EXPECT_EQ(P("X1"), F::Ap("X1"));
  EXPECT_EQ(P("F0a"), F::Ap("F0a"));
  EXPECT_EQ(P("G1 & X 0"), F::And(F::Ap("G1"), F::X(F::False())));
  EXPECT_EQ(P("X 1"), F::X(F::True()));
  EXPECT_EQ(P("XF 0"), F::X(F::F(F::False())));
  // Right after an operand a name cannot start with U, R, V, W or M: Spot's reading.
  EXPECT_EQ(P("a Ub"), F::U(a, F::Ap("b")));
  EXPECT_EQ(P("True | FALSE"), F::True());
  EXPECT_EQ(P("trueish"), F::Ap("trueish"));
  EXPECT_EQ(P("a + b"), F::Or(a, F::Ap("b")));
  EXPECT_EQ(P("() a"), F::X(a));
  EXPECT_EQ(P("/* a comment /* nested */ */ a"), a);
  EXPECT_EQ(P("\"a\\nb\""), F::Ap("anb"));  // a backslash takes the next byte
  for (const char* text : {"X 0", "F 1", "G 0 | a", "X(X 0)", "!X 1"}) {
    const Formula f = P(text);
    EXPECT_EQ(ToString(f).find("X0"), std::string::npos) << ToString(f);
    EXPECT_EQ(P(ToString(f)), f) << text << " printed as " << ToString(f);
  }
}

TEST(Parser, QuotedAndDottedNames) {
  EXPECT_EQ(P("\"wipe left\" U b"), F::U(F::Ap("wipe left"), b));
  EXPECT_EQ(P("\"Fetch\""), F::Ap("Fetch"));
  EXPECT_EQ(P("\"say \\\"hi\\\"\""), F::Ap("say \"hi\""));
  EXPECT_EQ(P("arm.gripper_open"), F::Ap("arm.gripper_open"));
  EXPECT_EQ(P("_x1"), F::Ap("_x1"));
  EXPECT_EQ(P("\"U\" U \"true\""), F::U(F::Ap("U"), F::Ap("true")));
}

TEST(Parser, NewlinesAreWhiteSpace) {
  EXPECT_EQ(P("G(a ->\n   F b)"), F::G(F::Implies(a, F::F(b))));
}

TEST(Parser, ReportsEveryErrorWithLineAndColumn) {
  const ParseResult r = Parse("(a & ) | b c\n & )");
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(r.diagnostics.size(), 4u) << Render(r.diagnostics, r.input);
  EXPECT_EQ(r.diagnostics[0].message, "missing right operand for '&'");
  EXPECT_EQ(r.diagnostics[0].location, (SourceLocation{1, 6}));
  EXPECT_EQ(r.diagnostics[1].message, "missing operator before 'c'");
  EXPECT_EQ(r.diagnostics[1].location, (SourceLocation{1, 12}));
  EXPECT_EQ(r.diagnostics[2].message, "missing right operand for '&'");
  EXPECT_EQ(r.diagnostics[2].location, (SourceLocation{2, 4}));
  EXPECT_EQ(r.diagnostics[3].message, "unmatched ')'");
}

TEST(Parser, UnclosedParenthesisPointsAtTheOpening) {
  const ParseResult r = Parse("G (hot -> stir) & G (!hot -> F press", {.source_name = "<spec>"});
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(Render(r.diagnostics, r.input),
            "<spec>:1:37: error: expected ')' to close the '(' at column 21\n"
            "  G (hot -> stir) & G (!hot -> F press\n"
            "                      ~               ^\n");
}

TEST(Parser, PositionsRespectTheEmbeddingOffset) {
  ParseOptions o;
  o.source_name = "spec.yaml";
  o.first_line = 7;
  o.first_column = 12;
  const ParseResult r = Parse("a & & b\n  & c $", o);
  ASSERT_EQ(r.diagnostics.size(), 2u);
  EXPECT_EQ(r.diagnostics[0].location, (SourceLocation{7, 16}));
  EXPECT_EQ(r.diagnostics[1].location, (SourceLocation{8, 7}));
  EXPECT_EQ(r.diagnostics[1].message, "unexpected character '$'");
}

TEST(Parser, EmptyAndBlankInput) {
  for (const char* s : {"", "   ", "\n"}) {
    const ParseResult r = Parse(s);
    ASSERT_EQ(r.diagnostics.size(), 1u);
    EXPECT_EQ(r.diagnostics[0].message, "empty formula");
  }
  EXPECT_EQ(Parse("( )").diagnostics.at(0).message, "empty parentheses");
  EXPECT_EQ(Parse("()").diagnostics.at(0).message, "missing operand for '()'");  // () is X
}

TEST(Parser, RefusesNestingDeeperThanTheLimit) {
  std::string deep(5000, '(');
  deep += "a";
  deep += std::string(5000, ')');
  const ParseResult r = Parse(deep);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].message, "formula nested too deeply (more than 1000 levels)");
  EXPECT_TRUE(Parse(std::string(5000, '!') + "a").diagnostics.size() == 1u);
  std::string chain = "a";
  for (int i = 0; i < 3000; ++i) chain += " xor a";
  EXPECT_FALSE(Parse(chain).ok());
  std::string nested = "a";
  for (int i = 0; i < 500; ++i) nested = "(" + nested + ")";
  EXPECT_TRUE(Parse(nested).ok());
}

TEST(Parser, LongConjunctionChainsAreLinear) {
  std::string text = "p0";
  for (int i = 1; i < 20000; ++i) text += " & p" + std::to_string(i);
  const ParseResult r = Parse(text);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.formula.num_children(), 20000u);
}

TEST(Parser, BadNamesAndCharacters) {
  EXPECT_EQ(
      Parse("2a U b").diagnostics.at(0).message,
      "'2a' is not a valid atomic proposition (a name starts with a letter, '_' or '.'); quote "
      "it "
      "as \"2a\"");
  EXPECT_EQ(Parse("a = b").diagnostics.at(0).message,
            "unexpected '='; did you mean '->' or '<->'?");
  EXPECT_EQ(Parse("\"open").diagnostics.at(0).message,
            "unterminated quoted atomic proposition (missing closing '\"')");
  EXPECT_EQ(Parse("{a}").diagnostics.at(0).message,
            "unexpected '{' (SERE and PSL operators are not supported; use LTL)");
  EXPECT_EQ(Parse("a U").diagnostics.at(0).message, "missing right operand for 'U'");
  EXPECT_EQ(Parse("G").diagnostics.at(0).message, "missing operand for 'G'");
  EXPECT_EQ(Parse("& a").diagnostics.at(0).message, "missing left operand for '&'");
}

TEST(Parser, ParseLinesSkipsCommentsAndKeepsLineNumbers) {
  const ParseLinesResult r = ParseLines("# header\nG a\n\n  F (b\nX c\n", "set.ltl");
  ASSERT_EQ(r.formulas.size(), 2u);
  EXPECT_EQ(r.lines, (std::vector<int>{2, 5}));
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].source, "set.ltl");
  EXPECT_EQ(r.diagnostics[0].location.line, 4);
}

TEST(Parser, ParsesThePapersSpecs) {
  const ParseResult r = Parse(
      "G((eraser & left & !stain) -> wleft) & G((eraser & right & !stain) -> wright) & "
      "((eraser & stain) -> sp) & (!eraser -> ep) & G((eraser & stain) -> (sp U wstain))");
  ASSERT_TRUE(r.ok()) << Render(r.diagnostics, r.input);
  EXPECT_EQ(AtomicPropositions(r.formula).size(), 9u);
}

}  // namespace
}  // namespace rtlplan::logic

namespace rtlplan::logic {
namespace {

// Long chains of right-associative operators are refused before they
// recurse (they used to overflow the stack), and long n-ary chains parse in
// linear time.
TEST(Parser, LongOperatorChainsAreBoundedOrLinear) {
  for (const char* op : {" U ", " R ", " W ", " M ", " -> ", " <-> "}) {
    std::string text = "a";
    for (int i = 0; i < 20000; ++i) text += std::string(op) + "a";
    const ParseResult r = Parse(text);
    ASSERT_FALSE(r.ok()) << op;
    EXPECT_NE(r.diagnostics.at(0).message.find("nested too deeply"), std::string::npos)
        << r.diagnostics.at(0).message;
  }
  for (const char* op : {" & ", " | "}) {
    std::string text = "p0";
    for (int i = 1; i < 100000; ++i) text += std::string(op) + "p" + std::to_string(i);
    const ParseResult r = Parse(text);
    ASSERT_TRUE(r.ok()) << op;
    EXPECT_EQ(r.formula.num_children(), 100000u);
    EXPECT_EQ(r.aps.size(), 100000u);
    EXPECT_EQ(r.aps.back().location.column,
              static_cast<int>(text.size() - std::string("p99999").size()) + 1);
  }
}

}  // namespace
}  // namespace rtlplan::logic
