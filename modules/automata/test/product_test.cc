#include "rtlplan/automata/product.h"

#include <gtest/gtest.h>

#include "rtlplan/automata/translate.h"
#include "rtlplan/logic/parser.h"
#include "rtlplan/logic/printer.h"
#include "rtlplan/logic/random.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::automata {
namespace {

Automaton T(std::string_view f) { return Translate(logic::ParseOrThrow(f)); }

TEST(Product, IntersectsLanguagesAndMatchesPropositionsByName) {
  const Automaton p = Product(T("G F a"), T("F G !b"));
  EXPECT_EQ(p.aps(), (std::vector<std::string>{"a", "b"}));
  EXPECT_FALSE(p.state_based());
  EXPECT_EQ(p.num_acc_sets(), 2);
  EXPECT_TRUE(Accepts(p, logic::ParseWord("cycle{a; {}}").value()));
  EXPECT_FALSE(Accepts(p, logic::ParseWord("cycle{a & b; {}}").value()));
  EXPECT_TRUE(IsEmpty(Product(T("G a"), T("F !a"))));
}

TEST(Emptiness, WitnessIsAnAcceptedLasso) {
  const Automaton a = T("!a U (b & X G c)");
  const std::optional<AcceptingRun> run = FindAcceptingRun(a);
  ASSERT_TRUE(run.has_value());
  ASSERT_FALSE(run->cycle_letters.empty());
  const logic::LassoWord w = run->Word(a.aps());
  EXPECT_TRUE(Accepts(a, w)) << logic::ToString(w);
  EXPECT_TRUE(logic::Evaluate(logic::ParseOrThrow("!a U (b & X G c)"), w)) << logic::ToString(w);
  EXPECT_FALSE(FindAcceptingRun(T("false")).has_value());
}

// The witness of a random satisfiable formula satisfies it (generalized acceptance too).
TEST(EmptinessProperty, WitnessesSatisfyTheFormula) {
  const testing::PropertyRun run(400);
  for (int i = 0; i < run.count(); ++i) {
    auto rng = run.rng(i);
    logic::RandomFormulaOptions o;
    o.aps = logic::NumberedAps(3);
    o.tree_size = 4 + static_cast<int>(rng() % 14);
    const logic::Formula f = logic::RandomFormula(o, rng);
    for (bool state_based : {true, false}) {
      TranslateOptions to;
      to.state_based = state_based;
      const Automaton a = Translate(f, to, o.aps);
      const std::optional<AcceptingRun> w = FindAcceptingRun(a);
      if (!w) continue;
      ASSERT_TRUE(logic::Evaluate(f, w->Word(a.aps()))) << run.Reproduce(i) << "\n"
                                                        << logic::ToString(f) << "\n"
                                                        << logic::ToString(w->Word(a.aps()));
    }
  }
}

}  // namespace
}  // namespace rtlplan::automata
