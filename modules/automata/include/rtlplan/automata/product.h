#pragma once
/// @file
/// Products of automata and the emptiness check, with an accepting lasso as the
/// witness (used by the cross-checks against spin, by the obligation
/// minimization, and by `rtlplan check`).
///
/// Allocates: yes.  Throws: std::invalid_argument when the product would have
/// more than 64 propositions or 32 acceptance sets.

#include <optional>
#include <vector>

#include "rtlplan/automata/automaton.h"
#include "rtlplan/logic/word.h"

namespace rtlplan::automata {

/// The synchronous product: L(Product(a, b)) = L(a) ∩ L(b). Propositions are
/// matched by name (the union, a's first); the result is transition-based with
/// a's sets followed by b's (a state-based operand contributes one set, on the
/// edges leaving its accepting states). Only reachable pairs are built.
Automaton Product(const Automaton& a, const Automaton& b);

/// An accepting run u·v^ω: states and the letters read between them.
struct AcceptingRun {
  std::vector<std::uint32_t> prefix_states;  ///< s0 .. s_{|u|-1}
  std::vector<Letter> prefix_letters;        ///< u
  std::vector<std::uint32_t> cycle_states;   ///< the cycle's states, entered at cycle_states[0]
  std::vector<Letter> cycle_letters;         ///< v, non-empty
  /// The run's word over `aps`.
  logic::LassoWord Word(const std::vector<std::string>& aps) const;
};

/// An accepting run if the language is not empty (Tarjan SCCs, then a shortest
/// path to an accepting SCC and a cycle inside it through every set).
std::optional<AcceptingRun> FindAcceptingRun(const Automaton& a);

inline bool IsEmpty(const Automaton& a) { return !FindAcceptingRun(a).has_value(); }

}  // namespace rtlplan::automata
