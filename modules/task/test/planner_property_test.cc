// The planner's tables against an independent brute force on random specs, and
// its decisions along random observation sequences.
#include <gtest/gtest.h>

#include "rtlplan/automata/translate.h"
#include "rtlplan/logic/parser.h"
#include "rtlplan/logic/printer.h"
#include "rtlplan/logic/random.h"
#include "rtlplan/task/analysis.h"
#include "rtlplan/task/planner.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::task {
namespace {

constexpr std::uint32_t kInf = UINT32_MAX;

// Brute force: enabled edges; reachability by transitive closure; distances by
// Bellman–Ford relaxation.
std::vector<std::uint32_t> BruteDistances(const Planner& p, Valuation v,
                                          std::vector<char>* targets = nullptr) {
  const automata::Automaton& a = p.config().automaton;
  const std::uint32_t n = a.num_states();
  auto enabled = [&](std::uint32_t q, const automata::Edge& e) {
    automata::Letter base = 0;
    for (std::size_t i = 0; i < p.config().uncontrollable.size(); ++i) {
      if ((v >> i) & 1) base |= automata::Letter{1} << p.config().uncontrollable[i];
    }
    for (const int c : p.config().controllable) {
      if (automata::Matches(e.label, base | (automata::Letter{1} << c))) return true;
    }
    (void)q;
    return false;
  };
  std::vector<std::vector<char>> reach(n, std::vector<char>(n, 0));  // path of >= 1 step
  for (std::uint32_t q = 0; q < n; ++q) {
    for (const auto& e : a.out(q)) {
      if (enabled(q, e)) reach[q][e.dst] = 1;
    }
  }
  for (std::uint32_t k = 0; k < n; ++k) {
    for (std::uint32_t i = 0; i < n; ++i) {
      for (std::uint32_t j = 0; j < n; ++j) {
        if (reach[i][k] && reach[k][j]) reach[i][j] = 1;
      }
    }
  }
  std::vector<char> target(n);
  for (std::uint32_t q = 0; q < n; ++q) target[q] = a.is_accepting(q) && reach[q][q];
  if (targets) *targets = target;
  std::vector<std::uint32_t> dist(n, kInf);
  for (std::uint32_t round = 0; round <= n; ++round) {
    for (std::uint32_t q = 0; q < n; ++q) {
      for (const auto& e : a.out(q)) {
        if (!enabled(q, e)) continue;
        const std::uint32_t via =
            target[e.dst] ? 1 : (dist[e.dst] == kInf ? kInf : dist[e.dst] + 1);
        dist[q] = std::min(dist[q], via);
      }
    }
  }
  return dist;
}

TEST(PlannerProperty, TablesMatchBruteForceAndDecisionsFollowShortestLassos) {
  const testing::PropertyRun run(300);
  for (int i = 0; i < run.count(); ++i) {
    auto rng = run.rng(i);
    const int nb = 2 + static_cast<int>(rng() % 2), no = 1 + static_cast<int>(rng() % 2);
    std::vector<std::string> beh, obs, all;
    for (int b = 0; b < nb; ++b) beh.push_back("b" + std::to_string(b));
    for (int o = 0; o < no; ++o) obs.push_back("o" + std::to_string(o));
    all = beh;
    all.insert(all.end(), obs.begin(), obs.end());
    logic::RandomFormulaOptions ro;
    ro.aps = all;
    ro.tree_size = 4 + static_cast<int>(rng() % 12);
    // One behaviour at a time.
    std::vector<logic::Formula> onehot;
    for (int b = 0; b < nb; ++b) {
      std::vector<logic::Formula> lits;
      for (int c = 0; c < nb; ++c) {
        const logic::Formula ap = logic::Formula::Ap(beh[c]);
        lits.push_back(b == c ? ap : logic::Formula::Not(ap));
      }
      onehot.push_back(logic::Formula::And(lits));
    }
    const logic::Formula f = logic::Formula::And(logic::RandomFormula(ro, rng),
                                                 logic::Formula::G(logic::Formula::Or(onehot)));
    PlannerConfig c;
    c.automaton = automata::Translate(f, {}, all);
    for (const auto& b : beh) c.controllable.push_back(c.automaton.ap_index(b));
    for (const auto& o : obs) c.uncontrollable.push_back(c.automaton.ap_index(o));
    Planner p(std::move(c));
    for (Valuation v = 0; v < (Valuation{1} << no); ++v) {
      const std::vector<std::uint32_t> brute = BruteDistances(p, v);
      for (std::uint32_t q = 0; q < p.num_states(); ++q) {
        ASSERT_EQ(p.DistanceToTarget(v, q), brute[q])
            << run.Reproduce(i) << "\n"
            << logic::ToString(f) << "\nstate " << q << " sigma_u " << v;
      }
    }
    // Random observations: every decision is defined, and an Ok decision's edge allows
    // its behaviour and shortens the distance to a target.
    for (int k = 0; k < 30; ++k) {
      const Valuation v = rng() % (Valuation{1} << no);
      const Decision d = p.Tick(v);
      ASSERT_NE(d.status, PlanStatus::kRejected) << run.Reproduce(i) << "\n" << logic::ToString(f);
      if (d.status != PlanStatus::kOk) continue;
      ASSERT_TRUE((p.EdgeOptions(v, d.state, d.edge) >> d.behaviour) & 1) << run.Reproduce(i);
      const std::uint32_t after = p.DistanceToTarget(v, d.next_state);
      std::vector<char> target;
      BruteDistances(p, v, &target);
      ASSERT_TRUE(d.distance == 1 ? target[d.next_state] != 0 : after + 1 == d.distance)
          << run.Reproduce(i) << "\n"
          << logic::ToString(f) << "\nstate " << d.state << " -> " << d.next_state << " distance "
          << d.distance << " then " << after;
    }
  }
}

}  // namespace
}  // namespace rtlplan::task

namespace rtlplan::task {
namespace {

// Every (state, σu) pair of the example automata: a defined choice, and where there is
// a behaviour it starts a shortest accepting lasso (checked against the brute force).
void CheckEveryPair(const Planner& p, const std::string& what) {
  const Valuation values = Valuation{1} << p.config().uncontrollable.size();
  for (Valuation v = 0; v < values; ++v) {
    std::vector<char> target;
    const std::vector<std::uint32_t> brute = BruteDistances(p, v, &target);
    for (std::uint32_t q = 0; q < p.num_states(); ++q) {
      const Planner::Choice c = p.Choose(v, q);
      ASSERT_EQ(c.distance, brute[q]) << what << " state " << q << " sigma_u " << v;
      if (brute[q] == kInf) {
        ASSERT_EQ(c.behaviour, -1) << what;
        continue;
      }
      ASSERT_GE(c.behaviour, 0) << what;
      ASSERT_TRUE((p.EdgeOptions(v, q, c.edge) >> c.behaviour) & 1) << what;
      const std::uint32_t after = target[c.next_state] ? 0 : brute[c.next_state];
      ASSERT_EQ(after + 1, brute[q]) << what << " state " << q << " sigma_u " << v;
    }
  }
}

TEST(PlannerExamples, EveryStateAndObservationOfTheExampleSpecs) {
  for (const char* file : {"examples/hot_pan/hot_pan.yaml", "examples/whiteboard/whiteboard.yaml",
                           "examples/whiteboard/printed.yaml", "examples/mannequin/mannequin.yaml",
                           "examples/mannequin/printed.yaml", "examples/deadlock/deadlock.yaml"}) {
    Result<spec::Spec> s = spec::LoadSpecFile((testing::SourceDir() / file).string());
    ASSERT_TRUE(s.ok()) << file << "\n" << Render(s.diagnostics(), "");
    Planner p(PlannerConfigFromSpec(s.value()));
    CheckEveryPair(p, file);
  }
}

TEST(PlannerExamples, EveryStateAndObservationOfTheAuthorsAutomata) {
  for (const char* file :
       {"examples/specs/whiteboard_authors.ltl", "examples/specs/mannequin_authors.ltl"}) {
    const std::string text = testing::ReadFile(testing::SourceDir() / file);
    PlannerConfig c;
    c.automaton = automata::Translate(logic::ParseLines(text, file).formulas.at(0));
    for (const char* b : {"a", "b", "c", "d", "e"})
      c.controllable.push_back(c.automaton.ap_index(b));
    for (const char* o : {"w", "x", "y", "z"}) c.uncontrollable.push_back(c.automaton.ap_index(o));
    Planner p(std::move(c));
    CheckEveryPair(p, file);
    // And a long random run never crashes or leaves the automaton.
    std::mt19937_64 rng(3);
    for (int k = 0; k < 5000; ++k) {
      const Decision d = p.Tick(rng() % 16);
      ASSERT_NE(d.status, PlanStatus::kRejected) << file << " tick " << k;
    }
  }
}

}  // namespace
}  // namespace rtlplan::task
