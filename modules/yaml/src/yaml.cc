#include "rtlplan/yaml/yaml.h"

#include <yaml-cpp/eventhandler.h>

#include "rtlplan/core/file.h"
#include "rtlplan/core/suggest.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace rtlplan::yaml {
namespace {

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

std::string Quoted(std::string_view s) {
  std::string out;
  out.reserve(s.size() + 2);
  out += '\'';
  out += s;
  out += '\'';
  return out;
}

// A decimal number as YAML writes one: [+-]digits[.digits][e[+-]digits] (or .5).
bool IsDecimal(std::string_view s) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t exp = 0;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++exp;
    if (exp == 0) return false;
  }
  return i == s.size();
}

std::string Shown(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// The unit of a number by the name of its key, for range messages: every format here
// (scenes, scenarios, specs, events) gives each of these keys one unit.
std::string_view UnitOf(std::string_view what) {
  static constexpr std::pair<std::string_view, std::string_view> kUnits[] = {
      {"t", "s"},
      {"duration", "s"},
      {"latency", "s"},
      {"debounce", "s"},
      {"leaves_after", "s"},
      {"pickup_delay", "s"},
      {"deadline", "s"},
      {"dwell", "s"},
      {"stuck", "s"},
      {"press", "m/s"},
      {"speed", "m/s"},
      {"start", "rad"},
      {"angle_tolerance", "rad"},
      {"epsilon", "m"},
      {"radius", "m"},
      {"margin", "m"},
      {"cell", "m"},
      {"pad_radius", "m"},
      {"inset", "m"},
      {"throw", "m"},
      {"within", "m"},
      {"leave", "m"},
      {"half", "m"},
      {"half_length", "m"},
      {"size", "m"},
      {"center", "m"},
      {"point", "m"},
      {"min", "m"},
      {"max", "m"},
      {"at", "m"},
      {"restock", "m"},
      {"target", "m"},
      {"offset", "m"},
      {"reach", "m"},
      {"a via point", "m"},
      {"stain", "m"},
      {"to", "m"},
      {"push", "N"},
      {"force", "N"},
      {"up", "N"},
      {"drop_force", "N"},
      {"contact_force", "N"},
      {"curvature", "1/m"},
      {"switch_rate", "1/s"},
      {"lift", "m"},
      {"sweep", "rad"},
  };
  for (const auto& [key, unit] : kUnits) {
    if (key == what) return unit;
  }
  return {};
}

// "[lo, hi] UNIT" for a range message.
std::string RangeText(std::string_view what, const std::string& lo, const std::string& hi) {
  const std::string_view unit = UnitOf(what);
  return "[" + lo + ", " + hi + "]" + (unit.empty() ? "" : " " + std::string(unit));
}

// Bytes of the UTF-8 encoding of code point cp.
int Utf8Length(unsigned long cp) { return cp < 0x80 ? 1 : cp < 0x800 ? 2 : cp < 0x10000 ? 3 : 4; }

}  // namespace

YamlReader::YamlReader(std::string_view text, std::string_view source)
    : text_(text), source_(source), lines_(text) {}

SourceLocation YamlReader::At(std::size_t offset) const noexcept { return lines_.At(offset); }

SourceLocation YamlReader::Where(const YAML::Mark& m) const noexcept {
  if (m.pos >= 0 && static_cast<std::size_t>(m.pos) <= text_.size()) {
    return At(static_cast<std::size_t>(m.pos));
  }
  SourceLocation in_override;
  if (OverrideAt(m.pos, in_override) != nullptr) return in_override;
  if (m.line < 0) return {};
  return {m.line + 1, m.column + 1};
}

const YamlOverride* YamlReader::OverrideAt(int pos, SourceLocation& where) const noexcept {
  if (pos < 0) return nullptr;
  const auto p = static_cast<std::size_t>(pos);
  for (std::size_t k = 0; k < regions_.size(); ++k) {
    const Region& r = regions_[k];
    if (p < r.begin || p > r.end) continue;
    const YamlOverride& o = overrides_[k];
    // Columns count bytes of "--set TEXT"; a byte of the wrapping (a key added on the
    // way) is placed at the start of the text.
    constexpr std::size_t kPrefix = 6;  // "--set "
    const std::size_t column =
        p >= r.value_begin ? kPrefix + o.value_offset + (p - r.value_begin) + 1 : kPrefix + 1;
    where = {1, static_cast<int>(std::min<std::size_t>(column, kPrefix + o.text.size() + 1))};
    return &o;
  }
  return nullptr;
}

void YamlReader::Add(SourceLocation where, Severity severity, std::string message, int length) {
  Diagnostic d;
  d.source = source_;
  d.location = where;
  d.severity = severity;
  d.length = std::max(1, length);
  d.message = std::move(message);
  diagnostics_.push_back(std::move(d));
}

void YamlReader::Add(const YAML::Mark& m, Severity severity, std::string message, int length) {
  SourceLocation where;
  if (const YamlOverride* o = OverrideAt(m.pos, where); o != nullptr) {
    // What only warns in a file refuses an override: a value set from outside that
    // changes nothing (a misspelt key) must not pass for one that did.
    if (severity == Severity::kWarning) {
      severity = Severity::kError;
      message += " (an override must take effect)";
    }
    Add(where, severity, std::move(message), length);
    diagnostics_.back().source = "--set " + o->text;
    return;
  }
  Add(Where(m), severity, std::move(message), length);
}
void YamlReader::Error(const YAML::Mark& m, std::string message) {
  Add(m, Severity::kError, std::move(message));
}
void YamlReader::Warning(const YAML::Mark& m, std::string message) {
  Add(m, Severity::kWarning, std::move(message));
}

// Size, control characters, nesting depth and stray flow separators, before yaml-cpp's
// recursive parser sees the text. (yaml-cpp 0.7 loops, allocating without bound, on a ','
// outside brackets at the start of a line or right after a closed [...] or {...}: a
// 4-byte file "a: b\n," took gigabytes.)
bool YamlReader::Prescan() {
  if (text_.size() > kMaxBytes) {
    Add(SourceLocation{1, 1}, Severity::kError,
        "the file has " + std::to_string(text_.size()) + " bytes; at most " +
            std::to_string(kMaxBytes) + " are read");
    return false;
  }
  int flow = 0;
  std::vector<std::size_t> indents;
  bool line_start = true;
  std::size_t indent = 0;
  char quote = 0;
  char previous = '\n';  // last non-space character outside quotes
  // A block scalar (| or >) holds the lines indented past its header line's: text.
  bool block_header = false, in_block = false;
  std::size_t block_indent = 0;
  for (std::size_t i = 0; i < text_.size(); ++i) {
    const char c = text_[i];
    const unsigned char u = static_cast<unsigned char>(c);
    if ((u < 0x20 && c != '\t' && c != '\n' && c != '\r') || u == 0x7f) {
      Add(At(i), Severity::kError,
          "control character (byte " + std::to_string(u) + ") in a YAML file");
      return false;
    }
    if (quote != 0) {
      if (quote == '"' && c == '\\') {
        ++i;
      } else if (c == quote) {
        if (quote == '\'' && i + 1 < text_.size() && text_[i + 1] == '\'') {
          ++i;
        } else {
          quote = 0;
          previous = c;
        }
      }
      if (c == '\n') line_start = true, indent = 0;
      continue;
    }
    if (c == '\n') {
      if (block_header) in_block = true;
      block_header = false;
      line_start = true;
      indent = 0;
      previous = '\n';
      continue;
    }
    if (line_start) {
      if (c == ' ') {
        ++indent;
        continue;
      }
      line_start = false;
      if (c == '\r') continue;
      if (in_block && indent > block_indent) {  // a line of the block scalar's text
        while (i + 1 < text_.size() && text_[i + 1] != '\n') ++i;
        continue;
      }
      in_block = false;
      if (c == '#') continue;
      block_indent = indent;
      // Block nesting: a stack of indentation widths, plus "- " entries on the line.
      if (flow == 0) {
        while (!indents.empty() && indents.back() > indent) indents.pop_back();
        if (indents.empty() || indents.back() < indent) indents.push_back(indent);
        std::size_t dashes = 0;
        for (std::size_t j = i; j + 1 < text_.size() && text_[j] == '-' && text_[j + 1] == ' ';) {
          ++dashes;
          j += 2;
          while (j < text_.size() && text_[j] == ' ') ++j;
        }
        if (indents.size() + dashes > static_cast<std::size_t>(kMaxDepth)) {
          Add(At(i), Severity::kError,
              "nested more than " + std::to_string(kMaxDepth) + " levels deep");
          return false;
        }
      }
    }
    if (c == '#' && (i == 0 || IsSpace(text_[i - 1]))) {
      while (i + 1 < text_.size() && text_[i + 1] != '\n') ++i;
      continue;
    }
    if ((c == '"' || c == '\'') && (previous == ':' || previous == '-' || previous == '[' ||
                                    previous == '{' || previous == ',' || previous == '?' ||
                                    previous == '\n' || previous == '!' || previous == '&')) {
      quote = c;
      continue;
    }
    // A block scalar's header: | or > (with indicators) ending the line after an indicator.
    if ((c == '|' || c == '>') && flow == 0 &&
        (previous == ':' || previous == '-' || previous == '?' || previous == '\n')) {
      std::size_t j = i + 1;
      while (j < text_.size() &&
             (text_[j] == '-' || text_[j] == '+' || (text_[j] >= '0' && text_[j] <= '9'))) {
        ++j;
      }
      while (j < text_.size() && (text_[j] == ' ' || text_[j] == '\t')) ++j;
      if (j >= text_.size() || text_[j] == '\n' || text_[j] == '\r' || text_[j] == '#') {
        block_header = true;
      }
    }
    if (c == ',' && flow == 0 && (previous == '\n' || previous == ']' || previous == '}')) {
      Add(At(i), Severity::kError,
          "',' outside brackets: YAML separates items with ',' only inside [...] or {...} "
          "(a list in block style puts each item on its own line after '- ')");
      return false;
    }
    if (c == '[' || c == '{') {
      if (++flow > kMaxDepth) {
        Add(At(i), Severity::kError,
            "nested more than " + std::to_string(kMaxDepth) + " levels deep");
        return false;
      }
    } else if ((c == ']' || c == '}') && flow > 0) {
      --flow;
    }
    if (c != ' ' && c != '\t') previous = c;
  }
  return true;
}

// Counts the nodes and checks every mapping for keys given twice.
bool YamlReader::Walk(const YAML::Node& n, std::size_t& count) {
  if (++count > kMaxNodes) {
    Error(n.Mark(), "more than " + std::to_string(kMaxNodes) +
                        " YAML nodes (aliases that expand?); this file is too big to read");
    return false;
  }
  if (n.IsMap()) {
    std::map<std::string, YAML::Mark> seen;
    for (const auto& kv : n) {
      if (!kv.first.IsScalar()) {
        Error(kv.first.Mark(), "a key must be a name, not a list or a mapping");
        continue;
      }
      const std::string key = kv.first.Scalar();
      const auto [it, fresh] = seen.emplace(key, kv.first.Mark());
      if (!fresh) {
        Add(kv.first.Mark(), Severity::kError,
            "key " + Quoted(key) + " is given twice in this mapping (first at line " +
                std::to_string(Where(it->second).line) + "); only one may be",
            static_cast<int>(key.size()));
      }
      if (!Walk(kv.second, count)) return false;
    }
  } else if (n.IsSequence()) {
    for (const auto& k : n) {
      if (!Walk(k, count)) return false;
    }
  }
  return true;
}

namespace {

// Notes where a document's first event is, and nothing else (the parser's events are
// counted, not built into nodes).
class FirstMark final : public YAML::EventHandler {
 public:
  bool seen = false;
  YAML::Mark mark = YAML::Mark::null_mark();
  void OnDocumentStart(const YAML::Mark&) override {}  // the content is what to show
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { Note(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { Note(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                const std::string&) override {
    Note(m);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    Note(m);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    Note(m);
  }
  void OnMapEnd() override {}

 private:
  void Note(const YAML::Mark& m) {
    if (!seen || (mark.pos < 0 && m.pos >= 0)) mark = m;
    seen = true;
  }
};

}  // namespace

std::optional<YAML::Node> YamlReader::Load() {
  if (!Prescan()) return std::nullopt;
  // The first document as a node; then whether anything follows it. Not YAML::LoadAll:
  // yaml-cpp 0.7's loops for ever (allocating) on a stray ',' after a quoted scalar, an
  // anchor or a tag at the top ('&a,', '"x" ,y'; its issue #1040), so the documents are
  // asked for one at a time, two at most.
  YAML::Node doc;
  bool second = false;
  YAML::Mark second_at = YAML::Mark::null_mark();
  try {
    doc = YAML::Load(std::string(text_));
    std::istringstream in{std::string(text_)};
    YAML::Parser parser(in);
    FirstMark first, next;
    if (parser.HandleNextDocument(first)) second = parser.HandleNextDocument(next);
    second_at = next.mark;
  } catch (const YAML::Exception& e) {
    // A tab that indents a line is the usual cause, and yaml-cpp does not say so.
    for (std::size_t i = 0, line_start = 0; i < text_.size(); ++i) {
      if (text_[i] == '\n') {
        line_start = i + 1;
      } else if (text_[i] == '\t') {
        if (text_.substr(line_start, i - line_start).find_first_not_of(" \t-") ==
            std::string_view::npos) {
          Add(At(i), Severity::kError,
              "a tab indents this line: YAML indents with spaces only (the parser said: " + e.msg +
                  ")");
          return std::nullopt;
        }
      } else if (text_[i] != ' ' && text_[i] != '-') {
        // past this line's indentation: skip to its end
        const std::size_t end = text_.find('\n', i);
        if (end == std::string_view::npos) break;
        i = end - 1;
      }
    }
    Error(e.mark, "YAML syntax: " + e.msg);
    return std::nullopt;
  }
  if (second) {
    // An empty document is not marked; find its '---' then.
    YAML::Mark m = second_at;
    if (m.pos < 0) {
      std::size_t at = text_.find("\n---");
      if (at == std::string_view::npos) at = text_.find("\n...");
      m.pos = at == std::string_view::npos ? 0 : static_cast<int>(at + 1);
    }
    // A second document follows a '---' (or '...') line; a stray ',' has none before it.
    const std::string_view before =
        text_.substr(0, std::min(text_.size(), static_cast<std::size_t>(std::max(0, m.pos))));
    const bool marker = before.rfind("---") != std::string_view::npos ||
                        before.rfind("...") != std::string_view::npos;
    Error(m, marker ? "a second YAML document: one file holds one (remove the '---' or split "
                      "the file)"
                    : "YAML syntax: more follows the document here (a stray ',' or a second "
                      "document)");
    return std::nullopt;
  }
  if (!doc) {
    if (overrides_.empty()) return YAML::Node();
    doc = YAML::Node(YAML::NodeType::Null);
  }
  for (std::size_t k = 0; k < overrides_.size(); ++k) {
    if (!Apply(doc, k)) return std::nullopt;
  }
  std::size_t count = 0;
  if (!Walk(doc, count) || has_errors()) return std::nullopt;
  return doc;
}

void YamlReader::SetOverrides(const std::vector<YamlOverride>& all, YamlOverride::File file) {
  overrides_.clear();
  for (const YamlOverride& o : all) {
    if (o.file == file) overrides_.push_back(o);
  }
}

const char* YamlOverride::FileName(File f) noexcept {
  switch (f) {
    case File::kScene:
      return "scene";
    case File::kSpec:
      return "spec";
    case File::kScenario:
      break;
  }
  return "scenario";
}

// Override k into the document: the value parsed from its own text, placed after the
// file's bytes (and the earlier overrides') so that its marks say where they came from.
bool YamlReader::Apply(YAML::Node& doc, std::size_t k) {
  const YamlOverride& o = overrides_[k];
  const std::size_t begin = regions_.empty() ? text_.size() + 1 : regions_.back().end + 1;
  auto fail = [&](std::size_t column_in_text, std::string message) {
    Add(SourceLocation{1, static_cast<int>(6 + column_in_text + 1)}, Severity::kError,
        std::move(message));
    diagnostics_.back().source = "--set " + o.text;
    return false;
  };
  const std::string where_in =
      std::string(" in the ") + YamlOverride::FileName(o.file) + " file (" + source_ + ")";
  // How far the path exists.
  YAML::Node cur;
  cur.reset(doc);
  std::size_t j = 0;
  std::string so_far;
  for (; j < o.path.size(); ++j) {
    const std::string& c = o.path[j];
    if (cur.IsSequence()) {
      std::size_t index = 0;
      const auto [end, ec] = std::from_chars(c.data(), c.data() + c.size(), index);
      if (ec != std::errc() || end != c.data() + c.size()) {
        return fail(0, "'" + so_far + "' is a list" + where_in + ": '" + c +
                           "' must be an index (0, 1, ...)");
      }
      if (index >= cur.size()) {
        return fail(0, "'" + so_far + "' is a list of " + std::to_string(cur.size()) + " items" +
                           where_in + ": index " + c + " is not in it");
      }
      if (j + 1 == o.path.size()) break;
      YAML::Node next = cur[index];
      cur.reset(next);
    } else if (cur.IsMap()) {
      const YAML::Node& view = cur;
      if (!view[c]) break;  // to be added from here
      if (j + 1 == o.path.size()) break;
      YAML::Node next = cur[c];
      cur.reset(next);
    } else if (cur.IsNull()) {
      break;  // an empty value: a mapping from here
    } else {
      return fail(0, "'" + so_far + "' is a single value" + where_in +
                         ", not a mapping or a list: it has no '" + c + "'");
    }
    so_far += (so_far.empty() ? "" : ".") + c;
  }
  // The value with the keys still to add around it: {c_j: {c_j+1: VALUE}} (j < last).
  std::string prefix, suffix;
  const YAML::Node& view = cur;
  const bool add_keys = !cur.IsSequence() && (cur.IsNull() || !view[o.path[j]]);
  if (add_keys) {
    for (std::size_t i = j; i < o.path.size(); ++i) {
      prefix += "{\"" + o.path[i] + "\": ";
      suffix += "}";
    }
  }
  const std::string padded = std::string(begin, '\n') + prefix + o.value + suffix;
  YAML::Node value;
  try {
    value = YAML::Load(padded);
  } catch (const YAML::Exception& e) {
    const std::size_t at =
        e.mark.pos >= 0 && static_cast<std::size_t>(e.mark.pos) >= begin + prefix.size()
            ? static_cast<std::size_t>(e.mark.pos) - begin - prefix.size()
            : 0;
    return fail(o.value_offset + std::min(at, o.value.size()), "YAML syntax: " + e.msg);
  }
  regions_.push_back(Region{begin, begin + prefix.size(), padded.size()});
  if (!add_keys) {
    if (cur.IsSequence()) {
      std::size_t index = 0;
      std::from_chars(o.path[j].data(), o.path[j].data() + o.path[j].size(), index);
      cur[index] = value;
    } else {
      cur[o.path[j]] = value;
    }
  } else if (cur.IsNull()) {
    cur = value;  // the empty value becomes the mapping (cur refers into the document)
  } else {
    for (const auto& kv : value) cur.force_insert(kv.first, kv.second);
  }
  return true;
}

std::optional<std::string> YamlReader::String(const YAML::Node& n, std::string_view what) {
  if (!n.IsScalar()) {
    Error(n.Mark(), Quoted(what) + " must be a single value, not a list or a mapping");
    return std::nullopt;
  }
  return n.Scalar();
}

std::optional<std::string> YamlReader::Name(const YAML::Node& n, std::string_view what) {
  std::optional<std::string> s = String(n, what);
  if (s && s->find_first_not_of(" \t") == std::string::npos) {
    Error(n.Mark(), "empty name: " + Quoted(what) + " must name something");
    return std::nullopt;
  }
  return s;
}

std::optional<double> YamlReader::Number(const YAML::Node& n, std::string_view what, double lo,
                                         double hi) {
  if (!n.IsScalar() || !IsDecimal(n.Scalar())) {
    Error(n.Mark(), Quoted(what) + " must be a number" +
                        (n.IsScalar() ? " (got " + Quoted(n.Scalar()) + ")" : std::string()));
    return std::nullopt;
  }
  const double v = std::strtod(n.Scalar().c_str(), nullptr);
  if (!std::isfinite(v) || v < lo || v > hi) {
    Error(n.Mark(), Quoted(what) + " must lie in " + RangeText(what, Shown(lo), Shown(hi)) +
                        " (got " + n.Scalar() + ")");
    return std::nullopt;
  }
  return v;
}

std::optional<std::int64_t> YamlReader::Integer(const YAML::Node& n, std::string_view what,
                                                std::int64_t lo, std::int64_t hi) {
  std::int64_t v = 0;
  if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    const char* begin = s.data() + (!s.empty() && s[0] == '+' ? 1 : 0);
    const auto [end, ec] = std::from_chars(begin, s.data() + s.size(), v);
    if (ec == std::errc() && end == s.data() + s.size() && begin != end) {
      if (v >= lo && v <= hi) return v;
      Error(n.Mark(), Quoted(what) + " must lie in [" + std::to_string(lo) + ", " +
                          std::to_string(hi) + "] (got " + s + ")");
      return std::nullopt;
    }
    if (ec == std::errc::result_out_of_range) {
      Error(n.Mark(), Quoted(what) + " must lie in [" + std::to_string(lo) + ", " +
                          std::to_string(hi) + "] (got " + s + ")");
      return std::nullopt;
    }
  }
  Error(n.Mark(), Quoted(what) + " must be a whole number" +
                      (n.IsScalar() ? " (got " + Quoted(n.Scalar()) + ")" : std::string()));
  return std::nullopt;
}

std::optional<bool> YamlReader::Bool(const YAML::Node& n, std::string_view what) {
  bool v = false;
  if (n.IsScalar() && YAML::convert<bool>::decode(n, v)) return v;
  Error(n.Mark(), Quoted(what) + " must be true or false" +
                      (n.IsScalar() ? " (got " + Quoted(n.Scalar()) + ")" : std::string()));
  return std::nullopt;
}

std::optional<std::vector<double>> YamlReader::Numbers(const YAML::Node& n, std::string_view what,
                                                       std::size_t size, double lo, double hi) {
  if (!n.IsSequence() || n.size() != size) {
    Error(n.Mark(), Quoted(what) + " must be a list of " + std::to_string(size) + " numbers");
    return std::nullopt;
  }
  std::vector<double> out;
  bool ok = true;
  for (const auto& k : n) {
    const std::optional<double> v = Number(k, what, lo, hi);
    ok = ok && v.has_value();
    out.push_back(v.value_or(0.0));
  }
  if (!ok) return std::nullopt;
  return out;
}

std::string YamlReader::Key(const YAML::Node& key) {
  if (!key.IsScalar()) return {};
  return key.Scalar();
}

void YamlReader::CheckKeys(const YAML::Node& map, std::initializer_list<std::string_view> known,
                           std::string_view context, Severity severity) {
  if (!map.IsMap()) return;
  for (const auto& kv : map) {
    const std::string key = Key(kv.first);
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    std::string list;
    std::vector<std::string> names;
    for (const std::string_view k : known) {
      list += (list.empty() ? "" : ", ") + std::string(k);
      names.emplace_back(k);
    }
    Add(kv.first.Mark(), severity,
        "unknown key " + Quoted(key) + " in " + std::string(context) + " (expected " + list + ")" +
            DidYouMean(key, names),
        static_cast<int>(std::max<std::size_t>(1, key.size())));
  }
}

// Aligns the value with the raw text from the scalar's mark: every non-space byte
// of the value is found in the text (directly, or as the escape or doubled quote
// that stands for it); spaces of the value sit where the text is.
YamlReader::LocatedText YamlReader::Located(const YAML::Node& n) const {
  LocatedText out;
  out.text = n.IsScalar() ? n.Scalar() : std::string();
  const SourceLocation fallback = Where(n.Mark());
  out.map.assign(out.text.size() + 1, fallback);
  const YAML::Mark m = n.Mark();
  if (m.pos < 0 || static_cast<std::size_t>(m.pos) >= text_.size()) return out;
  std::size_t i = static_cast<std::size_t>(m.pos);
  const std::size_t size = text_.size();
  // Skip properties: a tag (!!str) and an anchor (&a).
  while (i < size && (text_[i] == '!' || text_[i] == '&')) {
    while (i < size && !IsSpace(text_[i])) ++i;
    while (i < size && (text_[i] == ' ' || text_[i] == '\t')) ++i;
  }
  char quote = 0;
  if (i < size && (text_[i] == '"' || text_[i] == '\'')) {
    quote = text_[i++];
  } else if (i < size && (text_[i] == '|' || text_[i] == '>')) {
    while (i < size && text_[i] != '\n') ++i;  // the indicator line (and a comment)
  }
  std::vector<SourceLocation> map(out.text.size() + 1, fallback);
  for (std::size_t j = 0; j < out.text.size(); ++j) {
    const char c = out.text[j];
    if (IsSpace(c)) {
      if (quote == '"' && i + 1 < size && text_[i] == '\\' &&
          (text_[i + 1] == 't' || text_[i + 1] == 'n' || text_[i + 1] == 'r')) {
        map[j] = At(i);
        i += 2;
      } else {
        map[j] = At(i);
      }
      continue;
    }
    // Skip what stands for no byte here: spaces, line breaks, line continuations.
    while (i < size) {
      if (IsSpace(text_[i])) {
        ++i;
      } else if (quote == '"' && text_[i] == '\\' && i + 1 < size &&
                 (text_[i + 1] == '\n' || text_[i + 1] == '\r' || text_[i + 1] == 't' ||
                  text_[i + 1] == 'n' || text_[i + 1] == 'r')) {
        i += 2;
      } else {
        break;
      }
    }
    if (i >= size) return out;
    if (quote == '"' && text_[i] == '\\' && i + 1 < size) {
      // An escape: one byte of the value, or the UTF-8 bytes of a code point.
      const char x = text_[i + 1];
      std::size_t raw = 2;
      int bytes = 1;
      if (x == 'x' || x == 'u' || x == 'U') {
        const std::size_t hex = x == 'x' ? 2 : x == 'u' ? 4 : 8;
        if (i + 2 + hex > size) return out;
        const unsigned long cp =
            std::strtoul(std::string(text_.substr(i + 2, hex)).c_str(), nullptr, 16);
        raw += hex;
        bytes = Utf8Length(cp);
      } else if (x == 'N' || x == '_') {
        bytes = 2;
      } else if (x == 'L' || x == 'P') {
        bytes = 3;
      } else if (x != c) {
        const bool simple = (x == '0' && c == '\0') || (x == 'a' && c == '\a') ||
                            (x == 'b' && c == '\b') || (x == 'e' && c == '\x1b') ||
                            (x == 'f' && c == '\f') || (x == 'v' && c == '\v');
        if (!simple) return out;
      }
      for (int b = 0; b < bytes && j < out.text.size(); ++b, ++j) map[j] = At(i);
      --j;
      i += raw;
      continue;
    }
    if (quote == '\'' && c == '\'') {
      if (i + 1 < size && text_[i] == '\'' && text_[i + 1] == '\'') {
        map[j] = At(i);
        i += 2;
        continue;
      }
      return out;
    }
    if (text_[i] != c) return out;
    map[j] = At(i);
    ++i;
  }
  map[out.text.size()] = At(i);
  out.map = std::move(map);
  return out;
}

bool ReadTextFile(const std::string& path, std::string& text, std::vector<Diagnostic>& diagnostics,
                  std::size_t max_bytes) {
  return ReadFileBounded(path, max_bytes, text, diagnostics);
}

std::optional<YamlOverride> ParseOverride(std::string_view text,
                                          std::vector<Diagnostic>& diagnostics) {
  const std::string shown(text.substr(0, std::min<std::size_t>(text.size(), 200)));
  auto fail = [&](std::size_t column, std::string message) {
    Diagnostic d;
    d.source = "--set " + shown;
    d.location = {1, static_cast<int>(6 + std::min(column, shown.size()) + 1)};
    d.message = std::move(message);
    diagnostics.push_back(std::move(d));
    return std::nullopt;
  };
  if (text.size() > YamlOverride::kMaxBytes)
    return fail(0, "an override has at most " + std::to_string(YamlOverride::kMaxBytes) +
                       " bytes (this one " + std::to_string(text.size()) + ")");
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7f)
      return fail(i, "an override is one line of text: no newline, tab or control character");
  }
  const std::size_t eq = text.find('=');
  if (eq == std::string_view::npos)
    return fail(text.size(),
                "an override is KEY.PATH=VALUE (e.g. random.push=3, "
                "scene:observations.stain.latency=0.1)");
  YamlOverride o;
  o.text = std::string(text);
  std::string_view key = text.substr(0, eq);
  std::size_t at = 0;
  if (key.starts_with("scene:")) {
    o.file = YamlOverride::File::kScene;
    at = 6;
  } else if (key.starts_with("spec:")) {
    o.file = YamlOverride::File::kSpec;
    at = 5;
  } else if (key.starts_with("scenario:")) {
    at = 9;
  }
  std::size_t start = at;
  for (std::size_t i = at; i <= key.size(); ++i) {
    if (i < key.size() && key[i] != '.') {
      const char c = key[i];
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '/'))
        return fail(i, std::string("a key of an override is letters, digits and _-/ (got '") + c +
                           "'; a file other than the scenario is named first: scene:..., "
                           "spec:...)");
      continue;
    }
    if (i == start) return fail(i, "an empty key in the override's path");
    o.path.emplace_back(key.substr(start, i - start));
    start = i + 1;
  }
  if (o.path.size() > YamlOverride::kMaxDepth)
    return fail(
        at, "an override's path has at most " + std::to_string(YamlOverride::kMaxDepth) + " keys");
  o.value = std::string(text.substr(eq + 1));
  o.value_offset = eq + 1;
  std::size_t first = 0;
  while (first < o.value.size() && o.value[first] == ' ') ++first;
  if (first == o.value.size()) return fail(eq + 1, "the override gives no value after '='");
  return o;
}

}  // namespace rtlplan::yaml
