#pragma once
/// @file
/// Checks for the three error situations of docs/style.md §2.
///
/// - `RTLPLAN_THROW_UNLESS(cond, values...)`: bad arguments at setup. Throws
///   `std::invalid_argument` whose message names the function, the condition
///   and the offending values: "ClfCbfQp: condition 'lambda > 0' failed (lambda = -1)".
/// - `RTLPLAN_DEMAND(cond)`: invariants whose violation makes going on unsafe.
///   On in every build; prints the condition and aborts.
/// - `RTLPLAN_DASSERT(cond)`: costly checks, compiled out when NDEBUG is set.
///
/// Allocates: only on failure.  Throws: RTLPLAN_THROW_UNLESS only.

#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace rtlplan::detail {

/// Appends "name = value" pairs to a message; names come from the macro's text.
inline void AppendValues(std::ostringstream&, std::string_view) {}

template <class T, class... Rest>
void AppendValues(std::ostringstream& out, std::string_view names, const T& value,
                  const Rest&... rest) {
  // Split the stringified argument list at the first top-level comma.
  int depth = 0;
  size_t cut = names.size();
  for (size_t i = 0; i < names.size(); ++i) {
    const char c = names[i];
    if (c == '(' || c == '[' || c == '{' || c == '<') ++depth;
    if (c == ')' || c == ']' || c == '}' || c == '>') --depth;
    if (c == ',' && depth == 0) {
      cut = i;
      break;
    }
  }
  std::string_view name = names.substr(0, cut);
  while (!name.empty() && name.front() == ' ') name.remove_prefix(1);
  out << name << " = " << value;
  if constexpr (sizeof...(rest) > 0) {
    out << ", ";
    AppendValues(out, cut < names.size() ? names.substr(cut + 1) : std::string_view{}, rest...);
  }
}

template <class... Values>
[[noreturn]] void ThrowCheckFailed(const char* function, const char* condition, const char* names,
                                   const Values&... values) {
  std::ostringstream out;
  out << function << ": condition '" << condition << "' failed";
  if constexpr (sizeof...(values) > 0) {
    out << " (";
    AppendValues(out, names, values...);
    out << ")";
  }
  throw std::invalid_argument(out.str());
}

[[noreturn]] void DemandFailed(const char* condition, const char* file, int line) noexcept;

}  // namespace rtlplan::detail

#define RTLPLAN_THROW_UNLESS(cond, ...)                                             \
  do {                                                                              \
    if (!(cond)) {                                                                  \
      ::rtlplan::detail::ThrowCheckFailed(__func__, #cond,                          \
                                          #__VA_ARGS__ __VA_OPT__(, ) __VA_ARGS__); \
    }                                                                               \
  } while (false)

#define RTLPLAN_DEMAND(cond)                                                 \
  do {                                                                       \
    if (!(cond)) ::rtlplan::detail::DemandFailed(#cond, __FILE__, __LINE__); \
  } while (false)

#ifdef NDEBUG
#define RTLPLAN_DASSERT(cond) \
  do {                        \
  } while (false)
#else
#define RTLPLAN_DASSERT(cond) RTLPLAN_DEMAND(cond)
#endif
