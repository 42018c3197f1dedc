#pragma once
/// @file
/// Diagnostics for text that comes from outside (specs, formulas, scenario
/// files, dashboard requests): every problem found, each with its place.
///
/// Parsers never throw and never print. They return a list of `Diagnostic`s,
/// and the caller renders them, for example with `Render`, which prints the
/// offending source line with a caret under the column (docs/style.md §2):
///
///     <spec>:1:37: error: expected ')' to close the '(' at column 21
///       G (hot -> stir) & G (!hot -> F press
///                           ~               ^
///
/// Lines and columns are 1-based; columns count bytes of the line.
/// Allocates: yes (strings).  Throws: no, except std::bad_alloc.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace rtlplan {

enum class Severity : std::uint8_t { kNote, kWarning, kError };

/// A 1-based place in a source text; line 0 means "no place".
struct SourceLocation {
  int line = 0;    ///< 1-based line, 0 if unknown
  int column = 0;  ///< 1-based byte column, 0 if unknown
  friend bool operator==(const SourceLocation&, const SourceLocation&) = default;
};

/// One problem found in a text from outside.
struct Diagnostic {
  std::string source;       ///< file name or a tag such as "<formula>"
  SourceLocation location;  ///< where the problem is
  int length = 1;           ///< bytes to underline from `location` (>= 1)
  Severity severity = Severity::kError;
  std::string message;     ///< one sentence, lower case, no final period
  SourceLocation related;  ///< optional second place (e.g. the unclosed '('), marked '~'
};

/// True when any diagnostic is an error (warnings and notes are not).
bool HasErrors(const std::vector<Diagnostic>& diagnostics) noexcept;

/// "error", "warning" or "note".
std::string_view SeverityName(Severity severity) noexcept;

/// Renders one diagnostic as "source:line:col: severity: message", followed,
/// when `text` holds the source, by the offending line and a caret line. A line longer
/// than kMaxShownLine bytes is shown as the part around the caret, "..." either side.
std::string Render(const Diagnostic& diagnostic, std::string_view text);

/// The longest source line Render shows whole.
inline constexpr std::size_t kMaxShownLine = 160;

/// Rendering a list shows at most this many diagnostics, then how many more there were
/// (a file with thousands of mistakes gets a readable answer, in linear time).
inline constexpr std::size_t kMaxRendered = 100;

/// Renders the diagnostics in order (the first kMaxRendered), each ending with a newline.
std::string Render(const std::vector<Diagnostic>& diagnostics, std::string_view text);

/// Renders every diagnostic, each with the offending line read from the file its
/// `source` names (when that is a readable file of at most 4 MiB): for diagnostics
/// that point into several files (a scenario and its spec).
std::string RenderFromFiles(const std::vector<Diagnostic>& diagnostics);

/// Returns the 1-based line `line` of `text` without its newline ("" if absent).
std::string_view SourceLine(std::string_view text, int line) noexcept;

/// Converts a byte offset in `text` to a 1-based line and column. O(offset): a reader that
/// places many diagnostics uses a LineIndex.
SourceLocation LocationOf(std::string_view text, std::size_t offset) noexcept;

/// Byte offsets to lines and columns in O(log lines) each, for readers that may report a
/// diagnostic per token of a long text. Keeps a view of `text`.
class LineIndex {
 public:
  explicit LineIndex(std::string_view text);
  SourceLocation At(std::size_t offset) const noexcept;

 private:
  std::string_view text_;
  std::vector<std::size_t> starts_;  // offset of each line's first byte
};

}  // namespace rtlplan
