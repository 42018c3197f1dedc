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

namespace rtlplan::spec {

class YamlReader {
 public:
  static constexpr std::size_t kMaxBytes = std::size_t{4} << 20;  ///< 4 MiB
  static constexpr int kMaxDepth = 64;
  static constexpr std::size_t kMaxNodes = 1000000;

  YamlReader(std::string_view text, std::string_view source);

  /// The document, or nullopt when it cannot be read (the reasons are diagnostics).
  std::optional<YAML::Node> Load();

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
  SourceLocation At(std::size_t offset) const noexcept;

  std::string_view text_;
  std::string source_;
  LineIndex lines_;
  std::vector<Diagnostic> diagnostics_;
};

/// Reads a whole file of text from outside, refusing one over `max_bytes`
/// (and what is not a regular file: a directory, /dev/zero). False and a
/// diagnostic naming the file when it cannot.
bool ReadTextFile(const std::string& path, std::string& text, std::vector<Diagnostic>& diagnostics,
                  std::size_t max_bytes = YamlReader::kMaxBytes);

}  // namespace rtlplan::spec
