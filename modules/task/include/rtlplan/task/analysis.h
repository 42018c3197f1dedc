#pragma once
/// @file
/// From a spec to a planner, the static deadlock analysis behind `rtlplan check`,
/// and the trace monitor behind run verdicts.
///
/// The analysis tests the paper's Remark (§IV-A): that after every change of σu a
/// behaviour sequence satisfying Ψ still exists. It explores the configurations
/// (automaton state, σu, running behaviour) the planner can reach while following
/// its plan with σu changing arbitrarily at any step, and reports the first (by
/// breadth-first search: a shortest witness) where no accepting lasso is left. The
/// planner's committed state stands for its state set, so on nondeterministic
/// automata the analysis is conservative (it may report a deadlock the set tracking
/// would avoid, never the reverse).
///
/// Allocates: yes.  Throws: std::invalid_argument on a spec whose automaton
/// cannot be built (see automata::Translate).

#include <optional>
#include <string>
#include <vector>

#include "rtlplan/automata/translate.h"
#include "rtlplan/logic/word.h"
#include "rtlplan/spec/spec.h"
#include "rtlplan/task/planner.h"

namespace rtlplan::task {

/// The planner's configuration for a spec: its automaton over the behaviours and
/// observations (in the spec's order), durative reach tasks, the fallback.
PlannerConfig PlannerConfigFromSpec(const spec::Spec& s,
                                    const automata::TranslateOptions& options = {});

/// One step of a witness: the observation, the behaviour the planner chose, the state.
struct WitnessStep {
  Valuation sigma_u = 0;
  int behaviour = -1;
  std::uint32_t state = 0;
};

struct DeadlockReport {
  std::uint32_t reachable_states = 0;  ///< automaton states reachable under any letters
  struct PerValuation {
    Valuation sigma_u = 0;
    std::vector<std::uint32_t> live;  ///< reachable states with an accepting lasso under σu
    std::vector<std::uint32_t> dead;  ///< reachable states without one
  };
  std::vector<PerValuation> per_valuation;  ///< every σu (up to 2^12 of them)
  std::uint64_t configurations = 0;         ///< explored (state, σu, behaviour) triples
  bool deadlock_free = true;                ///< the Remark holds along the planner's plans
  std::vector<WitnessStep> witness;         ///< when not: steps to a dead configuration
};

DeadlockReport AnalyzeDeadlocks(const Planner& planner);

/// Follows a run's letters (σu with the behaviour that ran) through the automaton.
class TraceMonitor {
 public:
  explicit TraceMonitor(const PlannerConfig& config);
  void Step(Valuation sigma_u, int behaviour);
  /// States consistent with the letters so far.
  std::vector<std::uint32_t> states() const;
  /// No state is left: the run already violates the spec.
  bool violated() const noexcept { return empty_; }
  std::size_t length() const noexcept { return letters_.size(); }
  /// Whether the lasso made of the letters so far, with letters [loop_start, end)
  /// repeated forever, satisfies the spec.
  bool LassoAccepted(std::size_t loop_start) const;

 private:
  const PlannerConfig& config_;
  std::vector<logic::Letter> letters_;
  std::vector<char> current_;
  bool empty_ = false;
};

}  // namespace rtlplan::task
