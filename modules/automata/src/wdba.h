#pragma once
// Minimization of obligation properties into minimal weak deterministic Büchi
// automata (Dax, Eisinger & Klaedtke 2007; Löding 2001), as Spot's
// postprocessor does for "small" output. Private to the automata module.
#include <functional>
#include <optional>

#include "rtlplan/automata/automaton.h"

namespace rtlplan::automata::detail {

/// Given a state-based automaton for φ, returns the minimal WDBA of φ when L(φ) is an
/// obligation and the powerset stays within `max_subsets` (a bound on the work: on the
/// benchmark sets every successful powerset had at most 103 subsets); nothing otherwise. Unless
/// `known_obligation` (φ is a syntactic obligation), the result is checked exactly:
/// L(φ) ⊆ L(result) against `sba`, and L(result) ⊆ L(φ) by `within(result)`, which the
/// caller decides (with an automaton for ¬φ).
std::optional<Automaton> MinimizeObligation(const Automaton& sba,
                                            const std::function<bool(const Automaton&)>& within,
                                            bool known_obligation, std::size_t max_subsets = 128);

}  // namespace rtlplan::automata::detail
