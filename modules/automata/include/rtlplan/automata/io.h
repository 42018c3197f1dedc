#pragma once
/// @file
/// Reading and writing automata: HOA v1 (the Hanoi Omega-Automata format, as
/// Spot's `ltl2tgba -H` writes and `autfilt` reads) and DOT for people.
///
/// The HOA reader accepts state- and transition-based (generalized) Büchi
/// acceptance (`Inf(0)&Inf(1)&...`, `t` for "all runs"), explicit labels over
/// AP indices and `@aliases`, state labels, and implicit labels (a state without a
/// label listing exactly 2^|AP| unlabelled edges, with or without the optional
/// `properties: implicit-labels`);
/// several start states are joined by a fresh initial state. Generalized or
/// transition-based acceptance is degeneralized on load when
/// `HoaReadOptions::state_based` asks for the planner's form. Every problem is a
/// Diagnostic with line and column; the reader never throws on bad text. What the format
/// forbids is refused, not guessed at: acceptance parentheses that do not match, an alias
/// or a proposition given twice, a name with a control character, implicit labels with
/// another count of edges than 2^|AP|, text after `--END--` (a second automaton is a
/// warning: only the first is read). Its work is bounded in steps (core/budget.h:
/// `max_work`, the BDD operations of the labels and the degeneralization) and its label
/// nesting by the stack left to the thread (core/stack.h).
///
/// Allocates: yes.  Throws: only std::bad_alloc.

#include <cstdint>
#include <string>
#include <string_view>

#include "rtlplan/automata/automaton.h"
#include "rtlplan/core/result.h"

namespace rtlplan::automata {

struct HoaWriteOptions {
  std::string name;  ///< the `name:` header line, e.g. the formula; none when empty
};

/// Writes HOA v1.
std::string ToHoa(const Automaton& a, const HoaWriteOptions& options = {});

struct HoaReadOptions {
  std::string source_name = "<hoa>";  ///< used in diagnostics
  bool state_based = true;            ///< degeneralize to state-based Büchi on load
  /// Steps of work reading may take (`rtlplan hoa --max-work`): a 4 MB file of 2^20
  /// implicitly labelled edges takes about 10^7.
  std::uint64_t max_work = 50'000'000;
};

/// Reads one HOA v1 automaton.
Result<Automaton> ReadHoa(std::string_view text, const HoaReadOptions& options = {});

/// Reads a spin never claim (what `spin -f 'formula'` prints) as a state-based
/// Büchi automaton: states are labels (stacked labels name one state), a state is
/// accepting when a label starts with `accept`, `skip` and
/// `atomic { (c) -> assert(...) }` lead to an accepting all-letters sink.
Result<Automaton> ReadNeverClaim(std::string_view text, std::string_view source_name = "<never>");

/// Writes Graphviz DOT: accepting states double-circled (or accepting edges
/// annotated with their sets), labels in readable Spot syntax.
std::string ToDot(const Automaton& a, std::string_view title = {});

}  // namespace rtlplan::automata
