#include <gtest/gtest.h>

#include "rtlplan/automata/translate.h"
#include "rtlplan/logic/parser.h"
#include "rtlplan/task/planner.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::task {
namespace {

TEST(Planner, TickDoesNotAllocate) {
  PlannerConfig c;
  c.automaton = automata::Translate(logic::ParseOrThrow(
      "G(hot -> stir) & G(!hot -> F press) & G((stir & !press) | (!stir & press))"));
  c.controllable = {c.automaton.ap_index("stir"), c.automaton.ap_index("press")};
  c.uncontrollable = {c.automaton.ap_index("hot")};
  Planner p(std::move(c));
  p.Tick(1);  // warm-up
  p.Tick(0);
  testing::AllocationGuard guard;
  for (int k = 0; k < 10000; ++k) p.Tick((k / 7) % 2);
  EXPECT_EQ(guard.count(), 0u);
}

}  // namespace
}  // namespace rtlplan::task
