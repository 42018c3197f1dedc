// libFuzzer target for the LTL parser: any input must parse or fail with
// diagnostics, never crash or hang; whatever parses must print and parse back
// to the same formula, and simplify to an equivalent one on a few lasso words;
// and it translates within a small work budget (the state budget once did not
// bound the work) to an automaton that agrees with the formula on those words.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include <stdexcept>

#include "rtlplan/automata/translate.h"
#include "rtlplan/logic/parser.h"
#include "rtlplan/logic/printer.h"
#include "rtlplan/logic/simplify.h"
#include "rtlplan/logic/word.h"

namespace {

[[noreturn]] void Fail(const char* what, std::string_view input) {
  std::fprintf(stderr, "ltl_parse_fuzzer: %s for input: %.*s\n", what,
               static_cast<int>(input.size()), input.data());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rtlplan::logic;
  if (size > (1 << 18)) return 0;  // room for the long-chain regressions
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const ParseResult r = Parse(text);
  (void)rtlplan::Render(r.diagnostics, r.input);
  if (!r.ok()) {
    if (r.diagnostics.empty()) Fail("failure without a diagnostic", text);
    return 0;
  }
  const std::string printed = ToString(r.formula);
  const ParseResult again = Parse(printed);
  if (!again.ok() || !(again.formula == r.formula)) Fail("print/parse round trip failed", text);
  // Spin's syntax expands W and M, so nested ones grow exponentially: refused past 64 MiB.
  try {
    (void)ToString(r.formula, Syntax::kSpin);
  } catch (const std::length_error&) {
  }
  (void)ToString(r.formula, Syntax::kUnicode);
  if (r.formula.tree_size() > 2000) return 0;
  const Formula s = Simplify(r.formula);
  std::vector<std::string> aps = AtomicPropositions(r.formula);
  if (aps.size() > 64) return 0;
  std::mt19937_64 rng(size);
  std::vector<LassoWord> words;
  for (int k = 0; k < 4; ++k) {
    words.push_back(RandomWord(aps, 2, 3, rng));
    if (Evaluate(s, words.back()) != Evaluate(r.formula, words.back()))
      Fail("Simplify changed the meaning", text);
  }
  // Translation: within its budgets, or refused with a length_error naming the limit.
  rtlplan::automata::TranslateOptions o;
  o.max_work = 200000;
  o.max_states = 2000;
  try {
    const rtlplan::automata::Automaton a = rtlplan::automata::Translate(r.formula, o);
    for (const LassoWord& w : words) {
      if (rtlplan::automata::Accepts(a, w) != Evaluate(r.formula, w))
        Fail("the automaton disagrees with the formula", text);
    }
  } catch (const std::length_error& e) {
    if (std::string_view(e.what()).find("raises it") == std::string_view::npos &&
        std::string_view(e.what()).find("more than") == std::string_view::npos)
      Fail("a translation limit without its message", text);
  }
  return 0;
}
