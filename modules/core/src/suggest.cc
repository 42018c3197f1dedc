#include "rtlplan/core/suggest.h"

#include <algorithm>
#include <cctype>

namespace rtlplan {
namespace {

char Lower(char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }

}  // namespace

int EditDistance(std::string_view a, std::string_view b, int limit) {
  const int n = static_cast<int>(a.size()), m = static_cast<int>(b.size());
  if (std::abs(n - m) > limit) return limit + 1;
  // Optimal string alignment distance, three rows.
  std::vector<int> two(m + 1), one(m + 1), cur(m + 1);
  for (int j = 0; j <= m; ++j) one[j] = j;
  for (int i = 1; i <= n; ++i) {
    cur[0] = i;
    int best = cur[0];
    for (int j = 1; j <= m; ++j) {
      const int cost = Lower(a[i - 1]) == Lower(b[j - 1]) ? 0 : 1;
      cur[j] = std::min({one[j] + 1, cur[j - 1] + 1, one[j - 1] + cost});
      if (i > 1 && j > 1 && Lower(a[i - 1]) == Lower(b[j - 2]) &&
          Lower(a[i - 2]) == Lower(b[j - 1]))
        cur[j] = std::min(cur[j], two[j - 2] + 1);
      best = std::min(best, cur[j]);
    }
    if (best > limit) return limit + 1;
    std::swap(two, one);
    std::swap(one, cur);
  }
  return std::min(one[m], limit + 1);
}

std::string NearestName(std::string_view word, const std::vector<std::string>& names) {
  const int size = static_cast<int>(word.size());
  const int allowed = size <= 4 ? 1 : size <= 8 ? 2 : std::max(2, size / 4);
  std::string best;
  int best_distance = allowed + 1;
  for (const std::string& name : names) {
    if (name == word) continue;
    const int d = EditDistance(word, name, allowed);
    if (d < best_distance) {
      best_distance = d;
      best = name;
    }
  }
  return best;
}

std::string DidYouMean(std::string_view word, const std::vector<std::string>& names) {
  const std::string near = NearestName(word, names);
  return near.empty() ? std::string() : "; did you mean '" + near + "'?";
}

}  // namespace rtlplan
