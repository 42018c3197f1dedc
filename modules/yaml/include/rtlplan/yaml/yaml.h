#pragma once
/// @file
/// Reading YAML from outside (specs, timelines, scenarios, scenes): one reader per
/// file that loads exactly one document and collects located diagnostics, never
/// throwing and never guessing.
///
/// On top of yaml-cpp it refuses what yaml-cpp would silently accept or crash on:
/// a file over `kMaxBytes`, nesting deeper than `kMaxDepth` (yaml-cpp's parser is
/// recursive), more than `kMaxNodes` nodes (aliases that expand), a second
/// document, a key given twice in one mapping (yaml-cpp keeps both; the last one
/// would win), control characters. Its typed reads check what they read: a number
/// is finite and within the bounds the caller gives, an integer is whole, a list
/// has the length asked for; each mismatch is an error with line and column.
///
/// `Located` gives a scalar's value with the file place of each of its bytes, so
/// that errors inside a formula written as a plain, quoted (with escapes), folded
/// or literal YAML scalar point into the file.
///
/// Allocates: yes.  Throws: only std::bad_alloc.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rtlplan/core/diagnostic.h"

namespace rtlplan::yaml {

/// A value set from outside the file it lands in (`rtlplan run --set`, a sweep's axis):
/// `[scene:|spec:]KEY.KEY.INDEX...=VALUE`, the value in YAML's flow form (30, 0.1,
/// [0, -35, 0], left). It replaces the value at that key path, or adds the key (and the
/// mappings on the way) when the file has none; a list index must exist. The file then
/// reads as if it were written so: every check applies, and a mistake in the value is
/// placed in the override's text (source "--set TEXT", column of the byte).
struct YamlOverride {
  enum class File : std::uint8_t { kScenario, kScene, kSpec };
  static constexpr std::size_t kMaxBytes = 4096;  ///< of the whole text
  static constexpr std::size_t kMaxDepth = 16;    ///< keys in the path
  static constexpr std::size_t kMaxCount = 64;    ///< overrides of one run
  File file = File::kScenario;
  std::vector<std::string> path;  ///< keys (or list indices), outermost first
  std::string value;              ///< YAML text
  std::string text;               ///< as written: "scene:random.push.force=[10, 30]"
  std::size_t value_offset = 0;   ///< where `value` starts in `text`

  /// "scene", "spec" or "scenario".
  static const char* FileName(File f) noexcept;
};

/// Parses "[scene:|spec:]PATH=VALUE"; nullopt and an error (source "--set TEXT") when
/// malformed: no '=', an empty key, a key of other than letters, digits and _-/, a
/// newline or control character, more than kMaxBytes or kMaxDepth.
std::optional<YamlOverride> ParseOverride(std::string_view text,
                                          std::vector<Diagnostic>& diagnostics);

class YamlReader {
 public:
  static constexpr std::size_t kMaxBytes = std::size_t{4} << 20;  ///< 4 MiB
  static constexpr int kMaxDepth = 64;
  static constexpr std::size_t kMaxNodes = 1000000;

  YamlReader(std::string_view text, std::string_view source);

  /// The document, or nullopt when it cannot be read (the reasons are diagnostics).
  /// The overrides set for this reader are applied to it first.
  std::optional<YAML::Node> Load();
  /// The overrides of `file` among `all` apply to the document Load reads.
  void SetOverrides(const std::vector<YamlOverride>& all, YamlOverride::File file);

  SourceLocation Where(const YAML::Mark& mark) const noexcept;
  void Error(const YAML::Mark& mark, std::string message);
  void Warning(const YAML::Mark& mark, std::string message);
  void Add(const YAML::Mark& mark, Severity severity, std::string message, int length = 1);
  /// A diagnostic placed with a location directly.
  void Add(SourceLocation where, Severity severity, std::string message, int length = 1);

  /// A scalar as text; nullopt (and an error naming `what`) for a list or mapping.
  std::optional<std::string> String(const YAML::Node& n, std::string_view what);
  /// A scalar naming something (a behaviour, a target, a body): not empty nor blank;
  /// nullopt and an error naming `what` otherwise.
  std::optional<std::string> Name(const YAML::Node& n, std::string_view what);
  /// A finite decimal number in [lo, hi]; nullopt and an error otherwise.
  std::optional<double> Number(const YAML::Node& n, std::string_view what, double lo, double hi);
  /// A whole number in [lo, hi].
  std::optional<std::int64_t> Integer(const YAML::Node& n, std::string_view what, std::int64_t lo,
                                      std::int64_t hi);
  /// true or false (yaml's yes/no/on/off too).
  std::optional<bool> Bool(const YAML::Node& n, std::string_view what);
  /// A list of exactly `size` numbers, each in [lo, hi].
  std::optional<std::vector<double>> Numbers(const YAML::Node& n, std::string_view what,
                                             std::size_t size, double lo, double hi);
  /// The key of a mapping entry as text ("" and an error when it is not a scalar).
  std::string Key(const YAML::Node& key);
  /// Warns (or errs) on keys of mapping `map` that are not in `known`.
  void CheckKeys(const YAML::Node& map, std::initializer_list<std::string_view> known,
                 std::string_view context, Severity severity = Severity::kError);

  /// A scalar's value and, for each of its bytes and one past the end, its place in
  /// the file. When the raw text cannot be aligned with the value (an exotic
  /// escape), every byte is placed at the scalar's start.
  struct LocatedText {
    std::string text;
    std::vector<SourceLocation> map;
  };
  LocatedText Located(const YAML::Node& scalar) const;

  std::vector<Diagnostic>& diagnostics() noexcept { return diagnostics_; }
  std::vector<Diagnostic> TakeDiagnostics() noexcept { return std::move(diagnostics_); }
  bool has_errors() const noexcept { return HasErrors(diagnostics_); }
  std::string_view text() const noexcept { return text_; }
  const std::string& source() const noexcept { return source_; }

 private:
  bool Prescan();
  bool Walk(const YAML::Node& n, std::size_t& count);
  bool Apply(YAML::Node& doc, std::size_t k);
  SourceLocation At(std::size_t offset) const noexcept;
  // The override whose padded text holds byte `pos` of a mark (nullptr: the file's own).
  const YamlOverride* OverrideAt(int pos, SourceLocation& where) const noexcept;

  struct Region {
    std::size_t begin = 0, value_begin = 0, end = 0;  // in mark positions
  };

  std::string_view text_;
  std::string source_;
  LineIndex lines_;
  std::vector<Diagnostic> diagnostics_;
  std::vector<YamlOverride> overrides_;
  std::vector<Region> regions_;  // one per override applied
};

/// Reads a whole file of text from outside, refusing one over `max_bytes`
/// (and what is not a regular file: a directory, /dev/zero). False and a
/// diagnostic naming the file when it cannot.
bool ReadTextFile(const std::string& path, std::string& text, std::vector<Diagnostic>& diagnostics,
                  std::size_t max_bytes = YamlReader::kMaxBytes);

}  // namespace rtlplan::yaml
