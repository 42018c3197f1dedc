#include "rtlplan/core/diagnostic.h"

#include <map>

#include "rtlplan/core/file.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "rtlplan/core/error.h"

namespace rtlplan {

bool HasErrors(const std::vector<Diagnostic>& diagnostics) noexcept {
  return std::any_of(diagnostics.begin(), diagnostics.end(),
                     [](const Diagnostic& d) { return d.severity == Severity::kError; });
}

std::string_view SeverityName(Severity severity) noexcept {
  switch (severity) {
    case Severity::kNote:
      return "note";
    case Severity::kWarning:
      return "warning";
    case Severity::kError:
      return "error";
  }
  return "error";
}

std::string_view SourceLine(std::string_view text, int line) noexcept {
  if (line < 1) return {};
  std::size_t begin = 0;
  for (int l = 1; l < line; ++l) {
    const std::size_t nl = text.find('\n', begin);
    if (nl == std::string_view::npos) return {};
    begin = nl + 1;
  }
  std::size_t end = text.find('\n', begin);
  if (end == std::string_view::npos) end = text.size();
  std::string_view result = text.substr(begin, end - begin);
  if (!result.empty() && result.back() == '\r') result.remove_suffix(1);
  return result;
}

SourceLocation LocationOf(std::string_view text, std::size_t offset) noexcept {
  SourceLocation loc{1, 1};
  offset = std::min(offset, text.size());
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++loc.line;
      loc.column = 1;
    } else {
      ++loc.column;
    }
  }
  return loc;
}

LineIndex::LineIndex(std::string_view text) : text_(text) {
  starts_.push_back(0);
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') starts_.push_back(i + 1);
  }
}

SourceLocation LineIndex::At(std::size_t offset) const noexcept {
  offset = std::min(offset, text_.size());
  const auto it = std::upper_bound(starts_.begin(), starts_.end(), offset);
  const std::size_t line = static_cast<std::size_t>(it - starts_.begin());  // >= 1
  return {static_cast<int>(line), static_cast<int>(offset - starts_[line - 1]) + 1};
}

namespace {

// Moves `i` back to the start of the UTF-8 character it falls in.
std::size_t CharStart(std::string_view s, std::size_t i) {
  while (i > 0 && i < s.size() && (static_cast<unsigned char>(s[i]) & 0xC0) == 0x80) --i;
  return i;
}

}  // namespace

std::string Render(const Diagnostic& d, std::string_view text) {
  std::string out = d.source.empty() ? std::string("<input>") : d.source;
  if (d.location.line > 0) {
    out += ':' + std::to_string(d.location.line);
    if (d.location.column > 0) out += ':' + std::to_string(d.location.column);
  }
  out += ": ";
  out += SeverityName(d.severity);
  out += ": ";
  out += d.message;
  out += '\n';

  // The source line, with tabs kept so that the caret line lines up.
  const std::string_view whole = SourceLine(text, d.location.line);
  if (d.location.line < 1 || d.location.column < 1) return out;
  if (whole.empty() && text.empty()) return out;
  // A long line: the part around the caret (a 300 KB line repeated per diagnostic would
  // bury the messages), cut at character boundaries.
  std::string_view line = whole;
  std::size_t shift = 0;  // columns the shown text starts after, less the "..." shown
  std::string head, tail;
  std::size_t caret = static_cast<std::size_t>(d.location.column) - 1;
  if (whole.size() > kMaxShownLine) {
    const std::size_t keep = kMaxShownLine - 40;
    std::size_t begin = caret > keep / 2 ? caret - keep / 2 : 0;
    begin = CharStart(whole, std::min(begin, whole.size()));
    std::size_t end = CharStart(whole, std::min(whole.size(), begin + keep));
    if (end < begin + keep && end < whole.size()) end = std::min(whole.size(), begin + keep);
    line = whole.substr(begin, end - begin);
    if (begin > 0) head = "...";
    if (end < whole.size()) tail = "...";
    shift = begin;
  }
  out += "  ";
  out += head;
  out += line;
  out += tail;
  out += '\n';
  if (caret < shift) caret = shift;
  caret = caret - shift + head.size();
  const std::size_t width =
      std::max<std::size_t>(head.size() + line.size() + tail.size() + 1, caret + 1);
  std::string marks(width, ' ');
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '\t') marks[head.size() + i] = '\t';
  }
  if (d.related.line == d.location.line && d.related.column >= 1) {
    const std::size_t r = static_cast<std::size_t>(d.related.column) - 1;
    if (r >= shift && r - shift + head.size() < width) marks[r - shift + head.size()] = '~';
  }
  const std::size_t first = caret;
  const std::size_t length = std::max(1, d.length);
  for (std::size_t i = first; i < first + length && i < width; ++i) {
    marks[i] = i == first ? '^' : '~';
  }
  while (!marks.empty() && (marks.back() == ' ' || marks.back() == '\t')) marks.pop_back();
  out += "  ";
  out += marks;
  out += '\n';
  return out;
}

namespace {

// What follows the first kMaxRendered diagnostics: how many more there were.
std::string More(std::size_t total) {
  return total > kMaxRendered
             ? "(and " + std::to_string(total - kMaxRendered) + " more diagnostics, not shown)\n"
             : std::string();
}

}  // namespace

std::string Render(const std::vector<Diagnostic>& diagnostics, std::string_view text) {
  std::string out;
  for (std::size_t i = 0; i < diagnostics.size() && i < kMaxRendered; ++i)
    out += Render(diagnostics[i], text);
  return out + More(diagnostics.size());
}

namespace detail {

void DemandFailed(const char* condition, const char* file, int line) noexcept {
  std::fprintf(stderr, "rtlplan: invariant '%s' violated at %s:%d\n", condition, file, line);
  std::abort();
}

}  // namespace detail
std::string RenderFromFiles(const std::vector<Diagnostic>& diagnostics) {
  std::map<std::string, std::string> texts;
  std::string out;
  for (std::size_t i = 0; i < diagnostics.size() && i < kMaxRendered; ++i) {
    const Diagnostic& d = diagnostics[i];
    auto it = texts.find(d.source);
    if (it == texts.end()) {
      std::string text;
      std::vector<Diagnostic> ignored;
      if (d.location.line <= 0 || !ReadFileBounded(d.source, std::size_t{4} << 20, text, ignored)) {
        text.clear();
      }
      it = texts.emplace(d.source, std::move(text)).first;
    }
    out += Render(d, it->second);
  }
  return out + More(diagnostics.size());
}

}  // namespace rtlplan
