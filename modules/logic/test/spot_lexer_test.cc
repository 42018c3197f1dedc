// Cross-check of the lexer against an independent reading of Spot's lexical rules
// (its flex scanner for LTL, ASCII part): the rules below are written as regular
// expressions with Spot's two start conditions (INITIAL, where an operand is
// expected, and not_prop, right after a proposition or ')'), applied the way flex
// does: the longest match wins, a tie goes to the rule listed first. On random
// texts that our lexer reads without error, both must give the same tokens; and
// the printer's output must read back to the same formula through both.
#include <gtest/gtest.h>

#include <random>
#include <regex>

#include "rtlplan/logic/parser.h"
#include "rtlplan/logic/printer.h"
#include "rtlplan/logic/random.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::logic {
namespace {

using K = Lexeme::Kind;

struct Rule {
  std::regex re;
  K kind;
  int keep = -1;     // bytes kept of the match (flex's yyless), -1: all
  int only = -1;     // -1: both conditions; 0: INITIAL only; 1: not_prop only
  int next = 0;      // condition after the token (-1: unchanged)
  bool unsupported = false;  // PSL/SVA/Wring tokens our LTL parser refuses
};

std::vector<Rule> SpotRules() {
  auto r = [](const char* re, K k, int next = 0, int only = -1, int keep = -1,
              bool unsupported = false) {
    return Rule{std::regex(re, std::regex::extended), k, keep, only, next, unsupported};
  };
  // In the order of Spot's scanner (ties go to the earlier rule).
  return {
      r("\\(", K::kLParen, 0),
      r("\\)", K::kRParen, 1),
      r("1|[tT][rR][uU][eE]", K::kTrue, 0),
      r("0|[fF][aA][lL][sS][eE]", K::kFalse, 0),
      r(",", K::kError, 0, -1, -1, true),
      r("!|~", K::kNot, 0),
      r("##[0-9]*", K::kError, -1, -1, -1, true),
      r(";|:|\\*|\\[\\*]|\\[\\+]|\\[\\*|\\[:\\*]|\\[:\\+]|\\[:\\*|\\[=|\\[->", K::kError,
        0, -1, -1, true),
      r("\\|\\||\\||\\+|\\\\/", K::kOr, 0),
      r("&&|/\\\\", K::kAnd, 0),
      r("&", K::kAnd, 0),
      r("\\^|xor", K::kXor, 0),
      r("->|-->|=>", K::kImplies, 0),
      r("<->|<-->|<=>", K::kEquiv, 0),
      r("X[ \t\r\n]*\\[]", K::kX, 0, -1, 1),
      r("F[ \t\r\n]*\\[]", K::kF, 0, -1, 1),
      r("G[ \t\r\n]*\\[]", K::kG, 0, -1, 1),
      r("X[ \t\r\n]*\\[", K::kError, 0, -1, -1, true),
      r("F[ \t\r\n]*\\[", K::kError, 0, -1, -1, true),
      r("G[ \t\r\n]*\\[", K::kError, 0, -1, -1, true),
      r("F|<>", K::kF, 0),
      r("G|\\[]", K::kG, 0),
      r("U", K::kU, 0),
      r("R|V", K::kR, 0),
      r("X|\\(\\)", K::kX, 0),
      r("W", K::kW, 0),
      r("M", K::kM, 0),
      r("=0|=1", K::kError, -1, -1, -1, true),
      r("[a-zA-EH-WYZ_.][a-zA-Z0-9_.]*|[FGX][0-9][a-zA-Z0-9_.]*", K::kAp, 1, 0),
      r("[a-zA-EH-LN-QSTYZ_.][a-zA-EH-WYZ0-9_.]*|"
        "[a-zA-EH-LN-QSTYZ_.][a-zA-EH-WYZ0-9_.][a-zA-Z0-9_.]*",
        K::kAp, 1, 1),
  };
}

struct RefToken {
  K kind;
  std::string text;
  bool unsupported = false;
  friend bool operator==(const RefToken&, const RefToken&) = default;
};

// Spot's reading of `text` (nullopt when it hits a byte no rule reads).
std::optional<std::vector<RefToken>> SpotTokens(const std::string& text) {
  static const std::vector<Rule> rules = SpotRules();
  std::vector<RefToken> out;
  int condition = 0;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
      ++i;
      continue;
    }
    if (c == '"') {  // a quoted proposition; a backslash takes the next byte
      std::string name;
      std::size_t j = i + 1;
      while (j < text.size() && text[j] != '"') {
        if (text[j] == '\\' && j + 1 < text.size()) ++j;
        name += text[j++];
      }
      if (j >= text.size()) return std::nullopt;
      out.push_back({K::kAp, name});
      condition = 1;
      i = j + 1;
      continue;
    }
    std::size_t best_len = 0;
    const Rule* best = nullptr;
    const std::string rest = text.substr(i);
    for (const Rule& rule : rules) {
      if (rule.only >= 0 && rule.only != condition) continue;
      std::smatch m;
      if (std::regex_search(rest, m, rule.re, std::regex_constants::match_continuous) &&
          static_cast<std::size_t>(m.length(0)) > best_len) {
        best_len = static_cast<std::size_t>(m.length(0));
        best = &rule;
      }
    }
    if (best == nullptr) return std::nullopt;
    const std::size_t len = best->keep >= 0 ? static_cast<std::size_t>(best->keep) : best_len;
    out.push_back({best->kind, text.substr(i, len), best->unsupported});
    if (best->next >= 0) condition = best->next;
    i += len;
  }
  return out;
}

std::vector<RefToken> OurTokens(const std::string& text, bool& error) {
  std::vector<RefToken> out;
  error = false;
  for (const Lexeme& l : Lex(text)) {
    if (l.kind == K::kEnd) break;
    if (l.kind == K::kError) error = true;
    out.push_back({l.kind, l.kind == K::kAp ? l.text : text.substr(l.offset, l.length)});
  }
  return out;
}

std::string Show(const std::vector<RefToken>& tokens) {
  std::string s;
  for (const RefToken& t : tokens) s += "[" + std::to_string(static_cast<int>(t.kind)) + ":" + t.text + "]";
  return s;
}

TEST(SpotLexer, AgreesWithSpotsRulesOnRandomTexts) {
  const std::uint64_t seed = testing::PropertySeed();
  const int n = testing::PropertyCount(20000);
  std::mt19937_64 rng(seed);
  static const std::vector<std::string> pieces = {
      "a", "b", "p", "q", "x", "o", "r", "t", "e", "F", "G", "X", "U", "R", "W", "M", "V", "T",
      "0", "1", "2", "_", ".", "(", ")", "!", "~", "&", "&&", "|", "||", "->", "<->", "<>", "[]",
      "xor", "true", "false", "True", "^", "+", " ", " ", " ", "\"a b\"", "=>", "\\/", "/\\"};
  int compared = 0;
  for (int k = 0; k < n; ++k) {
    std::string text;
    const int len = 1 + static_cast<int>(rng() % 8);
    for (int i = 0; i < len; ++i) text += pieces[rng() % pieces.size()];
    bool error = false;
    const std::vector<RefToken> ours = OurTokens(text, error);
    if (error) continue;  // ours refuses it: nothing to compare
    const std::optional<std::vector<RefToken>> spot = SpotTokens(text);
    ASSERT_TRUE(spot.has_value()) << "seed " << seed << ": Spot reads no token in '" << text
                                  << "', we read " << Show(ours);
    for (const RefToken& t : *spot) {
      ASSERT_FALSE(t.unsupported) << "seed " << seed << ": '" << text << "' has a token ('"
                                  << t.text << "') Spot reads as PSL, we read " << Show(ours);
    }
    std::vector<RefToken> spot_plain = *spot;
    for (RefToken& t : spot_plain) t.unsupported = false;
    ASSERT_EQ(ours, spot_plain) << "seed " << seed << ": '" << text << "'\n ours " << Show(ours)
                                << "\n spot " << Show(spot_plain);
    ++compared;
  }
  EXPECT_GT(compared, n / 4);
}

// Whatever the printer writes, Spot's rules read the same tokens as our lexer, and
// the text parses back to the formula: on random formulas with constants under
// temporal operators and propositions that look like operators.
TEST(SpotLexer, PrintedFormulasReadBackThroughSpotsRules) {
  const std::uint64_t seed = testing::PropertySeed();
  const int n = testing::PropertyCount(2000);
  RandomFormulaOptions o;
  o.aps = {"a", "X0", "F1b", "Ua", "trueish", "G_", "W", "x.y"};
  o.tree_size = 12;
  std::mt19937_64 rng(seed);
  std::vector<Formula> formulas;
  for (int i = 0; i < n; ++i) formulas.push_back(RandomFormula(o, rng));
  for (const Formula& f : formulas) {
    for (const Formula& g : {f, Formula::X(Formula::False()), Formula::F(Formula::And(f, Formula::G(Formula::True())))}) {
      const std::string text = ToString(g);
      bool error = false;
      const std::vector<RefToken> ours = OurTokens(text, error);
      ASSERT_FALSE(error) << text;
      const std::optional<std::vector<RefToken>> spot = SpotTokens(text);
      ASSERT_TRUE(spot.has_value()) << text;
      ASSERT_EQ(ours, *spot) << "seed " << seed << ": " << text;
      const ParseResult r = Parse(text);
      ASSERT_TRUE(r.ok()) << Render(r.diagnostics, r.input);
      EXPECT_EQ(r.formula, g) << text;
    }
  }
}

}  // namespace
}  // namespace rtlplan::logic
