#pragma once
// Minimization of obligation properties into minimal weak deterministic Büchi
// automata (Dax, Eisinger & Klaedtke 2007; Löding 2001), as Spot's
// postprocessor does for "small" output. Private to the automata module.
#include <optional>

#include "rtlplan/automata/automaton.h"

namespace rtlplan::automata::detail {

/// Given a state-based automaton for φ and one for ¬φ, returns the minimal WDBA of
/// φ when L(φ) is an obligation (checked exactly with both automata) and the
/// powerset stays within `max_subsets`; nothing otherwise.
std::optional<Automaton> MinimizeObligation(const Automaton& sba, const Automaton& negated_sba,
                                            std::size_t max_subsets = 2048);

}  // namespace rtlplan::automata::detail
