#include "rtlplan/task/planner.h"

#include <gtest/gtest.h>

#include "rtlplan/testing/testing.h"

#include "rtlplan/automata/io.h"
#include "rtlplan/automata/translate.h"
#include "rtlplan/logic/parser.h"

namespace rtlplan::task {
namespace {

// A planner for `formula` with the named behaviours and observations.
PlannerConfig Config(std::string_view formula, const std::vector<std::string>& behaviours,
                     const std::vector<std::string>& observations,
                     std::vector<bool> durative = {}) {
  // The one-behaviour-at-a-time constraint, as the spec layer adds it.
  std::string one_hot = "G(";
  for (std::size_t b = 0; b < behaviours.size(); ++b) {
    if (b > 0) one_hot += " | ";
    one_hot += "(";
    for (std::size_t c = 0; c < behaviours.size(); ++c) {
      if (c > 0) one_hot += " & ";
      one_hot += (b == c ? "" : "!") + behaviours[c];
    }
    one_hot += ")";
  }
  one_hot += ")";
  std::vector<std::string> aps = behaviours;
  aps.insert(aps.end(), observations.begin(), observations.end());
  std::sort(aps.begin(), aps.end());
  PlannerConfig c;
  c.automaton = automata::Translate(
      logic::ParseOrThrow("(" + std::string(formula) + ") & " + one_hot), {}, aps);
  for (const auto& b : behaviours) c.controllable.push_back(c.automaton.ap_index(b));
  for (const auto& o : observations) c.uncontrollable.push_back(c.automaton.ap_index(o));
  c.durative = std::move(durative);
  return c;
}

// The paper's Fig. 3 walk-through (§IV-A): Ψ = G(hot -> stir) & G(!hot -> F press).
TEST(Planner, ReproducesThePapersHotPanWalkThrough) {
  Planner p(Config("G(hot -> stir) & G(!hot -> F press)", {"stir", "press"}, {"hot"}));
  const Valuation hot = 1, cold = 0;
  // From the initial state with hot = 1 the plan is a loop and the behaviour is stir.
  Decision d = p.Tick(hot);
  EXPECT_EQ(d.status, PlanStatus::kOk);
  EXPECT_EQ(d.behaviour, 0) << p.Explain().reason;
  EXPECT_TRUE(d.replanned);
  for (int k = 0; k < 5; ++k) {
    d = p.Tick(hot);
    EXPECT_EQ(d.behaviour, 0);
    EXPECT_FALSE(d.replanned);
  }
  // The pan cools: the planner replans and presses.
  d = p.Tick(cold);
  EXPECT_TRUE(d.replanned);
  EXPECT_EQ(d.behaviour, 1) << p.Explain().reason;
  d = p.Tick(cold);
  EXPECT_EQ(d.status, PlanStatus::kOk);
  // Hot again: back to stirring.
  d = p.Tick(hot);
  EXPECT_EQ(d.behaviour, 0);
  const Explanation x = p.Explain();
  EXPECT_EQ(x.behaviour, "stir");
  EXPECT_FALSE(x.plan.empty());
  EXPECT_NE(x.reason.find("behaviour stir takes edge"), std::string::npos) << x.reason;
}

// Under σu = busy the owed `go` is impossible: a deadlock, reported with the
// fallback; when busy clears, the planner recovers.
TEST(Planner, ReportsDeadlockAndFallsBack) {
  PlannerConfig c = Config("G(busy -> wait) & G F go", {"go", "wait"}, {"busy"});
  c.fallback = 1;
  Planner p(std::move(c));
  EXPECT_EQ(p.Tick(0).behaviour, 0);
  for (int k = 0; k < 3; ++k) {
    const Decision d = p.Tick(1);
    EXPECT_EQ(d.status, PlanStatus::kDeadlock) << p.Explain().reason;
    EXPECT_EQ(d.behaviour, 1);
  }
  EXPECT_NE(p.Explain().reason.find("no accepting lasso"), std::string::npos);
  const Decision d = p.Tick(0);
  EXPECT_EQ(d.status, PlanStatus::kOk);
  EXPECT_EQ(d.behaviour, 0);
}

// Once `trap` is seen no behaviour can satisfy the spec: the run is rejected.
TEST(Planner, ReportsARunThatViolatesTheSpec) {
  PlannerConfig c = Config("G(trap -> X G wait) & G F go", {"go", "wait"}, {"trap"});
  c.fallback = 1;
  Planner p(std::move(c));
  EXPECT_EQ(p.Tick(0).behaviour, 0);
  EXPECT_EQ(p.Tick(1).status, PlanStatus::kDeadlock);
  const Decision d = p.Tick(0);
  EXPECT_EQ(d.status, PlanStatus::kRejected);
  EXPECT_EQ(d.behaviour, 1);
  EXPECT_EQ(p.Tick(0).status, PlanStatus::kRejected);  // until Reset()
  p.Reset();
  EXPECT_EQ(p.Tick(0).status, PlanStatus::kOk);
}

// Durative behaviours are held, without stepping the automaton, until complete.
TEST(Planner, HoldsADurativeBehaviourUntilItCompletes) {
  Planner p(
      Config("G(stain -> reach) & G(!stain -> idle)", {"reach", "idle"}, {"stain"}, {true, false}));
  EXPECT_EQ(p.Tick(0).behaviour, 1);
  Decision d = p.Tick(1);
  EXPECT_EQ(d.behaviour, 0);
  EXPECT_EQ(d.status, PlanStatus::kOk);
  for (int k = 0; k < 10; ++k) {
    d = p.Tick(1, /*behaviour_complete=*/false);
    EXPECT_EQ(d.status, PlanStatus::kHolding);
    EXPECT_EQ(d.behaviour, 0);
  }
  d = p.Tick(1, true);
  EXPECT_EQ(d.status, PlanStatus::kOk);
  // A change of σu ends the hold at once.
  d = p.Tick(1, false);
  EXPECT_EQ(d.status, PlanStatus::kHolding);
  d = p.Tick(0, false);
  EXPECT_EQ(d.status, PlanStatus::kOk);
  EXPECT_EQ(d.behaviour, 1);
}

// On a nondeterministic automaton the first matching edge can lead into a dead
// end; tracking the state set cannot. State 0 has two edges on the same letter:
// one to a rejecting sink (listed first), one to the accepting loop.
TEST(Planner, TracksTheStateSetWhereFirstMatchingEdgeFails) {
  const char* hoa = R"hoa(HOA: v1
States: 3
Start: 0
AP: 2 "go" "obs"
Acceptance: 1 Inf(0)
--BODY--
State: 0
[0] 1
[0] 2
State: 1
[t] 1
State: 2 {0}
[0] 2
--END--
)hoa";
  Result<automata::Automaton> a = automata::ReadHoa(hoa);
  ASSERT_TRUE(a.ok()) << Render(a.diagnostics(), hoa);
  PlannerConfig c;
  c.automaton = a.value();
  c.controllable = {0};
  c.uncontrollable = {1};
  Planner p(std::move(c));
  Decision d = p.Tick(0);
  EXPECT_EQ(d.status, PlanStatus::kOk);
  EXPECT_EQ(d.next_state, 2u);  // the edge that leads to the accepting lasso
  d = p.Tick(0);
  EXPECT_EQ(d.num_states_in_set, 2u);  // {1, 2}: both branches are tracked
  EXPECT_EQ(d.state, 2u);
  EXPECT_EQ(d.status, PlanStatus::kOk);
  EXPECT_EQ(p.DistanceToTarget(0, 1), UINT32_MAX);  // the first branch is a dead end
}

// Regression: Explain() before the first tick, on an automaton without edges.
TEST(Planner, ExplainsBeforeTheFirstTick) {
  PlannerConfig c;
  c.automaton = automata::Translate(logic::ParseOrThrow("G a & F !a"), {}, {"a"});
  ASSERT_EQ(c.automaton.num_edges(), 0u);
  c.controllable = {0};
  Planner p(std::move(c));
  EXPECT_EQ(p.Explain().reason, "no decision yet");
  EXPECT_EQ(p.Tick(0).status, PlanStatus::kDeadlock);
  EXPECT_NE(p.Explain().reason.find("no accepting lasso"), std::string::npos);
}

TEST(Planner, RejectsBadConfigurationsWithAMessage) {
  PlannerConfig c = Config("G a", {"a"}, {});
  c.fallback = 3;
  try {
    Planner p(std::move(c));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "Planner: fallback behaviour 3 is out of range");
  }
  PlannerConfig twice = Config("G a", {"a"}, {});
  twice.uncontrollable = {twice.controllable[0]};
  RTLPLAN_EXPECT_THROW_MESSAGE(Planner{std::move(twice)}, std::invalid_argument, "uncontrollable proposition index 0 is out of range or listed twice");
}

TEST(Planner, ManyObservationsUseTheLazyCache) {
  std::vector<std::string> obs;
  std::string formula = "G F go";
  for (int i = 0; i < 14; ++i) {
    obs.push_back("o" + std::to_string(i));
    formula += " & G(o" + std::to_string(i) + " -> X stop)";
  }
  PlannerConfig c = Config(formula, {"go", "stop"}, obs);
  c.cache_slots = 4;
  Planner p(std::move(c));
  for (Valuation v = 0; v < 64; ++v) {
    const Decision d = p.Tick(v * 997 % (1u << 14));
    EXPECT_NE(d.status, PlanStatus::kRejected);
  }
}

}  // namespace
}  // namespace rtlplan::task
