#pragma once
/// @file
/// Ultimately periodic words u·v^ω over a set of propositions, and the exact
/// evaluation of an LTL formula on them: the oracle the translator is tested
/// against.
///
/// A letter is the set of propositions that are true at that step, stored as a
/// bit mask over `LassoWord::aps` (bit i = aps[i]), so at most 64 propositions.
/// Propositions of the formula that the word does not list are false everywhere.
///
/// Text form (as Spot writes words): letters separated by `;`, the cycle in
/// `cycle{...}`, each letter a conjunction of literals; propositions a letter
/// does not mention are false, and `{}` is the empty letter:
///
///     a & !b; b; cycle{a & b; {}}
///
/// Allocates: yes.  Throws: Evaluate throws std::invalid_argument on an empty
/// cycle or more than 64 propositions; ParseWord never throws.

#include <cstdint>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "rtlplan/core/result.h"
#include "rtlplan/logic/formula.h"

namespace rtlplan::logic {

using Letter = std::uint64_t;

struct LassoWord {
  std::vector<std::string> aps;  ///< proposition names; index = bit in a letter
  std::vector<Letter> prefix;    ///< u, may be empty
  std::vector<Letter> cycle;     ///< v, repeated forever; must not be empty
};

/// Whether the word u·v^ω satisfies `f` at position 0. O(|f| · (|u| + |v|)).
/// @throws std::invalid_argument if the cycle is empty or there are more than 64 aps.
bool Evaluate(const Formula& f, const LassoWord& word);

/// Truth of `f` at every position 0 .. |u|+|v|-1 of the lasso.
std::vector<bool> EvaluateAllPositions(const Formula& f, const LassoWord& word);

/// Parses the text form above. Propositions are collected in order of first
/// appearance, after those listed in `known_aps`; with `only_known`, a name outside
/// `known_aps` is an error (a word about a formula should not name others).
Result<LassoWord> ParseWord(std::string_view text, std::vector<std::string> known_aps = {},
                            std::string_view source_name = "<word>", bool only_known = false);

/// Prints a word in the text form above.
std::string ToString(const LassoWord& word);

/// A random lasso word: prefix length in [0, max_prefix], cycle in [1, max_cycle],
/// each proposition true with probability 1/2.
LassoWord RandomWord(const std::vector<std::string>& aps, int max_prefix, int max_cycle,
                     std::mt19937_64& rng);

}  // namespace rtlplan::logic
