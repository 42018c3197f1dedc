// What the extension module's parts share: rtlplan.Error and how to raise it, and
// the spec object the planner, the check and the scenarios hand around.
#pragma once
#include <pybind11/pybind11.h>

#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rtlplan/automata/translate.h"
#include "rtlplan/core/diagnostic.h"
#include "rtlplan/core/result.h"
#include "rtlplan/spec/spec.h"
#include "rtlplan/task/planner.h"

namespace rtlplan::python {

namespace py = pybind11;

/// rtlplan.Error (a ValueError), made when the module loads.
py::object& ErrorType();

/// Raises rtlplan.Error with the diagnostics rendered as the CLI renders them (with
/// `text` for the excerpt, or the files they name) and the first error's place.
[[noreturn]] void Raise(const std::vector<Diagnostic>& diagnostics, std::string_view text,
                        bool from_files = false);
/// Raises rtlplan.Error with a message and no place.
[[noreturn]] void RaiseMessage(const std::string& message);

/// Text for Python from bytes that may not be UTF-8 (a diagnostic quoting a binary
/// file): invalid bytes become U+FFFD.
py::str Text(std::string_view bytes);
/// A str's UTF-8; rtlplan.Error naming `what` when it cannot be encoded (lone surrogates).
std::string Utf8(const py::handle& s, const std::string& what);
/// True, False or a numpy bool as a bool; nullopt for anything else (1, 0.0, "yes").
std::optional<bool> AsBool(const py::handle& value);

/// A path argument (str, bytes or os.PathLike) as the file system's bytes; rtlplan.Error
/// when it is empty, holds a NUL byte, or is not a path.
std::string PathArg(const py::handle& path, const std::string& what = "path");

/// A loaded spec; its planner configuration (automaton and tables) is built on first use
/// and shared by every planner made from it.
struct PySpec {
  std::shared_ptr<const spec::Spec> spec;
  std::shared_ptr<const task::PlannerConfig> config;
  automata::TranslateOptions translate;  ///< max_states, max_work of load / from_yaml

  const task::PlannerConfig& Config();
};

/// Makes rtlplan.Error and turns every other C++ exception into it (or MemoryError).
void InstallErrors(py::module_& m);
/// The parts of the module, each in its file: bindings.cc, runs.cc, learning.cc.
void BindCore(py::module_& m);
void BindRuns(py::module_& m);
void BindLearning(py::module_& m);

/// A Python value taken or given as it is, whose type a signature (help(), the stubs)
/// shows as `Tag::name` (e.g. `rtlplan.Formula | str`) rather than `object`.
template <typename Tag>
struct Hinted {
  py::object value;
};
#define RTLPLAN_PY_HINT(Name, text)                                    \
  struct Name##Tag {                                                   \
    static constexpr auto name = ::pybind11::detail::const_name(text); \
  };                                                                   \
  using Name = ::rtlplan::python::Hinted<Name##Tag>

RTLPLAN_PY_HINT(PathLike, "str | bytes | os.PathLike[str]");
RTLPLAN_PY_HINT(OptionalPath, "str | bytes | os.PathLike[str] | None");
RTLPLAN_PY_HINT(JsonObject, "dict[str, typing.Any]");
RTLPLAN_PY_HINT(JsonList, "list[dict[str, typing.Any]]");

/// A duration or figure as a person writes it: 6 significant digits, no trailing
/// zeros ("60", "12.5", "0.001"), for reprs (std::to_string gives "60.000000").
inline std::string Short(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

}  // namespace rtlplan::python

namespace pybind11::detail {
template <typename Tag>
struct type_caster<rtlplan::python::Hinted<Tag>> {
  PYBIND11_TYPE_CASTER(rtlplan::python::Hinted<Tag>, Tag::name);
  bool load(handle src, bool) {
    if (!src) return false;
    value.value = reinterpret_borrow<object>(src);
    return true;
  }
  static handle cast(const rtlplan::python::Hinted<Tag>& v, return_value_policy, handle) {
    return v.value.inc_ref();
  }
};
}  // namespace pybind11::detail
