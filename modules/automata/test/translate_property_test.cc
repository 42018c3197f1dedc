// The translator against the exact evaluator on random lasso words.
#include <gtest/gtest.h>

#include "rtlplan/automata/translate.h"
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

}  // namespace
}  // namespace rtlplan::automata
