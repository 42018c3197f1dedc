// What the extension module's parts share: rtlplan.Error and how to raise it, and
// the spec object the planner, the check and the scenarios hand around.
#pragma once
#include <pybind11/pybind11.h>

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

void BindRuns(py::module_& m);
void BindLearning(py::module_& m);

}  // namespace rtlplan::python
