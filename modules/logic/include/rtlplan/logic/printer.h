#pragma once
/// @file
/// Printers for LTL formulas.
///
/// - `Syntax::kSpot`: Spot's syntax with the fewest parentheses that the
///   parser's precedence table (parser.h) needs; `Parse(ToString(f)) == f` for
///   every formula. Constants print as `1` and `0`; propositions that are not
///   plain identifiers, or that the lexer would read otherwise (keywords, names
///   starting with F, G or X), are double-quoted.
/// - `Syntax::kSpin`: the syntax of `spin -f` (`[]`, `<>`, `&&`, `||`, `V`),
///   fully parenthesised; `xor`, `W` and `M` are expanded since spin lacks them.
///   spin itself has no `X` unless built with it (Debian's is not).
/// - `Syntax::kUnicode`: a readable form for people and the dashboard
///   (`□(a → ◇b)`, `¬`, `∧`, `∨`, `↔`, `⊕`, `◯`, `⊤`, `⊥`), with parentheses
///   around conjunctions inside disjunctions; not meant to be parsed back.
///
/// A formula shares its equal subformulas in memory, not in text: written out, a chain of
/// 40 `xor` in negation normal form (what Simplify makes of it) or in spin's syntax repeats
/// them 2^40 times. Text longer than kMaxPrintedBytes is refused.
///
/// Allocates: yes.  Throws: std::length_error past kMaxPrintedBytes, or when the formula
/// nests deeper than the stack left to the thread takes (core/stack.h).

#include <cstddef>
#include <string>
#include <string_view>

#include "rtlplan/logic/formula.h"

namespace rtlplan::logic {

enum class Syntax { kSpot, kSpin, kUnicode };

/// The longest text ToString writes: 64 MiB.
inline constexpr std::size_t kMaxPrintedBytes = std::size_t{64} << 20;

/// Prints `f` in the given syntax.
/// @throws std::length_error when the text would be longer than kMaxPrintedBytes.
std::string ToString(const Formula& f, Syntax syntax = Syntax::kSpot);

/// Prints a proposition's name as the Spot lexer reads it back (quoted if needed).
std::string QuoteApName(std::string_view name);

/// Parses "spot", "spin" or "unicode"; returns false for anything else.
bool ParseSyntaxName(std::string_view name, Syntax& out) noexcept;

}  // namespace rtlplan::logic
