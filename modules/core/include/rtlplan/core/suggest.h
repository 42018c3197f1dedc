#pragma once
/// @file
/// "Did you mean": the name a mistyped word most likely meant, for messages about
/// unknown commands, options, keys and names.
///
/// Allocates: yes (a row of the distance table).  Throws: only std::bad_alloc.
#include <string>
#include <string_view>
#include <vector>

namespace rtlplan {

/// The edit distance (insertions, deletions, substitutions and swaps of neighbours)
/// between `a` and `b`, case-insensitively; stops counting above `limit` (returns limit + 1).
int EditDistance(std::string_view a, std::string_view b, int limit = 64);

/// Of `names`, the one nearest `word` when it is near enough to be a typo (at most 1 edit
/// for words of up to 4 bytes, 2 up to 8, else a quarter of the length), the first of
/// equals; "" when none is.
std::string NearestName(std::string_view word, const std::vector<std::string>& names);

/// "; did you mean 'NAME'?" for the nearest name, or "".
std::string DidYouMean(std::string_view word, const std::vector<std::string>& names);

}  // namespace rtlplan
