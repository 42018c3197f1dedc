#pragma once
/// @file
/// Parser for LTL in Spot's syntax, which users of this field already write.
///
/// Lexemes:
///   constants            `true` `false` `1` `0`
///   atomic propositions  identifiers `[a-zA-Z_][a-zA-Z0-9_.]*` that are not keywords,
///                        or any text in double quotes (`"wipe left"`, `\"` and `\\` escape)
///   unary                `!` `~` (not), `X`, `F` `<>`, `G` `[]`
///   binary               `&` `&&` `/\`, `|` `||` `\/`, `->` `=>` `-->`,
///                        `<->` `<=>` `<-->`, `xor` `^`, `U`, `R` `V`, `W`, `M`
///
/// As in Spot, an identifier that starts with the letters F, G or X is read as
/// those operators applied to the rest: `GFa` is `G(F(a))`, `Fp0` is `F(p0)`,
/// `FX` alone is `F X`. Quote a proposition whose name starts with F, G or X
/// (`"Fetch"`).
///
/// Precedence, from loosest to tightest binding (as in Spot):
///
/// | level | operators          | associativity |
/// |-------|--------------------|---------------|
/// | 1     | `->` `<->`         | right         |
/// | 2     | `|`                | left          |
/// | 3     | `xor`              | left          |
/// | 4     | `&`                | left          |
/// | 5     | `U` `R` `W` `M`    | right         |
/// | 6     | `!` `X` `F` `G`    | prefix        |
///
/// So `F c U d` is `(F c) U d`, `a U b U c` is `a U (b U c)`, `a -> b -> c` is
/// `a -> (b -> c)`, and `a | b xor c & d` is `a | (b xor (c & d))`.
///
/// Errors never throw: every problem found is returned as a Diagnostic with its
/// line and column; the parser recovers (inserting a missing operand, a missing
/// operator or a missing parenthesis) to report several errors in one pass.
/// Nesting deeper than `max_depth` is refused with an error, so hostile input
/// cannot exhaust the stack.
///
/// Allocates: yes.  Throws: only std::bad_alloc.

#include <string>
#include <string_view>
#include <vector>

#include "rtlplan/core/diagnostic.h"
#include "rtlplan/logic/formula.h"

namespace rtlplan::logic {

struct ParseOptions {
  std::string source_name = "<formula>";  ///< used in diagnostics
  int first_line = 1;    ///< line of the text's first byte in its file (formulas inside specs)
  int first_column = 1;  ///< column of the text's first byte on that line
  int max_depth = 1000;  ///< deepest nesting accepted
};

struct ParseResult {
  Formula formula;                      ///< the formula; a best-effort guess when !ok()
  std::vector<Diagnostic> diagnostics;  ///< in source order
  std::string input;                    ///< the text parsed, for Render()
  /// Every occurrence of an atomic proposition: its name, place and length (bytes).
  struct ApOccurrence {
    std::string name;
    SourceLocation location;
    int length = 1;
  };
  std::vector<ApOccurrence> aps;
  bool ok() const noexcept { return !HasErrors(diagnostics); }
};

/// Parses one LTL formula (the whole text; newlines are white space).
ParseResult Parse(std::string_view text, const ParseOptions& options = {});

/// Parses a text of formulas, one a line; blank lines and lines starting with
/// `#` are skipped. Diagnostics carry the file's line numbers.
struct ParseLinesResult {
  std::vector<Formula> formulas;        ///< one per formula line that parsed
  std::vector<int> lines;               ///< the 1-based line of each formula
  std::vector<Diagnostic> diagnostics;  ///< every problem, in source order
  bool ok() const noexcept { return !HasErrors(diagnostics); }
};
ParseLinesResult ParseLines(std::string_view text, std::string_view source_name);

/// Parses `text` and returns the formula. For tests and examples with
/// literal formulas. @throws std::invalid_argument with the rendered diagnostics.
Formula ParseOrThrow(std::string_view text);

}  // namespace rtlplan::logic
