// The translator against the exact evaluator on random lasso words.
#include <gtest/gtest.h>

#include <optional>

#include "rtlplan/automata/translate.h"
#include "rtlplan/logic/parser.h"
#include "rtlplan/logic/printer.h"
#include "rtlplan/logic/random.h"
#include "rtlplan/logic/simplify.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::automata {
namespace {

void CheckAgainstEvaluator(bool state_based, bool simulation, int default_count) {
  const testing::PropertyRun run(default_count);
  for (int i = 0; i < run.count(); ++i) {
    auto rng = run.rng(i);
    logic::RandomFormulaOptions o;
    o.aps = logic::NumberedAps(1 + static_cast<int>(rng() % 4));
    o.tree_size = 2 + static_cast<int>(rng() % 20);
    const logic::Formula f = logic::RandomFormula(o, rng);
    TranslateOptions to;
    to.state_based = state_based;
    to.simulation = simulation;
    const Automaton a = Translate(f, to, o.aps);
    for (int k = 0; k < 8; ++k) {
      const logic::LassoWord w = logic::RandomWord(o.aps, 3, 4, rng);
      ASSERT_EQ(Accepts(a, w), logic::Evaluate(f, w))
          << run.Reproduce(i) << "\nformula: " << logic::ToString(f)
          << "\nword:    " << logic::ToString(w) << "\nstates:  " << a.num_states();
    }
  }
}

TEST(TranslateProperty, StateBasedAutomatonAgreesWithTheEvaluator) {
  CheckAgainstEvaluator(true, true, 1500);
}
TEST(TranslateProperty, GeneralizedAutomatonAgreesWithTheEvaluator) {
  CheckAgainstEvaluator(false, true, 1000);
}
TEST(TranslateProperty, UnreducedTableauAgreesWithTheEvaluator) {
  CheckAgainstEvaluator(false, false, 500);
}

// The formulas of benchmarks/ltl/rand500.ltl (500 random formulas over 5 propositions,
// tree sizes 5 to 40), each automaton built once, then checked on random lasso words:
// case i draws 8 words for formula i mod 500 (RTLPLAN_PROPERTY_N = 50000 gives each
// formula 800 words).
TEST(TranslateProperty, Rand500AgreesWithTheEvaluator) {
  const std::string text = testing::ReadFile(testing::SourceDir() / "benchmarks/ltl/rand500.ltl");
  const logic::ParseLinesResult parsed = logic::ParseLines(text, "rand500.ltl");
  ASSERT_TRUE(parsed.ok());
  ASSERT_EQ(parsed.formulas.size(), 500u);
  const std::vector<std::string> aps = logic::AtomicPropositions(parsed.formulas);
  std::vector<std::optional<Automaton>> automata(parsed.formulas.size());
  const testing::PropertyRun run(1000);
  for (int i = 0; i < run.count(); ++i) {
    const std::size_t k = static_cast<std::size_t>(i) % parsed.formulas.size();
    const logic::Formula& f = parsed.formulas[k];
    if (!automata[k]) automata[k] = Translate(f, {}, aps);
    auto rng = run.rng(i);
    for (int j = 0; j < 8; ++j) {
      const logic::LassoWord w = logic::RandomWord(aps, 3, 4, rng);
      ASSERT_EQ(Accepts(*automata[k], w), logic::Evaluate(f, w))
          << run.Reproduce(i) << "\nrand500.ltl line " << parsed.lines[k] << ": "
          << logic::ToString(f) << "\nword:    " << logic::ToString(w);
    }
  }
}

}  // namespace
}  // namespace rtlplan::automata
