// Formulas nested as deep as the parser allows on a small stack, CRLF files,
// text that would be exponentially long, words with a diagnostic per letter.
#include <pthread.h>

#include <gtest/gtest.h>

#include <string>

#include "rtlplan/core/budget.h"
#include "rtlplan/logic/parser.h"
#include "rtlplan/logic/printer.h"
#include "rtlplan/logic/simplify.h"
#include "rtlplan/logic/word.h"

namespace rtlplan::logic {
namespace {

struct DeepRun {
  std::string text;
  bool ok = false;
  std::string first_message;
  std::string printed;
};

// Parses, and when that works prints, simplifies and evaluates: every recursive pass.
void* ParseDeep(void* arg) {
  auto* run = static_cast<DeepRun*>(arg);
  const ParseResult r = Parse(run->text);
  run->ok = r.ok();
  if (!r.ok()) {
    run->first_message = r.diagnostics.front().message;
    return nullptr;
  }
  run->printed = ToString(Simplify(r.formula)) + ToString(r.formula, Syntax::kSpin);
  (void)Evaluate(r.formula, ParseWord("cycle{a}").value());
  return nullptr;
}

DeepRun OnStack(std::size_t stack_bytes, std::string text) {
  DeepRun run;
  run.text = std::move(text);
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  EXPECT_EQ(pthread_attr_setstacksize(&attr, stack_bytes), 0);
  pthread_t t;
  EXPECT_EQ(pthread_create(&t, &attr, ParseDeep, &run), 0);
  pthread_join(t, nullptr);
  pthread_attr_destroy(&attr);
  return run;
}

std::string Repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

// C1, C2: 999 levels on a 512 KB stack (ulimit -s 512, a Python thread) crashed; now the
// limit comes from the stack the thread has, and what parses is printed and simplified.
TEST(Issue32, DeepFormulasOnASmallStackAreRefusedNotACrash) {
  for (const std::string& text :
       {Repeat("(", 999) + "a" + Repeat(")", 999), Repeat("X ", 999) + "a", Repeat("!", 999) + "a",
        Repeat("a U ", 999) + "a", Repeat("G F ", 499) + "a"}) {
    const DeepRun small = OnStack(512 * 1024, text);
    EXPECT_FALSE(small.ok) << text.substr(0, 20);
    EXPECT_NE(small.first_message.find("formula nested too deeply"), std::string::npos)
        << small.first_message;
    EXPECT_NE(small.first_message.find("as many as the stack left to this thread takes"),
              std::string::npos)
        << small.first_message;
  }
  // What the small stack takes is handled whole: parsed, printed, simplified, evaluated.
  const DeepRun fits = OnStack(512 * 1024, Repeat("X ", 40) + "a");
  EXPECT_TRUE(fits.ok) << fits.first_message;
  EXPECT_FALSE(fits.printed.empty());
  // A thread with a big stack keeps the fixed limit of 1000 levels.
  const DeepRun big = OnStack(64 << 20, Repeat("X ", 999) + "a");
  EXPECT_TRUE(big.ok) << big.first_message;
}

// M6: a CRLF file's '\r' is not counted: the mistake at the end of line 2 is column 5.
TEST(Issue32, CrlfLinesKeepTheirColumns) {
  const ParseLinesResult r = ParseLines("G a\r\nF (b\r\n", "crlf.ltl");
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].location, (SourceLocation{2, 5}));
  EXPECT_EQ(r.diagnostics[0].related, (SourceLocation{2, 3}));
}

// H4: a chain of 40 xor simplifies (its subformulas are shared) but written out it would
// be 4^20 times as long: the printer refuses, the simplifier is bounded by its budget.
TEST(Issue32, ExponentialTextIsRefusedByThePrinter) {
  std::string chain = "p0";
  for (int i = 1; i < 40; ++i) chain += " xor p" + std::to_string(i);
  const Formula f = ParseOrThrow(chain);
  EXPECT_LT(ToString(f).size(), 400u);
  const Formula s = Simplify(f);
  EXPECT_GT(s.tree_size(), std::uint64_t{1} << 40);
  try {
    (void)ToString(s);
    FAIL() << "printed";
  } catch (const std::length_error& e) {
    EXPECT_NE(std::string(e.what()).find("longer than 64 MiB"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)ToString(s, Syntax::kSpin), std::length_error);
  // Under a budget, simplification is charged and stops at its limit.
  WorkBudget budget(10, "simplifying the formula", "--max-work");
  BudgetScope scope(&budget);
  EXPECT_THROW((void)Simplify(f), BudgetExceeded);
}

// H13: a word with a mistake per letter: each placed in O(log n), the rendering capped.
TEST(Issue32, AWordWithAMistakePerLetterIsPlacedFast) {
  std::string word;
  for (int i = 0; i < 100000; ++i) word += "b; ";
  word += "cycle{a}";
  const Result<LassoWord> w = ParseWord(word, {"a"}, "<word>", true);
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.diagnostics().size(), 100000u);
  EXPECT_EQ(w.diagnostics().back().location, (SourceLocation{1, 299998}));
  const std::string shown = Render(w.diagnostics(), word);
  EXPECT_LT(shown.size(), 100000u);
  EXPECT_NE(shown.find("(and 99900 more diagnostics, not shown)"), std::string::npos);
}

}  // namespace
}  // namespace rtlplan::logic
