#include "rtlplan/task/analysis.h"

#include <gtest/gtest.h>

#include "rtlplan/testing/testing.h"

namespace rtlplan::task {
namespace {

spec::Spec Load(const std::string& yaml) {
  Result<spec::Spec> r = spec::LoadSpec(yaml, "test.yaml");
  EXPECT_TRUE(r.ok()) << Render(r.diagnostics(), yaml);
  return r.value();
}

TEST(Analysis, TheHotPanIsDeadlockFree) {
  Result<spec::Spec> s =
      spec::LoadSpecFile((testing::SourceDir() / "examples/hot_pan/hot_pan.yaml").string());
  ASSERT_TRUE(s.ok());
  Planner p(PlannerConfigFromSpec(s.value()));
  const DeadlockReport r = AnalyzeDeadlocks(p);
  EXPECT_TRUE(r.deadlock_free);
  EXPECT_TRUE(r.witness.empty());
  EXPECT_EQ(r.per_valuation.size(), 2u);
  // Some automaton states are dead under σu = hot (press owed, yet stirring forever),
  // but the planner never leads into them: it presses as soon as the pan cools.
  for (const auto& pv : r.per_valuation) EXPECT_FALSE(pv.live.empty());
  EXPECT_GT(r.configurations, 0u);
}

TEST(Analysis, FindsADeadlockWithAShortestWitness) {
  const spec::Spec s = Load(
      "uncontrollable: {busy: the line is busy}\n"
      "controllable: {go: {motion: go}, wait: {motion: wait}}\n"
      "formula: G(busy -> wait) & G F go\n"
      "fallback: wait\n");
  Planner p(PlannerConfigFromSpec(s));
  const DeadlockReport r = AnalyzeDeadlocks(p);
  EXPECT_FALSE(r.deadlock_free);
  ASSERT_FALSE(r.witness.empty());
  // The shortest witness: busy from the start.
  EXPECT_EQ(r.witness.size(), 1u);
  EXPECT_EQ(r.witness.back().sigma_u, 1u);
  EXPECT_EQ(p.Choose(r.witness.back().sigma_u, r.witness.back().state).behaviour, -1);
  // At run time the planner reports the deadlock and falls back to wait.
  const Decision d = p.Tick(1);
  EXPECT_EQ(d.status, PlanStatus::kDeadlock);
  EXPECT_EQ(d.behaviour, s.BehaviourIndex("wait"));
}

TEST(TraceMonitor, JudgesLassosOfARun) {
  const spec::Spec s = Load(
      "uncontrollable: {hot: ''}\n"
      "controllable: {stir: {motion: stir}, press: {motion: press}}\n"
      "formula: G(hot -> stir) & G(!hot -> F press)\n");
  const PlannerConfig c = PlannerConfigFromSpec(s);
  TraceMonitor m(c);
  const int stir = s.BehaviourIndex("stir"), press = s.BehaviourIndex("press");
  m.Step(1, stir);
  m.Step(0, press);
  m.Step(1, stir);
  EXPECT_FALSE(m.violated());
  EXPECT_TRUE(m.LassoAccepted(1));  // (cold, press)(hot, stir) forever
  m.Step(0, stir);
  EXPECT_FALSE(m.LassoAccepted(3));  // cold forever but stirring: press is owed
  m.Step(1, press);                  // hot, yet not stirring
  EXPECT_TRUE(m.violated());
  EXPECT_TRUE(m.states().empty());
}

}  // namespace
}  // namespace rtlplan::task
