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
/// Allocates: yes.  Throws: std::length_error when the formula has more than 32
/// eventualities or more than 64 propositions, or the automaton exceeds
/// `max_states`.

#include <cstdint>

#include "rtlplan/automata/automaton.h"
#include "rtlplan/logic/formula.h"

namespace rtlplan::automata {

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
};

/// Translates `f`; the automaton's propositions are those of `f`, sorted by name,
/// unless `aps` lists them (a superset, in the order wanted).
Automaton Translate(const logic::Formula& f, const TranslateOptions& options = {},
                    const std::vector<std::string>& aps = {});

}  // namespace rtlplan::automata
