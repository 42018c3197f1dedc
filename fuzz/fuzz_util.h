#pragma once
// Shared checks of the fuzz targets: a failure must come with an error diagnostic
// that names the source and, when it has a place, a place inside the input.
#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "rtlplan/core/diagnostic.h"

namespace rtlplan::fuzz {

[[noreturn]] inline void Fail(const char* target, const char* what, std::string_view input) {
  std::fprintf(stderr, "%s: %s for input (%zu bytes): %.*s\n", target, what, input.size(),
               static_cast<int>(input.size() > 400 ? 400 : input.size()), input.data());
  std::abort();
}

// Every diagnostic names `source` and lies within `text` (or has no place).
inline void CheckDiagnostics(const char* target, const std::vector<Diagnostic>& diagnostics,
                             bool ok, std::string_view source, std::string_view text) {
  if (!ok && !HasErrors(diagnostics)) Fail(target, "failure without an error", text);
  int lines = 1;
  for (const char c : text) lines += c == '\n';
  for (const Diagnostic& d : diagnostics) {
    if (d.source.find(source) == std::string::npos) Fail(target, "a diagnostic names another source", text);
    if (d.location.line < 0 || d.location.line > lines + 1) Fail(target, "a diagnostic outside the input", text);
    if (d.message.empty()) Fail(target, "a diagnostic without a message", text);
  }
  (void)Render(diagnostics, text);
}

}  // namespace rtlplan::fuzz
