#pragma once
/// @file
/// Meaning-preserving rewriting of LTL formulas: the first stage of the
/// translator (what Spot calls "basic rewriting").
///
/// `ToNnf` pushes negations down to the propositions and removes `->`, `<->`
/// and `xor`, leaving `& | X F G U R W M` over literals. `Simplify` does that
/// and then applies, bottom-up until nothing changes:
///
/// - constants: `X 1 = 1`, `a U 0 = 0`, `0 U a = a`, `1 U a = F a`, `0 R a = G a`, ...
/// - idempotence and absorption: `a U a = a`, `a & (a | b) = a`, `p & !p = 0`, `p | !p = 1`
/// - `F F a = F a`, `G G a = G a`, `G F G a = F G a`, `F G F a = G F a`, and in general
///   `F e = e` for purely eventual e, `G u = u` for purely universal u, `X s = s`
///   when s is both, `a U e = e`, `a R u = u`, `a M b = a & b` when a, b are eventual
/// - `F(a U b) = F b`, `F(a M b) = F(a & b)`, `G(a R b) = G b`, `G(a W b) = G(a | b)`,
///   `a U (a U b) = a U b`, `(a U b) U b = a U b` (and the duals)
/// - `X` pushed up through `F`, `G`, `U`, `R`, `W`, `M`: `F X a = X F a`, `X a U X b = X(a U b)`
/// - merging over conjunctions and disjunctions where it shrinks the formula:
///   `G a & G b = G(a & b)`, `F a | F b = F(a | b)`, `X a & X b = X(a & b)` (but not
///   `X a | X b`: kept apart, the two successors translate to smaller automata),
///   `F G a & F G b = F G(a & b)`, `G F a | G F b = G F(a | b)`,
///   `(a U c) & (b U c) = (a & b) U c`, `(a U b) | (a U c) = a U (b | c)`,
///   `(a R b) & (a R c) = a R (b & c)`, `(a R c) | (b R c) = (a | b) R c`, and likewise
///   for `W` (as `U`) and `M` (as `R`).
///
/// - suspendable operands s (both eventual and universal, as `G F a`, `F G a`) leave:
///   `F(s & b) = s & F b`, `G(s | b) = s | G b`, `a U (s | b) = s | a U b`, and likewise
///   under `U`, `R`, `W`, `M`; `X` goes under `G F`/`F G`: `G F(a | X b) = G F(a | b)`,
///   `G(a & X e) = G(a & e)` for eventual e; `a M u = F a & u`, `a M e = F(a & e)`,
///   `e W f = f | G e`, `u W b = u | b` (u universal, e and f eventual), `G(a M b) = G(F a & b)`
/// - `a | (!a & b) = a | b` and dually; `G(a & b) = 0` when `G a` contradicts `G b`
/// - syntactic implication (Somenzi & Bloem 2000): in `a & b` with a ⇒ b, b goes; with
///   a ⇒ !b the conjunction is 0; dually for `|`; `a U b = b` when a ⇒ b, `= F b` when
///   !a ⇒ b, and the like for `R`, `W`, `M`. The implication test is sound and
///   incomplete (structural rules, e.g. `G a ⇒ a`, `a U b ⇒ a | b`, `b ⇒ a U b`,
///   `x ⇒ e` gives `F x ⇒ e` for eventual e, `u ⇒ x` gives `u ⇒ G x` for universal u).
///
/// Every rule preserves meaning; the property tests check it against the exact
/// evaluator on random lasso words.
///
/// Allocates: yes.  Throws: only std::bad_alloc.

#include "rtlplan/logic/formula.h"

namespace rtlplan::logic {

/// Negation normal form: `!` only on propositions; no `->`, `<->`, `xor`.
Formula ToNnf(const Formula& f);

/// The NNF of `!f`.
Formula NegateNnf(const Formula& f);

/// Negation normal form, then the rewrites listed above.
Formula Simplify(const Formula& f);

struct FormulaSimplifierOptions {
  /// Simplify the states of a tableau automaton (the translator's successor formulas): a
  /// conjunct implied by another is dropped only when the other carries it step by step
  /// (`G a & a = G a`, `(b R a) & a = b R a`), never when the implication goes through a
  /// delay (`F(a & X F b) & F b` stays). Dropping an eventuality implied only in the long
  /// run would let a run of the automaton postpone it forever.
  bool automaton_states = false;
  /// `X a | X b = X(a | b)` too (kept apart by default: the two successors usually
  /// translate to smaller automata, but not always; the translator tries both).
  bool merge_next_under_or = false;
};

/// The same, keeping its memo tables across calls: for simplifying many related
/// formulas (the translator simplifies every successor state). Not thread-safe.
class FormulaSimplifier {
 public:
  explicit FormulaSimplifier(const FormulaSimplifierOptions& options = {});
  ~FormulaSimplifier();
  FormulaSimplifier(const FormulaSimplifier&) = delete;
  FormulaSimplifier& operator=(const FormulaSimplifier&) = delete;
  Formula Simplify(const Formula& f);

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace rtlplan::logic
