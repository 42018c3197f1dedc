#pragma once
/// @file
/// Parser for LTL in Spot's syntax, which users of this field already write.
///
/// Tokens follow Spot's lexical rules exactly (see `Lex` below): `GFa` is
/// `G(F(a))` and `Fp0` is `F(p0)`, but `X0` and `F1` are propositions (write
/// `X 0` for X false); quote a proposition whose name starts with F, G or X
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
/// Nesting deeper than `max_depth` (parentheses, unary operators, chains of
/// right-associative operators) is refused with an error before it recurses, so
/// hostile input cannot exhaust the stack; the work is linear in the text.
///
/// Allocates: yes.  Throws: only std::bad_alloc.

#include <cstdint>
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
  /// When set: the file place of each byte of the text and of its end (size + 1
  /// entries), for formulas decoded from a quoted or multi-line YAML scalar;
  /// first_line and first_column are then ignored.
  const std::vector<SourceLocation>* source_map = nullptr;
};

/// One token as the parser reads it (Spot's lexical rules, see below).
struct Lexeme {
  enum class Kind : std::uint8_t {
    kEnd, kLParen, kRParen, kTrue, kFalse, kAp, kNot, kX, kF, kG, kAnd, kOr, kImplies, kEquiv,
    kXor, kU, kR, kW, kM,
    kError,  ///< a byte sequence no rule reads (reported as a diagnostic by Parse)
  };
  Kind kind = Kind::kEnd;
  std::size_t offset = 0;  ///< byte offset in the text
  std::size_t length = 0;  ///< bytes
  std::string text;        ///< the proposition's name for kAp; the spelling otherwise
};

/// The tokens of `text`, ending with kEnd, read with Spot's lexical rules:
/// - an atomic proposition is `[a-zA-EH-WYZ_.][a-zA-Z0-9_.]*`, or F, G or X
///   followed by a digit and more name characters (`X0`, `F1a` are propositions,
///   `X 0` is X false), or any text in double quotes (a backslash takes the next
///   byte literally); right after a proposition or ')', a name cannot start with
///   M, R, U, V or W, nor continue with F, G or X as its second character (so
///   `a Ub` is `a U b`);
/// - `1`, `0` and true/false in any case are the constants; `xor`, `U`, `R`, `V`,
///   `W`, `M` are operators when they stand alone; a longer name wins (`trueish`);
/// - F, G, X not followed by a digit are operators, so `GFa` is G F a;
/// - the spellings `! ~ ¬`, `& && /\ ∧ ∩`, `| || \/ + ∨ ∪`, `^ xor ⊕`,
///   `-> --> => → ⟶ ⇒ ⟹`, `<-> <--> <=> ↔ ⇔`, `[] □ ◻ ⬜` (G), `<> ◇ ⋄ ♢` (F),
///   `() ○ ◯` (X); ⊤ and ⊥ (what `--syntax unicode` prints) are read as 1 and 0;
/// - white space separates tokens; `/* ... */` comments nest.
std::vector<Lexeme> Lex(std::string_view text);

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
