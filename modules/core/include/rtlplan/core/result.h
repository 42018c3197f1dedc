#pragma once
/// @file
/// `Result<T>`: the answer of a function that reads text from outside: a value
/// when it could build one, plus every diagnostic it found (docs/style.md §2).
///
/// A result can hold a value and warnings at once; `ok()` means "a value and
/// no errors". Parsers that recover may also return a best-effort value next
/// to errors; callers must check `ok()` before trusting it.
///
/// Allocates: as T and the diagnostics do.  Throws: `value()` on a missing value.

#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "rtlplan/core/diagnostic.h"

namespace rtlplan {

template <class T>
class Result {
 public:
  Result() = default;
  Result(T value, std::vector<Diagnostic> diagnostics = {})
      : value_(std::move(value)), diagnostics_(std::move(diagnostics)) {}
  static Result Failure(std::vector<Diagnostic> diagnostics) {
    Result r;
    r.diagnostics_ = std::move(diagnostics);
    return r;
  }

  bool ok() const noexcept { return value_.has_value() && !HasErrors(diagnostics_); }
  bool has_value() const noexcept { return value_.has_value(); }
  const std::vector<Diagnostic>& diagnostics() const noexcept { return diagnostics_; }
  std::vector<Diagnostic>& diagnostics() noexcept { return diagnostics_; }

  /// @throws std::logic_error when there is no value.
  const T& value() const& {
    if (!value_) throw std::logic_error("Result: no value (check ok() first)");
    return *value_;
  }
  T&& value() && {
    if (!value_) throw std::logic_error("Result: no value (check ok() first)");
    return std::move(*value_);
  }

 private:
  std::optional<T> value_;
  std::vector<Diagnostic> diagnostics_;
};

}  // namespace rtlplan
