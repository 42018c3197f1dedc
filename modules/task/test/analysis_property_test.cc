// The deadlock analysis against exhaustive replays on random specs, both
// ways: a witness replays to a deadlock at its last tick and not before (through the
// planner's Tick and through the `plan` replay), and when the analysis says "holds"
// no schedule of observations — of every short length, and random long ones with
// reaches that hold or complete at random ticks — leads the planner into one.
#include <gtest/gtest.h>

#include "rtlplan/logic/printer.h"
#include "rtlplan/logic/random.h"
#include "rtlplan/task/analysis.h"
#include "rtlplan/task/replay.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::task {
namespace {

// A random spec over observations o0, o1 and behaviours b0..b2 (b2 a reach), with
// conjuncts of the paper's grammar and a random LTL conjunct, sometimes with an
// invariant assumption.
std::string RandomSpecYaml(std::mt19937_64& rng, bool& with_assumption) {
  const char* obs[] = {"o0", "!o0", "o1", "!o1", "o0 & o1", "o0 | o1", "o0 & !o1"};
  const char* beh[] = {"b0",      "b1",     "b2",     "F b0",    "F b1",  "X b2",
                       "b0 U b1", "G F b2", "F G b0", "b1 W b0", "X X b1"};
  std::string formula;
  const int n = 1 + static_cast<int>(rng() % 3);
  for (int i = 0; i < n; ++i) {
    if (i) formula += " & ";
    formula += std::string("G(") + obs[rng() % 7] + " -> " + beh[rng() % 11] + ")";
  }
  logic::RandomFormulaOptions o;
  o.aps = {"b0", "b1", "b2", "o0", "o1"};
  o.tree_size = 4 + static_cast<int>(rng() % 5);
  if (rng() % 2) formula += " & (" + logic::ToString(logic::RandomFormula(o, rng)) + ")";
  with_assumption = rng() % 3 == 0;
  return "uncontrollable: {o0: '', o1: ''}\n"
         "controllable:\n"
         "  b0: {motion: m0}\n"
         "  b1: {motion: m1}\n"
         "  b2: {reach: [0.4, 0, 0.1], deadline: 1}\n"
         "formula: " +
         formula + "\n" + (with_assumption ? "assume: G !(o0 & o1)\n" : "");
}

// Ticks σu sequence `sigmas` from the start (reaches complete when `complete` says);
// the first tick that deadlocks, -1 if none.
int FirstDeadlock(Planner& p, const std::vector<Valuation>& sigmas,
                  const std::vector<char>* complete = nullptr) {
  p.Reset();
  for (std::size_t i = 0; i < sigmas.size(); ++i) {
    const bool done = complete == nullptr || (*complete)[i];
    if (p.Tick(sigmas[i], done).status == PlanStatus::kDeadlock) return static_cast<int>(i);
  }
  return -1;
}

TEST(AnalysisProperty, VerdictsAgreeWithExhaustiveReplays) {
  const testing::PropertyRun run(150);
  int deadlocks = 0, holds = 0;
  for (int i = 0; i < run.count(); ++i) {
    std::mt19937_64 rng = run.rng(i);
    bool with_assumption = false;
    const std::string yaml = RandomSpecYaml(rng, with_assumption);
    const Result<spec::Spec> loaded = spec::LoadSpec(yaml, "random.yaml");
    if (!loaded.ok()) continue;  // e.g. an unused behaviour is only a warning; errors skip
    const spec::Spec& s = loaded.value();
    Planner p(PlannerConfigFromSpec(s));
    const Assumptions assume(s);
    const DeadlockReport r = AnalyzeDeadlocks(p, assume);
    const std::string why = run.Reproduce(i) + "\n" + yaml;
    ASSERT_NE(r.verdict, DeadlockReport::Verdict::kTooLarge) << why;
    if (r.verdict == DeadlockReport::Verdict::kUnsatisfiable) continue;
    auto allowed = [&](const std::vector<Valuation>& sigmas) {
      for (const Valuation v : sigmas) {
        if (!assume.Possible(v)) return false;
      }
      return true;
    };
    if (r.verdict == DeadlockReport::Verdict::kDeadlock) {
      ++deadlocks;
      std::vector<Valuation> sigmas;
      for (const WitnessStep& w : r.witness) sigmas.push_back(w.sigma_u);
      ASSERT_TRUE(allowed(sigmas)) << why;
      ASSERT_EQ(FirstDeadlock(p, sigmas), static_cast<int>(sigmas.size()) - 1) << why;
      // The same witness through the `plan` replay: reaches complete at once.
      spec::Timeline tl;
      tl.rate = 100;
      tl.duration = static_cast<double>(sigmas.size() - 1) / tl.rate;
      tl.reach_time.assign(s.behaviours.size(), 0.0);
      for (std::size_t k = 0; k < sigmas.size(); ++k) {
        spec::Timeline::Event e;
        e.t = static_cast<double>(k) / tl.rate;
        for (int o = 0; o < 2; ++o) e.set.emplace_back(o, ((sigmas[k] >> o) & 1) != 0);
        tl.events.push_back(e);
      }
      const ReplayResult rr = Replay(p, tl, assume);
      ASSERT_EQ(rr.deadlock_ticks, 1) << why;
      continue;
    }
    ++holds;
    // Every schedule of 5 ticks over the 4 valuations (the assumption's allowed ones).
    std::vector<Valuation> sigmas(5);
    for (int code = 0; code < (1 << 10); ++code) {
      for (int k = 0; k < 5; ++k) sigmas[k] = (code >> (2 * k)) & 3;
      if (!allowed(sigmas)) continue;
      ASSERT_EQ(FirstDeadlock(p, sigmas), -1) << why;
    }
    // Long random schedules, with reaches held or completed at random ticks.
    for (int k = 0; k < 20; ++k) {
      std::vector<Valuation> long_sigmas(60);
      std::vector<char> complete(60);
      for (std::size_t t = 0; t < long_sigmas.size(); ++t) {
        do {
          long_sigmas[t] = t > 0 && rng() % 3 ? long_sigmas[t - 1] : rng() % 4;
        } while (!assume.Possible(long_sigmas[t]));
        complete[t] = rng() % 3 == 0;
      }
      ASSERT_EQ(FirstDeadlock(p, long_sigmas, &complete), -1) << why;
    }
  }
  // The random specs exercise both verdicts.
  EXPECT_GT(deadlocks, run.count() / 10);
  EXPECT_GT(holds, run.count() / 10);
}

}  // namespace
}  // namespace rtlplan::task
