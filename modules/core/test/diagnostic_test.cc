#include "rtlplan/core/diagnostic.h"

#include <gtest/gtest.h>

namespace rtlplan {
namespace {

TEST(Diagnostic, RendersCaretUnderColumnAndRelatedMark) {
  Diagnostic d;
  d.source = "<spec>";
  d.location = {1, 37};
  d.related = {1, 21};
  d.message = "expected ')' to close the '(' at column 21";
  const std::string text = "G (hot -> stir) & G (!hot -> F press";
  EXPECT_EQ(Render(d, text),
            "<spec>:1:37: error: expected ')' to close the '(' at column 21\n"
            "  G (hot -> stir) & G (!hot -> F press\n"
            "                      ~               ^\n");
}

TEST(Diagnostic, UnderlinesLengthAndPicksTheRightLine) {
  Diagnostic d;
  d.source = "spec.yaml";
  d.location = {2, 3};
  d.length = 4;
  d.severity = Severity::kWarning;
  d.message = "unused proposition";
  EXPECT_EQ(Render(d, "first\n  wipe here\nthird"),
            "spec.yaml:2:3: warning: unused proposition\n"
            "    wipe here\n"
            "    ^~~~\n");
}

TEST(Diagnostic, KeepsTabsSoTheCaretLinesUp) {
  Diagnostic d;
  d.source = "f";
  d.location = {1, 3};
  d.message = "m";
  EXPECT_EQ(Render(d, "\ta b"), "f:1:3: error: m\n  \ta b\n  \t ^\n");
}

TEST(Diagnostic, WithoutLocationPrintsOnlyTheMessage) {
  Diagnostic d;
  d.source = "x";
  d.message = "cannot open file";
  EXPECT_EQ(Render(d, ""), "x: error: cannot open file\n");
}

TEST(Diagnostic, CaretPastTheEndOfTheLine) {
  Diagnostic d;
  d.source = "f";
  d.location = {1, 4};
  d.message = "missing operand";
  EXPECT_EQ(Render(d, "a &"), "f:1:4: error: missing operand\n  a &\n     ^\n");
}

TEST(Diagnostic, LocationOfCountsLinesAndColumns) {
  EXPECT_EQ(LocationOf("ab\ncd", 0), (SourceLocation{1, 1}));
  EXPECT_EQ(LocationOf("ab\ncd", 4), (SourceLocation{2, 2}));
  EXPECT_EQ(LocationOf("ab", 99), (SourceLocation{1, 3}));
  EXPECT_EQ(SourceLine("a\r\nb", 1), "a");
  EXPECT_EQ(SourceLine("a\nb", 3), "");
}

TEST(Diagnostic, HasErrorsIgnoresWarnings) {
  std::vector<Diagnostic> ds(1);
  ds[0].severity = Severity::kWarning;
  EXPECT_FALSE(HasErrors(ds));
  ds.emplace_back();
  EXPECT_TRUE(HasErrors(ds));
}

}  // namespace
}  // namespace rtlplan

namespace rtlplan {
namespace {

TEST(Diagnostic, AListShowsTheFirstHundredAndCountsTheRest) {
  std::vector<Diagnostic> many(150);
  std::string text;
  for (int i = 0; i < 150; ++i) {
    many[i].source = "f.yaml";
    many[i].location = {i + 1, 1};
    many[i].message = "mistake " + std::to_string(i);
    text += "k" + std::to_string(i) + ": v\n";
  }
  const std::string out = Render(many, text);
  EXPECT_NE(out.find("f.yaml:100:1: error: mistake 99"), std::string::npos);
  EXPECT_EQ(out.find("mistake 100"), std::string::npos);
  EXPECT_NE(out.find("(and 50 more diagnostics, not shown)"), std::string::npos);
  many.resize(kMaxRendered);
  EXPECT_EQ(Render(many, text).find("more diagnostics"), std::string::npos);
}

}  // namespace
}  // namespace rtlplan
