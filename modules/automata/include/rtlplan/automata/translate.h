#pragma once
/// @file
/// LTL → Büchi automata, our own translator (the paper uses Spot 2.0, §IV-A).
///
/// Pipeline, after Spot's: formula simplification (logic::Simplify: basic rewrites,
/// eventual/universal/suspendable operands, syntactic implication); a tableau
/// translation to a transition-based generalized Büchi automaton in which a state is
/// the conjunction of the obligations still to be met (Couvreur's construction: each
/// state formula is expanded into "label now ∧ X next", with one acceptance set per
/// eventuality `a U b`, `F b`, `a M b`, which an edge belongs to unless it postpones
/// that eventuality; successor formulas are simplified without dropping an eventuality
/// that another one implies only in the long run); a transient initial state replaced
/// by a state of a cycle with the same language; removal of useless states (edges
/// between SCCs carry no mark); direct-simulation reduction (quotients by forward and
/// backward simulation, edges trimmed where a "bigger brother" covers them); then, for
/// state-based output, SCC-aware degeneralization with level skipping and a level cache
/// (several set orders and entry levels tried), each candidate reduced by simulation
/// again (with a final backward pruning), the smallest kept; for obligation
/// properties the minimal weak deterministic automaton when it is no larger; then, on
/// the state-based result, exact language-growing reductions, each kept only when the
/// automaton still has no word of ¬φ (an on-the-fly emptiness check of its product with
/// the tableau of ¬φ): a transient initial state absorbed by a state on a cycle, and
/// states merged pairwise (results of up to 64 states, within a bounded amount of
/// product exploration). When `X a | X b = X(a | b)` changes the simplified input, both
/// forms are translated and the smaller result kept.
///
/// The work is bounded in steps, not seconds (core/budget.h): the construction itself
/// (simplification, tableau, degeneralization, the labels as cubes) may take `max_work`
/// steps, and the reductions (simulation, the other degeneralization orders, the WDBA, the
/// exact merges, the other form of `X a | X b`) `max_work` more; when theirs run out, the
/// reduction under way is abandoned and no other starts: the automaton stays correct, only
/// larger. A step is a BDD operation, a pair of tableau terms, a pair of states compared: a
/// fraction of a microsecond, so the default bounds a translation to about a minute of
/// work; every formula of benchmarks/ltl and every example spec needs less than a
/// hundredth of it (the size tests keep their sizes).
///
/// Allocates: yes.  Throws: std::length_error when the formula has more than 32
/// eventualities or more than 64 propositions, or the automaton exceeds `max_states`,
/// and BudgetExceeded (a std::length_error) when the construction needs more than
/// `max_work` steps; each message names the option that raises the limit.

#include <cstdint>

#include "rtlplan/automata/automaton.h"
#include "rtlplan/logic/formula.h"

namespace rtlplan::automata {

/// The default of TranslateOptions::max_work.
inline constexpr std::uint64_t kDefaultMaxWork = 50'000'000;

struct TranslateOptions {
  bool state_based = true;  ///< state-based Büchi (the planner's input) or TGBA
  bool simplify = true;     ///< run logic::Simplify first
  bool simulation = true;   ///< simulation-based reductions
  bool wdba = true;         ///< minimal weak deterministic automaton for obligations
  /// try several degeneralization orders and both forms of `X a | X b`, keep the
  /// smallest; with `simplify`, also the exact reductions of the state-based result
  bool try_variants = true;
  /// Refuse larger tableaux: every formula of the benchmark sets needs fewer, and a
  /// tableau this large takes a few seconds (200,000 took minutes and gigabytes).
  std::uint32_t max_states = 20000;
  /// Steps of work the construction may take, and the reductions as many again
  /// (`--max-work`; see above).
  std::uint64_t max_work = kDefaultMaxWork;
};

/// What a translation spent, in steps (for measuring budgets: benchmarks, tests).
struct TranslateWork {
  std::uint64_t construction = 0;   ///< charged to TranslateOptions::max_work
  std::uint64_t reductions = 0;     ///< charged to the reductions' max_work
  bool reductions_stopped = false;  ///< their budget ran out: some were skipped
};

/// Translates `f`; the automaton's propositions are those of `f`, sorted by name,
/// unless `aps` lists them (a superset, in the order wanted). `work`, if given, receives
/// the steps spent (also when it throws).
Automaton Translate(const logic::Formula& f, const TranslateOptions& options = {},
                    const std::vector<std::string>& aps = {}, TranslateWork* work = nullptr);

}  // namespace rtlplan::automata
