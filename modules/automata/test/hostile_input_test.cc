// Translations and HOA files whose work the state budget did not bound, and
// HOA text the reader accepted though the format forbids it.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "rtlplan/automata/io.h"
#include "rtlplan/automata/translate.h"
#include "rtlplan/core/budget.h"
#include "rtlplan/logic/parser.h"
#include "rtlplan/logic/word.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::automata {
namespace {

std::string Responses(int n) {
  std::string f;
  for (int i = 0; i < n; ++i)
    f += (i ? " & " : "") + std::string("G(p") + std::to_string(i) + " -> F q" + std::to_string(i) +
         ")";
  return f;
}

// H1, H2: the state budget did not bound the work; the work budget does, and says which
// option raises it.
TEST(Issue32, TheWorkBudgetStopsATranslationAndNamesItsOption) {
  TranslateOptions o;
  o.max_work = 2'000'000;
  for (const std::string& text :
       {Responses(8),
        std::string("F p0 & F p1 & F p2 & F p3 & F p4 & F p5 & F p6 & F p7 & "
                    "F p8 & F p9 & F p10 & F p11 & F p12 & F p13 & F p14 & F p15"),
        std::string("p0 xor p1 xor p2 xor p3 xor p4 xor p5 xor p6 xor p7 xor p8 xor p9 xor p10 "
                    "xor p11 xor p12 xor p13 xor p14 xor p15 xor p16 xor p17 xor p18 xor p19")}) {
    TranslateWork work;
    RTLPLAN_EXPECT_THROW_MESSAGE(
        (void)Translate(logic::ParseOrThrow(text), o, {}, &work), BudgetExceeded,
        "the translation needs more than 2,000,000 steps of work (its budget; --max-work "
        "raises it)");
    EXPECT_GT(work.construction, o.max_work);
    EXPECT_LE(work.construction, o.max_work + (std::uint64_t{1} << 20));  // stopped at once
  }
  // The state budget's message names its option too.
  TranslateOptions few;
  few.max_states = 3;
  RTLPLAN_EXPECT_THROW_MESSAGE((void)Translate(logic::ParseOrThrow("X X X X a"), few),
                               std::length_error, "tableau states (--max-states raises it)");
}

// When the reductions' budget runs out, the automaton is as correct, only not reduced.
TEST(Issue32, StoppedReductionsLeaveACorrectAutomaton) {
  const logic::Formula f = logic::ParseOrThrow(Responses(3));
  TranslateWork full_work, cut_work;
  const Automaton full = Translate(f, {}, {}, &full_work);
  EXPECT_FALSE(full_work.reductions_stopped);
  TranslateOptions o;
  o.max_work = full_work.construction + 1000;  // the construction fits, few reductions do
  const Automaton cut = Translate(f, o, {}, &cut_work);
  EXPECT_TRUE(cut_work.reductions_stopped);
  EXPECT_GE(cut.num_states(), full.num_states());
  std::mt19937_64 rng(32);
  for (int k = 0; k < 300; ++k) {
    const logic::LassoWord w = logic::RandomWord(full.aps(), 3, 4, rng);
    EXPECT_EQ(Accepts(cut, w), logic::Evaluate(f, w)) << logic::ToString(w);
  }
}

// H3: a chain of 999 X is 1,001 states in a chain, in bounded work (5.6 s before: the
// simulation compared every pair of states once per layer).
TEST(Issue32, ALongChainOfNextIsCheap) {
  std::string text;
  for (int i = 0; i < 999; ++i) text += "X ";
  text += "a";
  TranslateWork work;
  const Automaton a = Translate(logic::ParseOrThrow(text), {}, {}, &work);
  EXPECT_EQ(a.num_states(), 1001u);
  EXPECT_EQ(a.num_edges(), 1001u);
  EXPECT_LE(work.construction + work.reductions, 2 * kDefaultMaxWork);
}

// A chain of some 40 xor (round two's fuzzing): its NNF is a DAG of ~80 nodes but a tree
// of 2^40 paths, which the syntactic-class test walked path by path (translate never
// ended, in no budget). Each subformula is classified once now.
TEST(Issue32, AnXorChainIsClassifiedOncePerSubformula) {
  // The fuzzer's input (fuzz/corpus/ltl_parse/regression_fuzz_xor_chain.ltl, its first line).
  const logic::Formula f = logic::ParseOrThrow(
      "p0 xor p1 xor p2 xor p3 xor p4 xor p5 xor p6 xor p7 xor p8 xor p9p27 xor p28 xor p29 xor "
      "p30 xor p310 xor p1 xor p2 xor p3 xor p4 xor p5 xor p6 xor p7 xor p8 xor p9p27 xor p28 xor "
      "p29 xor p30 xor p31 xor p32 xor p32 xor p34 xor p35 xor p36 xor p37 xor p38 xor p39");
  TranslateWork work;
  const Automaton a = Translate(f, {}, {}, &work);
  EXPECT_LE(a.num_states(), 4u);
  std::mt19937_64 rng(40);
  for (int k = 0; k < 100; ++k) {
    const logic::LassoWord w = logic::RandomWord(a.aps(), 3, 4, rng);
    EXPECT_EQ(Accepts(a, w), logic::Evaluate(f, w)) << logic::ToString(w);
  }
}

Result<Automaton> Hoa(const std::string& text) { return ReadHoa(text, {.source_name = "t.hoa"}); }

std::string FirstError(const Result<Automaton>& r) {
  return r.diagnostics().empty() ? std::string("(none)") : Render(r.diagnostics().front(), "");
}

const std::string kHead = "HOA: v1\nStates: 2\nStart: 0\nAP: 2 \"a\" \"b\"\n";
const std::string kBody = "--BODY--\nState: 0 {0}\n[0] 1\n[!0] 0\nState: 1\n[t] 0\n--END--\n";

// S4-S8, M7: what the format forbids is refused at its place.
TEST(Issue32, HoaTextTheFormatForbidsIsRefused) {
  struct Case {
    std::string text;
    std::string error;
  };
  const std::vector<Case> cases = {
      {kHead + "Acceptance: 1 (Inf(0)\n" + kBody,
       "t.hoa:5:22: error: expected ')' to close the '(' at column 15 of the acceptance "
       "condition, found the end of the line"},
      {kHead + "Acceptance: 1 Inf(0)))\n" + kBody,
       "t.hoa:5:21: error: unmatched ')' in the acceptance condition"},
      {kHead + "Acceptance: 1 Inf(0)\n" + kBody + "this is not HOA at all [[[\n",
       "t.hoa:13:1: error: unexpected 'this' after '--END--'"},
      {kHead + "Acceptance: 1 Inf(0)\nAlias: @x 0\nAlias: @x 1\n" + kBody,
       "t.hoa:7:8: error: alias @x is defined twice (first on line 6)"},
      {"HOA: v1\nStates: 1\nStart: 0\nAP: 2 \"a\" \"a\"\nAcceptance: 1 Inf(0)\n--BODY--\n"
       "State: 0 {0}\n[0] 0\n--END--\n",
       "t.hoa:4:11: error: proposition \"a\" is listed twice in 'AP:'"},
      {std::string("HOA: v1\nStates: 1\nStart: 0\nAP: 1 \"a\0b\"\nAcceptance: 1 Inf(0)\n", 60) +
           "--BODY--\nState: 0 {0}\n[0] 0\n--END--\n",
       "t.hoa:4:7: error: a proposition's name has a control character (a NUL, a newline)"},
      {kHead + "Acceptance: 1 Inf(0)\n--BODY--\nState: 0 {0}\n[0]\n--END--\n",
       "t.hoa:8:4: error: expected a destination state, found the end of the line"},
  };
  for (const Case& c : cases) {
    const Result<Automaton> r = Hoa(c.text);
    EXPECT_FALSE(r.ok()) << c.text;
    EXPECT_EQ(FirstError(r), c.error + "\n") << c.text;
  }
  // Implicit labels: 2^|AP| edges per state at any number of propositions.
  std::string ap30 = "HOA: v1\nStates: 1\nStart: 0\nAP: 30";
  for (int i = 0; i < 30; ++i) ap30 += " \"p" + std::to_string(i) + "\"";
  ap30 +=
      "\nAcceptance: 1 Inf(0)\nproperties: implicit-labels\n--BODY--\nState: 0 {0}\n0\n0\n"
      "--END--\n";
  EXPECT_EQ(FirstError(Hoa(ap30)),
            "t.hoa:9:1: error: with implicit labels a state has 2^30 edges, this one has 2\n");
  // A second automaton after --END-- is read alone, with a warning.
  const Result<Automaton> two =
      Hoa(kHead + "Acceptance: 1 Inf(0)\n" + kBody + kHead + "Acceptance: 1 Inf(0)\n" + kBody);
  ASSERT_TRUE(two.ok());
  EXPECT_EQ(FirstError(two),
            "t.hoa:13:1: warning: another automaton follows '--END--': only the first is read\n");
}

// H7: 2^16 implicitly labelled edges (a 128 KB file) are one edge per destination, read
// in a bounded number of steps; over the budget, the reader says so.
TEST(Issue32, ManyImplicitLabelsAreReadInBoundedWork) {
  std::string text = "HOA: v1\nStates: 2\nStart: 0\nAP: 16";
  for (int i = 0; i < 16; ++i) text += " \"p" + std::to_string(i) + "\"";
  text += "\nAcceptance: 1 Inf(0)\n--BODY--\nState: 0 {0}\n";
  for (int k = 0; k < (1 << 16); ++k) text += (k % 3 == 0) ? "1\n" : "0\n";
  text += "State: 1\n[t] 0\n--END--\n";
  const Result<Automaton> r = ReadHoa(text, {.max_work = 10'000'000});
  ASSERT_TRUE(r.ok()) << FirstError(r);
  EXPECT_EQ(r.value().out(0).size(), 2u);
  const Result<Automaton> cut = ReadHoa(text, {.source_name = "t.hoa", .max_work = 1000});
  ASSERT_FALSE(cut.ok());
  EXPECT_EQ(FirstError(cut),
            "t.hoa: error: cannot read the automaton: reading the automaton needs more than 1,000 "
            "steps of work (its budget; --max-work raises it)\n");
}

}  // namespace
}  // namespace rtlplan::automata
