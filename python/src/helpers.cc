// What the extension module's parts share (helpers.h): rtlplan.Error and how to raise
// it, conversions of Python values, and the spec object handed around.
#include "helpers.h"

#include <pybind11/pybind11.h>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "rtlplan/core/diagnostic.h"
#include "rtlplan/task/analysis.h"
#include "rtlplan/task/planner.h"

namespace rtlplan::python {

py::object& ErrorType() {
  static py::object type;
  return type;
}

namespace {

// The options a budget's message names, as this package spells them (keyword arguments).
std::string PythonSpelling(std::string m) {
  for (const auto& [cli, py] :
       {std::pair<std::string, std::string>{"--max-work", "max_work"},
        std::pair<std::string, std::string>{"--max-states", "max_states"}}) {
    for (std::size_t at = m.find(cli + " raises it"); at != std::string::npos;
         at = m.find(cli + " raises it", at)) {
      m.replace(at, cli.size(), py);
    }
  }
  return m;
}

// Sets rtlplan.Error as the pending Python error: the message, the place (None where
// unknown) and every diagnostic's own message.
void SetError(const std::string& raw, const Diagnostic* place,
              const std::vector<std::string>& messages) {
  const std::string message = PythonSpelling(raw);
  py::object e = ErrorType()(Text(message));
  e.attr("source") = place ? py::object(Text(place->source)) : py::object(py::none());
  e.attr("line") = place && place->location.line > 0 ? py::cast(place->location.line) : py::none();
  e.attr("column") =
      place && place->location.column > 0 ? py::cast(place->location.column) : py::none();
  py::list all;
  for (const std::string& m : messages) all.append(Text(PythonSpelling(m)));
  e.attr("diagnostics") = all;
  PyErr_SetObject(ErrorType().ptr(), e.ptr());
}

}  // namespace

// Raises rtlplan.Error with the rendered diagnostics and the first error's place.
[[noreturn]] void Raise(const std::vector<Diagnostic>& diagnostics, std::string_view text,
                        bool from_files) {
  const std::string message = from_files ? RenderFromFiles(diagnostics) : Render(diagnostics, text);
  const Diagnostic* first = nullptr;
  for (const Diagnostic& d : diagnostics) {
    if (d.severity == Severity::kError) {
      first = &d;
      break;
    }
  }
  // As many messages as the rendering shows (kMaxRendered), then how many more there were.
  std::vector<std::string> messages;
  for (std::size_t i = 0; i < diagnostics.size() && i < kMaxRendered; ++i)
    messages.push_back(diagnostics[i].message);
  if (diagnostics.size() > kMaxRendered)
    messages.push_back("(and " + std::to_string(diagnostics.size() - kMaxRendered) +
                       " more diagnostics, not shown)");
  SetError(message, first, messages);
  throw py::error_already_set();
}

[[noreturn]] void RaiseMessage(const std::string& message) {
  SetError(message, nullptr, {message});
  throw py::error_already_set();
}

std::optional<bool> AsBool(const py::handle& value) {
  if (value.ptr() == Py_True) return true;
  if (value.ptr() == Py_False) return false;
  const std::string_view type = Py_TYPE(value.ptr())->tp_name;  // numpy's bool scalar
  if (type == "numpy.bool_" || type == "numpy.bool") return PyObject_IsTrue(value.ptr()) == 1;
  return std::nullopt;
}

py::str Text(std::string_view bytes) {
  PyObject* s =
      PyUnicode_DecodeUTF8(bytes.data(), static_cast<Py_ssize_t>(bytes.size()), "replace");
  if (s == nullptr) throw py::error_already_set();
  return py::reinterpret_steal<py::str>(s);
}

std::string Utf8(const py::handle& s, const std::string& what) {
  Py_ssize_t size = 0;
  const char* data = PyUnicode_Check(s.ptr()) ? PyUnicode_AsUTF8AndSize(s.ptr(), &size) : nullptr;
  if (data == nullptr) {
    PyErr_Clear();
    RaiseMessage(what + " must be text (a str that encodes as UTF-8)");
  }
  return std::string(data, static_cast<std::size_t>(size));
}

std::string PathArg(const py::handle& path, const std::string& what) {
  py::object bytes;
  try {
    bytes = py::module_::import("os").attr("fsencode")(path);
  } catch (py::error_already_set&) {
    RaiseMessage(what + " must be a path (str, bytes or os.PathLike)");
  }
  std::string out = bytes.cast<std::string>();
  if (out.empty()) RaiseMessage(what + " is empty");
  if (out.find('\0') != std::string::npos) RaiseMessage(what + " holds a NUL byte");
  return out;
}

const task::PlannerConfig& PySpec::Config() {
  if (!config) {
    Result<task::PlannerConfig> c = task::BuildPlannerConfig(*spec, translate);
    if (!c.ok()) Raise(c.diagnostics(), "", true);
    config = std::make_shared<const task::PlannerConfig>(std::move(c).value());
  }
  return *config;
}

void InstallErrors(py::module_& m) {
  ErrorType() = py::reinterpret_borrow<py::object>(PyErr_NewExceptionWithDoc(
      "rtlplan.Error",
      R"doc(Bad input: a formula, a word, a spec, a scenario, a demo, an argument.

A ``ValueError`` whose message is the located diagnostic the command line prints.

Attributes
----------
source : str or None
    The file (or ``<formula>``, ``<word>``, ``<spec>``) the mistake is in; None when it
    has no place.
line, column : int or None
    Where, 1-based; None where unknown.
diagnostics : list of str
    Every diagnostic's own message (at most as many as the message shows, then how
    many more there were).)doc",
      PyExc_ValueError, nullptr));
  m.attr("Error") = ErrorType();
  // Anything else the C++ throws becomes rtlplan.Error too, never a crash.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const py::error_already_set&) {
      throw;
    } catch (const py::builtin_exception&) {
      throw;
    } catch (const std::bad_alloc&) {
      PyErr_SetString(PyExc_MemoryError, "out of memory");
    } catch (const std::exception& e) {
      SetError(e.what(), nullptr, {e.what()});
    }
  });
}

}  // namespace rtlplan::python
