#include <gtest/gtest.h>

#include <random>

#include "rtlplan/automata/io.h"
#include "rtlplan/automata/product.h"
#include "rtlplan/automata/translate.h"
#include "rtlplan/logic/parser.h"
#include "rtlplan/logic/printer.h"
#include "rtlplan/logic/random.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::automata {
namespace {

// As Spot's `ltl2tgba -B -H 'G(a -> F b)'` writes it.
constexpr const char* kSpotSba = R"hoa(HOA: v1
name: "G(a -> Fb)"
States: 2
Start: 0
AP: 2 "a" "b"
acc-name: Buchi
Acceptance: 1 Inf(0)
properties: trans-labels explicit-labels state-acc complete
properties: stutter-invariant
--BODY--
State: 0 {0}
[!0 | 1] 0
[0&!1] 1
State: 1
[1] 0
[!1] 1
--END--
)hoa";

// As Spot's `ltl2tgba -H 'GFa & GFb'` writes it (transition-based, generalized).
constexpr const char* kSpotTgba = R"hoa(HOA: v1
name: "GFa & GFb"
States: 1
Start: 0
AP: 2 "a" "b"
acc-name: generalized-Buchi 2
Acceptance: 2 Inf(0)&Inf(1)
properties: trans-labels explicit-labels trans-acc complete
properties: deterministic stutter-invariant
--BODY--
State: 0
[!0&!1] 0
[0&!1] 0 {0}
[!0&1] 0 {1}
[0&1] 0 {0 1}
--END--
)hoa";

bool Acc(const Automaton& a, std::string_view w) { return Accepts(a, logic::ParseWord(w).value()); }

TEST(Hoa, ReadsSpotsStateBasedOutput) {
  Result<Automaton> r = ReadHoa(kSpotSba);
  ASSERT_TRUE(r.ok()) << Render(r.diagnostics(), kSpotSba);
  const Automaton& a = r.value();
  EXPECT_EQ(a.num_states(), 2u);
  EXPECT_TRUE(a.is_accepting(0));
  EXPECT_TRUE(Acc(a, "a; b; cycle{{}}"));
  EXPECT_FALSE(Acc(a, "a; cycle{{}}"));
}

TEST(Hoa, DegeneralizesGeneralizedTransitionAcceptanceOnLoad) {
  Result<Automaton> r = ReadHoa(kSpotTgba);
  ASSERT_TRUE(r.ok()) << Render(r.diagnostics(), kSpotTgba);
  EXPECT_TRUE(r.value().state_based());
  EXPECT_TRUE(Acc(r.value(), "cycle{a; b}"));
  EXPECT_FALSE(Acc(r.value(), "cycle{a}"));
  Result<Automaton> g = ReadHoa(kSpotTgba, {.state_based = false});
  ASSERT_TRUE(g.ok());
  EXPECT_EQ(g.value().num_acc_sets(), 2);
  EXPECT_EQ(g.value().num_states(), 1u);
}

TEST(Hoa, AliasesImplicitLabelsAndSeveralStartStates) {
  const char* text = R"hoa(HOA: v1
States: 3
Start: 0
Start: 1
AP: 1 "p"
Alias: @p 0
Acceptance: 1 Inf(0)
properties: implicit-labels
--BODY--
State: 0 /* a comment */ {0}
1 0
State: 1
2 2
State: 2 {0}
2 2
--END--)hoa";
  Result<Automaton> r = ReadHoa(text);
  ASSERT_TRUE(r.ok()) << Render(r.diagnostics(), text);
  // From 0: !p -> 1, p -> 0 (implicit labels: valuation k for the k-th edge).
  EXPECT_TRUE(Acc(r.value(), "cycle{p}"));
  EXPECT_TRUE(Acc(r.value(), "{}; cycle{{}}"));  // via start state 1
  const char* aliased =
      "HOA: v1\nStates: 1\nStart: 0\nAP: 1 \"p\"\nAlias: @p 0\n"
      "Acceptance: 1 Inf(0)\n--BODY--\nState: 0 {0}\n[@p] 0\n--END--\n";
  Result<Automaton> ra = ReadHoa(aliased);
  ASSERT_TRUE(ra.ok()) << Render(ra.diagnostics(), aliased);
  EXPECT_TRUE(Acc(ra.value(), "cycle{p}"));
  EXPECT_FALSE(Acc(ra.value(), "cycle{{}}"));
}

TEST(Hoa, ErrorsHaveLineAndColumn) {
  const char* bad =
      "HOA: v1\nStates: 1\nStart: 0\nAP: 1 \"p\"\nAcceptance: 1 Inf(0)\n"
      "--BODY--\nState: 0\n[0 & 3] 0\n--END--\n";
  Result<Automaton> r = ReadHoa(bad, {.source_name = "x.hoa"});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(Render(r.diagnostics(), bad),
            "x.hoa:8:6: error: proposition 3 is not declared (AP: has 1)\n  [0 & 3] 0\n       ^\n");
  EXPECT_FALSE(ReadHoa("HOA: v1\nAcceptance: 2 Inf(0) | Fin(1)\n--BODY--\n--END--").ok());
  EXPECT_FALSE(ReadHoa("").ok());
  EXPECT_FALSE(ReadHoa("HOA: v1\nStates: 1\nStart: 0\nAcceptance: 1 Inf(0)\n--BODY--\n"
                       "State: 0\n[t] 0 & 0\n--END--")
                   .ok());
  EXPECT_EQ(ReadHoa("HOA: v1\nStates: 1\nAcceptance: 1 Inf(0)\n--BODY--\nState: 0\n[t] 5\n--END--")
                .diagnostics()
                .at(0)
                .message,
            "destination state 5 is out of range");
  // Numbers too long to be states are named as such (not as state -1).
  EXPECT_EQ(ReadHoa("HOA: v1\nStates: 1\nStart: 4294967295\nAcceptance: 1 Inf(0)\n--BODY--\n"
                    "State: 0\n[t] 0\n--END--")
                .diagnostics()
                .at(0)
                .message,
            "start state (a number of more than 9 digits) is out of range");
  EXPECT_EQ(ReadHoa("HOA: v1\nStates: 1\nAcceptance: 1 Inf(0)\n--BODY--\nState: 0\n[t] "
                    "4294967296\n--END--")
                .diagnostics()
                .at(0)
                .message,
            "destination state (a number of more than 9 digits) is out of range");
}

TEST(HoaProperty, WriteThenReadIsTheSameAutomaton) {
  const testing::PropertyRun run(300);
  for (int i = 0; i < run.count(); ++i) {
    auto rng = run.rng(i);
    logic::RandomFormulaOptions o;
    o.aps = logic::NumberedAps(3);
    o.tree_size = 3 + static_cast<int>(rng() % 15);
    const logic::Formula f = logic::RandomFormula(o, rng);
    for (bool sb : {true, false}) {
      TranslateOptions to;
      to.state_based = sb;
      const Automaton a = Translate(f, to, o.aps);
      const std::string text = ToHoa(a);
      Result<Automaton> back = ReadHoa(text, {.state_based = sb});
      ASSERT_TRUE(back.ok()) << run.Reproduce(i) << "\n" << Render(back.diagnostics(), text);
      ASSERT_EQ(ToHoa(back.value()), text) << run.Reproduce(i);
    }
  }
}

TEST(Dot, DoubleCirclesAcceptingStatesAndPrintsLabels) {
  const Automaton a = Translate(logic::ParseOrThrow("a U b"));
  const std::string dot = ToDot(a, "a U b");
  EXPECT_NE(dot.find("doublecircle"), std::string::npos);
  EXPECT_NE(dot.find("label=\"a & !b\""), std::string::npos) << dot;
  EXPECT_NE(dot.find("init ->"), std::string::npos);
}

}  // namespace
}  // namespace rtlplan::automata

namespace rtlplan::automata {
namespace {

// Regressions from a review of the readers (text from outside).
TEST(HoaRegression, HugeNumbersAreErrorsNotUndefinedBehaviour) {
  EXPECT_FALSE(
      ReadHoa("HOA: v1\nStates: 1\nAcceptance: 1 Inf(9999999999)\n--BODY--\n--END--\n").ok());
  const Result<Automaton> big = ReadHoa(
      "HOA: v1\nStates: 999999999\nStart: 0\nAP: 1 \"a\"\nAcceptance: 1 Inf(0)\n--BODY--\n"
      "State: 0\n[0] 0 {0}\n--END--\n");
  ASSERT_FALSE(big.ok());
  EXPECT_EQ(big.diagnostics().at(0).message, "at most 1000000 states are supported");
}

TEST(HoaRegression, SetsTheConditionIgnoresAreDropped) {
  const char* text =
      "HOA: v1\nStates: 1\nStart: 0\nAP: 1 \"a\"\nAcceptance: 2 Inf(1)\n--BODY--\n"
      "State: 0\n[0] 0 {1}\n--END--\n";
  for (const bool sb : {true, false}) {
    Result<Automaton> r = ReadHoa(text, {.state_based = sb});
    ASSERT_TRUE(r.ok()) << Render(r.diagnostics(), text);
    EXPECT_TRUE(Accepts(r.value(), logic::ParseWord("cycle{a}").value())) << sb;
  }
  Result<Automaton> all = ReadHoa(
      "HOA: v1\nStates: 1\nStart: 0\nAP: 1 \"a\"\nAcceptance: 1 t\n--BODY--\nState: 0\n[t] "
      "0\n--END--\n",
      {.state_based = false});
  ASSERT_TRUE(all.ok());
  EXPECT_TRUE(Accepts(all.value(), logic::ParseWord("cycle{{}}").value()));
}

TEST(HoaRegression, ImplicitLabelsNeedOneEdgePerValuation) {
  EXPECT_FALSE(ReadHoa("HOA: v1\nStates: 1\nStart: 0\nAP: 1 \"a\"\nAcceptance: 1 Inf(0)\n"
                       "properties: implicit-labels\n--BODY--\nState: 0 {0}\n0 0 0\n--END--\n")
                   .ok());
}

TEST(HoaRegression, LabelsTooComplexForTheBddBudgetAreDiagnosed) {
  std::string text = "HOA: v1\nStates: 1\nStart: 0\nAP: 64";
  for (int i = 0; i < 64; ++i) text += " \"p" + std::to_string(i) + "\"";
  text += "\nAcceptance: 1 Inf(0)\n--BODY--\nState: 0 {0}\n[";
  for (int i = 0; i < 32; ++i)
    text += (i ? " | " : "") + std::to_string(i) + "&" + std::to_string(i + 32);
  text += "] 0\n--END--\n";
  const Result<Automaton> r = ReadHoa(text);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.diagnostics().at(0).message.find("too complex"), std::string::npos);
}

TEST(NeverClaimRegression, UnterminatedCommentIsAnError) {
  const Result<Automaton> r =
      ReadNeverClaim("never {\nT0_init:\n if\n :: (p) -> goto T0_init /* x\n fi;\n}");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.diagnostics().at(0).message, "unterminated comment");
  EXPECT_EQ(r.diagnostics().at(0).location.line, 4);
}

}  // namespace
}  // namespace rtlplan::automata

namespace rtlplan::automata {
namespace {

// The Büchi-type examples of the HOA v1 specification (the format's reference document,
// "Examples" section), written out as inputs. Each must read, and have the language of
// the formula its `name:` gives: no word of the negation is accepted (the product with
// our automaton of the negation is empty), and random lasso words agree with the
// exact evaluator.
void ExpectLanguage(const char* text, std::string_view formula) {
  const logic::Formula f = logic::ParseOrThrow(formula);
  for (const bool sb : {true, false}) {
    const Result<Automaton> r = ReadHoa(text, {.state_based = sb});
    ASSERT_TRUE(r.ok()) << Render(r.diagnostics(), text);
    const Automaton& a = r.value();
    const Automaton negated = Translate(logic::Formula::Not(f), {}, a.aps());
    EXPECT_TRUE(IsEmpty(Product(a, negated))) << formula << ", state-based " << sb;
    std::mt19937_64 rng(7);
    for (int k = 0; k < 200; ++k) {
      const logic::LassoWord w = logic::RandomWord(a.aps(), 3, 4, rng);
      ASSERT_EQ(Accepts(a, w), logic::Evaluate(f, w))
          << formula << ", state-based " << sb << ", word " << logic::ToString(w);
    }
  }
}

TEST(HoaSpecExamples, TgbaWithImplicitLabelsAndNoProperty) {
  // No `properties: implicit-labels`: the four unlabelled edges of the state (2^|AP|)
  // take the valuations in order.
  ExpectLanguage(R"hoa(HOA: v1
name: "GFa & GFb"
States: 1
Start: 0
acc-name: generalized-Buchi 2
Acceptance: 2 (Inf(0) & Inf(1))
AP: 2 "a" "b"
--BODY--
State: 0
  0       /* !a  & !b */
  0 {0}   /*  a  & !b */
  0 {1}   /* !a  &  b */
  0 {0 1} /*  a  &  b */
--END--
)hoa",
                 "GFa & GFb");
}

TEST(HoaSpecExamples, TgbaWithExplicitLabels) {
  ExpectLanguage(R"hoa(HOA: v1
name: "GFa & GFb"
States: 1
Start: 0
acc-name: generalized-Buchi 2
Acceptance: 2 (Inf(0) & Inf(1))
AP: 2 "a" "b"
--BODY--
State: 0
[!0 & !1] 0
[0 & !1]  0 {0}
[!0 & 1]  0 {1}
[0 & 1]   0 {0 1}
--END--
)hoa",
                 "GFa & GFb");
}

TEST(HoaSpecExamples, TgbaWithAliases) {
  ExpectLanguage(R"hoa(HOA: v1
name: "GFa & GF(b & c)"
States: 1
Start: 0
acc-name: generalized-Buchi 2
Acceptance: 2 (Inf(0) & Inf(1))
AP: 3 "a" "b" "c"
Alias: @a 0
Alias: @bc 1 & 2
--BODY--
State: 0
[!@a & !@bc] 0
[@a & !@bc]  0 {0}
[!@a & @bc]  0 {1}
[@a & @bc]   0 {0 1}
--END--
)hoa",
                 "GFa & GF(b & c)");
}

TEST(HoaSpecExamples, StateLabelledBuchiWithTwoStartStates) {
  // À la Wring: the labels are on the states (each edge takes its source's label), so
  // the two unlabelled edges are not implicit labels although 2 = 2^|AP|.
  ExpectLanguage(R"hoa(HOA: v1
name: "GFa"
States: 2
Start: 0
Start: 1
acc-name: Buchi
Acceptance: 1 Inf(0)
AP: 1 "a"
--BODY--
State: [0] 0 {0}
  0 1
State: [!0] 1
  0 1
--END--
)hoa",
                 "GFa");
}

TEST(HoaSpecExamples, TransitionBasedBuchiEquivalentToTheStateLabelledOne) {
  ExpectLanguage(R"hoa(HOA: v1
States: 3
Start: 0
acc-name: Buchi
Acceptance: 1 Inf(0)
AP: 1 "a"
--BODY--
State: 0
 [0] 1
 [!0]  2
State: 1  /* former state 0 */
 [0] 1 {0}
 [!0] 2 {0}
State: 2  /* former state 1 */
 [0] 1
 [!0] 2
--END--
)hoa",
                 "GFa");
}

TEST(HoaSpecExamples, MixedStateAndTransitionAcceptanceWithoutStatesHeader) {
  ExpectLanguage(R"hoa(HOA: v1
name: "GFa | G(b <-> Xa)"
Start: 0
acc-name: Buchi
Acceptance: 1 Inf(0)
AP: 2 "a" "b"
properties: explicit-labels trans-labels
--BODY--
State: 0
 [t] 1
 [1] 2
 [!1] 3
State: 1 "GFa"
 [0] 1 {0}
 [!0] 1
State: 2 "a & G(b <-> Xa)" {0}
 [0&1] 2
 [0&!1] 3
State: 3 "!a & G(b <-> Xa)" {0}
 [!0&1] 2
 [!0&!1] 3
--END--
)hoa",
                 "GFa | G(b <-> Xa)");
}

TEST(HoaSpecExamples, TransitionAcceptanceVersionOfTheMixedOne) {
  ExpectLanguage(R"hoa(HOA: v1
name: "GFa | G(b <-> Xa)"
Start: 0
acc-name: Buchi
Acceptance: 1 Inf(0)
AP: 2 "a" "b"
properties: explicit-labels trans-labels trans-acc
--BODY--
State: 0
 [t] 1
 [1] 2
 [!1] 3
State: 1 "GFa"
 [0] 1 {0}
 [!0] 1
State: 2 "a & G(b <-> Xa)"
 [0&1] 2 {0}
 [0&!1] 3 {0}
State: 3 "!a & G(b <-> Xa)"
 [!0&1] 2 {0}
 [!0&!1] 3 {0}
--END--
)hoa",
                 "GFa | G(b <-> Xa)");
}

TEST(HoaSpecExamples, StateAndEdgeMarksInOneState) {
  // The specification's two state fragments (`State: 1 {1}  [0] 2  [!0] 3 {0}` and its
  // transition-based equivalent `[0] 2 {1}  [!0] 3 {0 1}`), completed into automata over
  // `a` in which states 1, 2 and 3 all have the fragment's edges: set 1 is on every step
  // after the first, set 0 on every step that reads !a.
  std::string mixed =
      "HOA: v1\nStates: 4\nStart: 0\nacc-name: generalized-Buchi 2\n"
      "Acceptance: 2 Inf(0)&Inf(1)\nAP: 1 \"a\"\n--BODY--\nState: 0\n [t] 1\n";
  std::string edges = mixed;
  for (const char* q : {"1", "2", "3"}) {
    mixed += std::string("State: ") + q + " {1}\n [0] 2\n [!0] 3 {0}\n";
    edges += std::string("State: ") + q + "\n [0] 2 {1}\n [!0] 3 {0 1}\n";
  }
  mixed += "--END--\n";
  edges += "--END--\n";
  ExpectLanguage(mixed.c_str(), "GF!a");
  ExpectLanguage(edges.c_str(), "GF!a");
}

TEST(HoaSpecExamples, NonBuchiExamplesAreRefusedWithAReason) {
  const char* rabin = R"hoa(HOA: v1
States: 2
Start: 0
acc-name: Rabin 1
Acceptance: 2 (Fin(0) & Inf(1))
AP: 2 "a" "b"
--BODY--
State: 0 "a U b"   /* An example of named state */
  [0 & !1] 0 {0}
  [1] 1 {0}
State: 1
  [t] 1 {1}
--END--
)hoa";
  const char* alternating = R"hoa(HOA: v1
name: "(Fa & G(b&Xc)) | c"
States: 4
Start: 0&2
Start: 3
acc-name: co-Buchi
Acceptance: 1 Fin(0)
AP: 3 "a" "b" "c"
--BODY--
State: 0 "Fa"
[t] 0 {0}
[0] 1
State: 1 "true"
[t] 1
State: 2 "G(b&Xc)"
[1] 2&3
State: 3 "c"
[2] 1
--END--
)hoa";
  const Result<Automaton> r = ReadHoa(rabin);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.diagnostics().at(0).message.find("only Büchi and generalized Büchi"),
            std::string::npos)
      << r.diagnostics().at(0).message;
  const Result<Automaton> alt = ReadHoa(alternating);
  ASSERT_FALSE(alt.ok());
  EXPECT_NE(alt.diagnostics().at(0).message.find("alternating automata"), std::string::npos)
      << alt.diagnostics().at(0).message;
}

}  // namespace
}  // namespace rtlplan::automata
