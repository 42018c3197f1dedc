#include "rtlplan/task/analysis.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "rtlplan/task/replay.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::task {
namespace {

spec::Spec Load(const std::string& yaml) {
  Result<spec::Spec> r = spec::LoadSpec(yaml, "test.yaml");
  EXPECT_TRUE(r.ok()) << Render(r.diagnostics(), yaml);
  return r.value();
}

// Replays σu tick by tick with every behaviour complete at once; the first tick
// that deadlocks (-1: none).
int ReplayToDeadlock(Planner& p, const std::vector<Valuation>& sigmas) {
  p.Reset();
  for (std::size_t i = 0; i < sigmas.size(); ++i) {
    if (p.Tick(sigmas[i], true).status == PlanStatus::kDeadlock) return static_cast<int>(i);
  }
  return -1;
}

std::vector<Valuation> Sigmas(const DeadlockReport& r) {
  std::vector<Valuation> out;
  for (const WitnessStep& w : r.witness) out.push_back(w.sigma_u);
  return out;
}

TEST(Analysis, TheHotPanIsDeadlockFree) {
  Result<spec::Spec> s =
      spec::LoadSpecFile((testing::SourceDir() / "examples/hot_pan/hot_pan.yaml").string());
  ASSERT_TRUE(s.ok());
  Planner p(PlannerConfigFromSpec(s.value()));
  const DeadlockReport r = AnalyzeDeadlocks(p);
  EXPECT_TRUE(r.deadlock_free());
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
  EXPECT_EQ(r.verdict, DeadlockReport::Verdict::kDeadlock);
  ASSERT_EQ(r.witness.size(), 1u);  // busy from the start
  EXPECT_EQ(r.witness.back().sigma_u, 1u);
  // The witness replays to the deadlock; at run time the planner falls back to wait.
  EXPECT_EQ(ReplayToDeadlock(p, Sigmas(r)), 0);
  EXPECT_EQ(p.last_decision().behaviour, s.BehaviourIndex("wait"));
}

// The analysis followed one committed state on nondeterministic automata
// and reported deadlocks the planner's state set avoids ("FAILS", while replaying the
// witness never deadlocked). Now its verdict is the planner's: the witness, if any,
// replays to a deadlock, and "holds" survives every short schedule.
TEST(Analysis, FollowsTheStateSetOnNondeterministicAutomata) {
  const spec::Spec s = Load(
      "uncontrollable: {calm: '', noisy: ''}\n"
      "controllable: {a: {motion: a}, b: {motion: b}}\n"
      "formula: G(calm & !noisy -> a) & G(noisy -> b) & (F G a | F G b)\n");
  Planner p(PlannerConfigFromSpec(s));
  EXPECT_FALSE(p.config().automaton.IsDeterministic());
  const DeadlockReport r = AnalyzeDeadlocks(p);
  ASSERT_NE(r.verdict, DeadlockReport::Verdict::kTooLarge);
  if (r.verdict == DeadlockReport::Verdict::kDeadlock) {
    EXPECT_EQ(ReplayToDeadlock(p, Sigmas(r)), static_cast<int>(r.witness.size()) - 1);
  }
  // Every schedule of 6 ticks over the 4 valuations.
  bool deadlocks = false;
  std::vector<Valuation> sigmas(6);
  for (int code = 0; code < (1 << 12) && !deadlocks; ++code) {
    for (int i = 0; i < 6; ++i) sigmas[i] = (code >> (2 * i)) & 3;
    deadlocks = ReplayToDeadlock(p, sigmas) >= 0;
  }
  EXPECT_EQ(deadlocks, r.verdict == DeadlockReport::Verdict::kDeadlock);
}

TEST(Analysis, SaysWhenTheSpecIsUnsatisfiable) {
  const spec::Spec s = Load(
      "uncontrollable: {o: ''}\n"
      "controllable: {a: {motion: a}, b: {motion: b}}\n"
      "formula: G a & F b & G(o -> a)\n");
  Planner p(PlannerConfigFromSpec(s));
  EXPECT_EQ(AnalyzeDeadlocks(p).verdict, DeadlockReport::Verdict::kUnsatisfiable);
}

// The authors' whiteboard spec fails on valuations that cannot occur
// (left and right at once); an invariant says so.
TEST(Analysis, AnInvariantRemovesImpossibleValuations) {
  const std::string base =
      "uncontrollable: {left: '', right: ''}\n"
      "controllable: {wl: {motion: l}, wr: {motion: r}, idle: {motion: i}}\n"
      "formula: G(left -> wl) & G(right -> wr)\n";
  {
    Planner p(PlannerConfigFromSpec(Load(base)));
    const DeadlockReport r = AnalyzeDeadlocks(p);
    EXPECT_EQ(r.verdict, DeadlockReport::Verdict::kDeadlock);
    EXPECT_EQ(r.witness.back().sigma_u, 3u);
  }
  const spec::Spec s = Load(base + "assume: G !(left & right)\n");
  ASSERT_EQ(s.assumptions.size(), 1u);
  EXPECT_EQ(s.assumptions[0].kind, spec::AssumptionKind::kInvariant);
  Planner p(PlannerConfigFromSpec(s));
  const Assumptions assume(s);
  EXPECT_FALSE(assume.Possible(3));
  EXPECT_TRUE(assume.Possible(1));
  const DeadlockReport r = AnalyzeDeadlocks(p, assume);
  EXPECT_EQ(r.verdict, DeadlockReport::Verdict::kHolds);
  int impossible = 0;
  for (const auto& pv : r.per_valuation) impossible += !pv.possible;
  EXPECT_EQ(impossible, 1);
}

// A transition constraint: a request stays until served. Without it the
// environment may withdraw the request just as the robot commits to serving it.
TEST(Analysis, ATransitionConstraintRestrictsTheNextObservations) {
  const std::string base =
      "uncontrollable: {req: a request is pending}\n"
      "controllable: {serve: {motion: s}, rest: {motion: r}}\n"
      "formula: G(req -> F serve) & G(serve -> X (req | rest)) & G(!req -> rest | serve)\n";
  const spec::Spec s = Load(base + "assume: G(req & !serve -> X req)\n");
  ASSERT_EQ(s.assumptions.size(), 1u);
  EXPECT_EQ(s.assumptions[0].kind, spec::AssumptionKind::kTransition);
  const Assumptions assume(s);
  const int serve = s.BehaviourIndex("serve"), rest = s.BehaviourIndex("rest");
  EXPECT_FALSE(assume.Allows(1, 1, rest, 0));  // the request vanished unserved
  EXPECT_TRUE(assume.Allows(1, 1, serve, 0));  // served: it may go
  EXPECT_TRUE(assume.Allows(1, 0, rest, 1));
  Planner p(PlannerConfigFromSpec(s));
  const DeadlockReport r = AnalyzeDeadlocks(p, assume);
  EXPECT_NE(r.verdict, DeadlockReport::Verdict::kTooLarge);
  // Whatever the verdict, a witness obeys the assumption step by step.
  for (std::size_t i = 0; i + 1 < r.witness.size(); ++i) {
    EXPECT_TRUE(
        assume.Allows(i, r.witness[i].sigma_u, r.witness[i].behaviour, r.witness[i + 1].sigma_u));
  }
}

TEST(Analysis, RefusesAssumptionsOutsideTheSafetyFragment) {
  const std::string base =
      "uncontrollable: {o: ''}\n"
      "controllable: {a: {motion: a}, b: {motion: b}}\n"
      "formula: G(o -> a)\n";
  struct Case {
    const char* assume;
    const char* says;
  };
  for (const Case& c : std::vector<Case>{{"G F o", "'F' is not supported"},
                                         {"G(o -> X X o)", "X inside X"},
                                         {"G(o -> X a)", "reads the robot's next behaviour"},
                                         {"G(a -> b)", "reads no observation"},
                                         {"G(o -> a)", "constrain the robot's behaviour"}}) {
    const std::string yaml = base + "assume: " + c.assume + "\n";
    const Result<spec::Spec> r = spec::LoadSpec(yaml, "t.yaml");
    ASSERT_FALSE(r.ok()) << c.assume;
    ASSERT_FALSE(r.diagnostics().empty());
    const Diagnostic& d = r.diagnostics().back();
    EXPECT_NE(d.message.find(c.says), std::string::npos) << c.assume << ": " << d.message;
    EXPECT_EQ(d.location.line, 4) << c.assume;
  }
}

// 13 observations were "skipped" with exit 0; now up to 16 that matter are
// analysed, observations that never occur on an edge cost nothing, and beyond the
// limit the report says so.
TEST(Analysis, ManyObservationsAreAnalysedOrRefusedWithAReason) {
  auto spec_with = [](int n) {
    std::string obs, formula = "G F go";
    for (int i = 0; i < n; ++i) {
      obs += (i ? ", " : "") + std::string("o") + std::to_string(i) + ": ''";
      formula += " & G(o" + std::to_string(i) + " -> X stop)";
    }
    return "uncontrollable: {" + obs + ", unused: ''}\n" +
           "controllable: {go: {motion: g}, stop: {motion: s}}\nformula: " + formula + "\n";
  };
  {
    Result<spec::Spec> s = spec::LoadSpec(spec_with(13), "t.yaml");
    ASSERT_TRUE(s.has_value()) << Render(s.diagnostics(), "");
    Planner p(PlannerConfigFromSpec(s.value()));
    EXPECT_TRUE(p.has_classes());
    EXPECT_EQ(p.relevant_observations(), (Valuation{1} << 13) - 1);  // not 'unused'
    const DeadlockReport r = AnalyzeDeadlocks(p);
    EXPECT_NE(r.verdict, DeadlockReport::Verdict::kTooLarge) << r.message;
    EXPECT_EQ(r.per_valuation.size(), std::size_t{1} << 13);
  }
  {
    Result<spec::Spec> s = spec::LoadSpec(spec_with(17), "t.yaml");
    ASSERT_TRUE(s.has_value());
    Planner p(PlannerConfigFromSpec(s.value()));
    const DeadlockReport r = AnalyzeDeadlocks(p);
    EXPECT_EQ(r.verdict, DeadlockReport::Verdict::kTooLarge);
    EXPECT_NE(r.message.find("17 observations matter"), std::string::npos) << r.message;
  }
}

// X over reach behaviours. The planner counts a held reach as one letter;
// the run's word must too, so the replay finds no violation where the spec is met.
TEST(Replay, AHeldReachIsOneLetter) {
  const spec::Spec s = Load(
      "uncontrollable: {}\n"
      "controllable:\n"
      "  p1: {reach: [0.4, 0.1, 0.1], deadline: 2}\n"
      "  p2: {reach: [0.4, -0.1, 0.1], deadline: 2}\n"
      "formula: G(p1 -> X p2) & G(p2 -> X p1)\n");
  Planner p(PlannerConfigFromSpec(s));
  spec::Timeline tl;
  tl.rate = 200;
  tl.duration = 5;
  tl.reach_time = {0.5, 0.75};
  std::vector<int> order;
  const ReplayResult r = Replay(
      p, tl, Assumptions(s), [&](const ReplayEvent& e) { order.push_back(e.decision.behaviour); });
  EXPECT_FALSE(r.word.violated);
  EXPECT_TRUE(r.word.continuation);
  EXPECT_TRUE(r.all_hold());
  // 5 s of alternating reaches of 0.5 s and 0.75 s: 8 letters, not one per tick.
  EXPECT_EQ(r.word.letters, 8u);
  order.erase(std::unique(order.begin(), order.end()), order.end());
  ASSERT_GE(order.size(), 8u);
  for (std::size_t i = 1; i < order.size(); ++i) EXPECT_NE(order[i - 1], order[i]);
}

// A reach chosen again right after it completed is a new instance: it
// takes its reach time again (it used to finish in one tick).
TEST(Replay, AReachChosenAgainTakesItsTimeAgain) {
  const spec::Spec s = Load(
      "uncontrollable: {}\n"
      "controllable: {press: {reach: [0.4, 0, 0.1], deadline: 1}, idle: {motion: i}}\n"
      "formula: G press\n");
  Planner p(PlannerConfigFromSpec(s));
  spec::Timeline tl;
  tl.rate = 100;
  tl.duration = 2;
  tl.reach_time = {0.5, 1.0};
  long new_instances = 0;
  p.Reset();
  const ReplayResult r = Replay(p, tl, Assumptions(s), {});
  EXPECT_TRUE(r.all_hold());
  // 2 s of 0.5 s presses: letters at 0.5, 1.0, 1.5 and 2.0 s.
  EXPECT_EQ(r.word.letters, 4u);
  (void)new_instances;
}

// A reach that the planner keeps across a change of observations is the
// same instance (same start), not a new one.
TEST(Planner, AReachKeptAcrossAChangeOfObservationsIsTheSameInstance) {
  const spec::Spec s = Load(
      "uncontrollable: {left: ''}\n"
      "controllable: {go: {reach: [0.4, 0, 0.1], deadline: 3}, wipe: {motion: w}}\n"
      "formula: G F go & G(left -> F go)\n");
  Planner p(PlannerConfigFromSpec(s));
  Decision d = p.Tick(0);
  ASSERT_EQ(d.behaviour, s.BehaviourIndex("go"));
  EXPECT_TRUE(d.new_instance);
  d = p.Tick(0, false);
  EXPECT_EQ(d.status, PlanStatus::kHolding);
  d = p.Tick(1, false);  // left flips: the period ends, the same reach goes on
  EXPECT_TRUE(d.stepped);
  EXPECT_EQ(d.behaviour, s.BehaviourIndex("go"));
  EXPECT_FALSE(d.new_instance);
  d = p.Tick(1, false);
  EXPECT_EQ(d.status, PlanStatus::kHolding);
  d = p.Tick(1, true);  // complete: a new instance, whatever comes next
  EXPECT_TRUE(d.stepped);
  EXPECT_TRUE(d.new_instance);
}

TEST(WordJudge, JudgesTheWordAndThePlannedContinuation) {
  const spec::Spec s = Load(
      "uncontrollable: {hot: ''}\n"
      "controllable: {stir: {motion: stir}, press: {motion: press}}\n"
      "formula: G(hot -> stir) & G(!hot -> F press)\n");
  Planner p(PlannerConfigFromSpec(s));
  const int stir = s.BehaviourIndex("stir"), press = s.BehaviourIndex("press");
  WordJudge m(p);
  m.Letter(1, stir);
  m.Letter(0, press);
  m.Letter(1, stir);
  EXPECT_FALSE(m.violated());
  EXPECT_TRUE(m.Accepts({}, {{0, press}, {1, stir}}));  // (cold, press)(hot, stir) forever
  EXPECT_FALSE(m.Accepts({}, {{0, stir}}));             // cold forever but stirring
  m.Letter(1, press);                                   // hot, yet not stirring
  EXPECT_TRUE(m.violated());
  EXPECT_TRUE(m.states().empty());
  // The planner's own run, judged with its plan from where it stopped.
  p.Reset();
  std::vector<std::pair<Valuation, int>> letters;
  for (const Valuation v : {1, 1, 0, 0, 1, 0}) {
    const Decision d = p.Tick(v);
    if (d.stepped) letters.emplace_back(d.letter_sigma_u, d.letter_behaviour);
  }
  const WordVerdict w = JudgeWord(p, letters, p.state());
  EXPECT_TRUE(w.satisfied());
  EXPECT_EQ(w.letters, 5u);
}

// Explain's plan follows the planner's own choices (it used to take the
// first edge of equal cost, contradicting the decision), and the reason names the
// cube that matched, not the whole label.
TEST(Planner, ExplainsWithThePlanItFollows) {
  const spec::Spec s = Load(
      "uncontrollable: {calm: '', noisy: ''}\n"
      "controllable: {a: {motion: a}, b: {motion: b}}\n"
      "formula: G(calm & !noisy -> a) & G(noisy -> b) & (F G a | F G b)\n");
  Planner p(PlannerConfigFromSpec(s));
  for (const Valuation v : {0, 1, 1, 2, 3, 0, 1}) {
    const Decision d = p.Tick(v);
    if (d.status != PlanStatus::kOk) continue;
    const Explanation x = p.Explain();
    ASSERT_GE(x.plan.size(), 2u);
    EXPECT_EQ(x.plan[0], d.state);
    EXPECT_EQ(x.plan[1], d.next_state) << x.reason;
    EXPECT_EQ(x.edge_label.find('|'), std::string::npos) << x.edge_label;
    const PlanWalk w = p.Walk(v, d.state, d.behaviour);
    ASSERT_FALSE(w.steps.empty());
    EXPECT_EQ(w.steps[0].behaviour, d.behaviour);
    EXPECT_EQ(w.steps[0].edge, d.edge);
  }
}

}  // namespace
}  // namespace rtlplan::task
