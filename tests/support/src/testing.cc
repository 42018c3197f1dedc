#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "rtlplan/testing/testing.h"

namespace rtlplan::testing {

std::filesystem::path SourceDir() {
  if (const char* dir = std::getenv("RTLPLAN_SOURCE_DIR"); dir && *dir) return dir;
  return RTLPLAN_SOURCE_DIR_DEFAULT;
}

int PropertyCount(int default_count, int sanitized_count) {
  if (const char* n = std::getenv("RTLPLAN_PROPERTY_N"); n && *n) {
    const long v = std::strtol(n, nullptr, 10);
    if (v > 0) return static_cast<int>(v);
  }
  return kSanitized && sanitized_count >= 0 ? sanitized_count : default_count;
}

std::uint64_t PropertySeed() {
  if (const char* s = std::getenv("RTLPLAN_SEED"); s && *s) return std::strtoull(s, nullptr, 10);
  return 20240701;
}

std::string PropertyRun::Reproduce(int i) const {
  return "case " + std::to_string(i) +
         "; reproduce with RTLPLAN_SEED=" + std::to_string(case_seed(i)) + " RTLPLAN_PROPERTY_N=1";
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    ADD_FAILURE() << "cannot read " << path;
    return {};
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void ExpectMatchesGolden(const std::filesystem::path& path, std::string_view actual) {
  const std::filesystem::path full = SourceDir() / path;
  if (const char* update = std::getenv("RTLPLAN_UPDATE_GOLDEN"); update && *update == '1') {
    std::ofstream out(full, std::ios::binary);
    out << actual;
    return;
  }
  std::ifstream in(full, std::ios::binary);
  if (!in) {
    ADD_FAILURE() << "golden file " << full
                  << " is missing; create it with RTLPLAN_UPDATE_GOLDEN=1 and review it";
    return;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string expected = ss.str();
  if (expected == actual) return;
  // Point at the first line that differs.
  std::istringstream e(expected), a{std::string(actual)};
  std::string le, la;
  int line = 1;
  while (true) {
    const bool ge = static_cast<bool>(std::getline(e, le));
    const bool ga = static_cast<bool>(std::getline(a, la));
    if (!ge && !ga) break;
    if (!ge || !ga || le != la) {
      ADD_FAILURE() << "output differs from " << path << " at line " << line
                    << "\n  expected: " << (ge ? le : "<end of file>")
                    << "\n  actual:   " << (ga ? la : "<end of output>")
                    << "\n(regenerate with RTLPLAN_UPDATE_GOLDEN=1 and review the diff)";
      return;
    }
    ++line;
  }
  ADD_FAILURE() << "output differs from " << path << " (line endings?)";
}

}  // namespace rtlplan::testing
