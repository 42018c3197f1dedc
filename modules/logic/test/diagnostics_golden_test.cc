// Golden test of the parser's diagnostics on malformed formulas.
// Regenerate with: RTLPLAN_UPDATE_GOLDEN=1 ctest --preset dev -L golden (then review the diff).
#include <gtest/gtest.h>

#include <sstream>

#include "rtlplan/logic/parser.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::logic {
namespace {

TEST(ParserDiagnostics, MatchGoldenFile) {
  const std::string inputs =
      testing::ReadFile(testing::SourceDir() / "modules/logic/test/golden/malformed.ltl");
  std::istringstream in(inputs);
  std::string line, out;
  int n = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    ++n;
    const ParseResult r = Parse(line, {.source_name = "<formula " + std::to_string(n) + ">"});
    EXPECT_FALSE(r.ok()) << line;
    out += Render(r.diagnostics, r.input);
    out += '\n';
  }
  EXPECT_EQ(n, 17);
  testing::ExpectMatchesGolden("modules/logic/test/golden/malformed.expected", out);
}

}  // namespace
}  // namespace rtlplan::logic
