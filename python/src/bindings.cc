// The extension module behind `import rtlplan`: formulas, automata, specs, the
// deadlock analysis, the task planner and closed-loop runs, over the same C++ the
// command line uses. Every failure on input from outside is raised as rtlplan.Error
// (defined here, re-exported by the package) with the located diagnostic the CLI
// prints, and `.source`, `.line`, `.column` where the input has them.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "rtlplan/automata/automaton.h"
#include "rtlplan/automata/io.h"
#include "rtlplan/automata/translate.h"
#include "rtlplan/core/budget.h"
#include "rtlplan/core/diagnostic.h"
#include "rtlplan/logic/parser.h"
#include "rtlplan/logic/printer.h"
#include "rtlplan/logic/simplify.h"
#include "rtlplan/logic/word.h"
#include "rtlplan/spec/spec.h"
#include "rtlplan/task/analysis.h"
#include "rtlplan/task/planner.h"

#include "module.h"

namespace rtlplan::python {

py::object& ErrorType() {
  static py::object type;
  return type;
}

namespace {

// Sets rtlplan.Error as the pending Python error: the message, the place (None where
// unknown) and every diagnostic's own message.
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

namespace {

// --- Formulas ----------------------------------------------------------------------

struct PyFormula {
  logic::Formula f;
  std::vector<std::string> aps;
};

PyFormula ParseFormula(const std::string& text) {
  logic::ParseResult r = logic::Parse(text);
  if (!r.ok()) {
    for (Diagnostic& d : r.diagnostics) d.source = "<formula>";
    Raise(r.diagnostics, text);
  }
  PyFormula out{r.formula, {}};
  for (const auto& ap : r.aps) out.aps.push_back(ap.name);
  std::sort(out.aps.begin(), out.aps.end());
  out.aps.erase(std::unique(out.aps.begin(), out.aps.end()), out.aps.end());
  return out;
}

PyFormula AsFormula(const py::object& o) {
  if (py::isinstance<PyFormula>(o)) return o.cast<PyFormula>();
  if (py::isinstance<py::str>(o)) return ParseFormula(Utf8(o, "a formula"));
  RaiseMessage("a formula is a rtlplan.Formula or its text");
}

// --- Automata ----------------------------------------------------------------------

// The translator's limits from keyword arguments, checked (the CLI's --max-states, --max-work).
automata::TranslateOptions TranslateLimits(std::uint32_t max_states, std::uint64_t max_work) {
  if (max_states < 1 || max_states > 10000000) RaiseMessage("max_states must lie in [1, 10000000]");
  if (max_work < 1 || max_work > 1000000000000) RaiseMessage("max_work must lie in [1, 10^12]");
  automata::TranslateOptions o;
  o.max_states = max_states;
  o.max_work = max_work;
  return o;
}

bool Accepts(const automata::Automaton& a, const std::string& word) {
  Result<logic::LassoWord> w = logic::ParseWord(word, a.aps(), "<word>", true);
  if (!w.ok()) Raise(w.diagnostics(), word);
  return automata::Accepts(a, w.value());
}

automata::Automaton TranslateFormula(const py::object& formula, bool tgba, std::uint32_t max_states,
                                     std::uint64_t max_work) {
  const PyFormula f = AsFormula(formula);
  automata::TranslateOptions o = TranslateLimits(max_states, max_work);
  o.state_based = !tgba;
  try {
    py::gil_scoped_release release;
    return automata::Translate(f.f, o);
  } catch (const std::exception& e) {
    std::string text = "the formula";
    try {
      text = logic::ToString(f.f);
    } catch (const std::length_error&) {
    }
    if (text.size() > 200) text = text.substr(0, 200) + "…";
    RaiseMessage("cannot translate " + text + ": " + e.what());
  }
}

// --- Specs and the planner ---------------------------------------------------------

PySpec SpecFrom(Result<spec::Spec> r, std::string_view text, bool from_files) {
  if (!r.ok()) Raise(r.diagnostics(), text, from_files);
  return PySpec{std::make_shared<const spec::Spec>(std::move(r).value()), nullptr};
}

// {name: bool} for every observation of the spec, as the planner's valuation: each
// observation exactly once (str subclasses could otherwise name one twice).
task::Valuation Observations(const spec::Spec& s, const py::dict& obs) {
  task::Valuation v = 0, seen = 0;
  for (const auto& [key, value] : obs) {
    if (!PyUnicode_Check(key.ptr())) RaiseMessage("observation names are strings");
    Py_ssize_t size = 0;
    const char* data = PyUnicode_AsUTF8AndSize(key.ptr(), &size);
    if (data == nullptr) {
      PyErr_Clear();
      RaiseMessage("observation names must be text (a str that encodes as UTF-8)");
    }
    const std::string_view name(data, static_cast<std::size_t>(size));
    int i = -1;
    for (std::size_t k = 0; k < s.observations.size(); ++k) {
      if (s.observations[k].name == name) {
        i = static_cast<int>(k);
        break;
      }
    }
    if (i < 0) RaiseMessage("'" + std::string(name) + "' is not an observation of the spec");
    const task::Valuation bit = task::Valuation{1} << i;
    if (seen & bit) RaiseMessage("observation '" + std::string(name) + "' is given twice");
    seen |= bit;
    const std::optional<bool> b = AsBool(value);
    if (!b) RaiseMessage("observation '" + std::string(name) + "' must be True or False");
    if (*b) v |= bit;
  }
  for (std::size_t i = 0; i < s.observations.size(); ++i) {
    if (!((seen >> i) & 1u))
      RaiseMessage("observation '" + s.observations[i].name + "' is not given");
  }
  return v;
}

py::dict ObservationDict(const spec::Spec& s, task::Valuation v) {
  py::dict d;
  for (std::size_t i = 0; i < s.observations.size(); ++i)
    d[py::str(s.observations[i].name)] = ((v >> i) & 1u) != 0;
  return d;
}

const char* StatusName(task::PlanStatus s) {
  switch (s) {
    case task::PlanStatus::kOk:
      return "ok";
    case task::PlanStatus::kHolding:
      return "holding";
    case task::PlanStatus::kDeadlock:
      return "deadlock";
    case task::PlanStatus::kRejected:
      return "rejected";
  }
  return "?";
}

struct PyDecision {
  std::optional<std::string> behaviour;
  std::string status;
  std::uint32_t state = 0, next_state = 0;
  std::vector<std::uint32_t> state_set;
  bool new_instance = false, replanned = false;
};

class PyPlanner {
 public:
  explicit PyPlanner(PySpec s) : spec_(std::move(s)), planner_(spec_.Config()) {}
  PyDecision Tick(const py::dict& obs, bool complete) {
    const task::Decision d = planner_.Tick(Observations(*spec_.spec, obs), complete);
    PyDecision out;
    if (d.behaviour >= 0)
      out.behaviour = spec_.spec->behaviours[static_cast<std::size_t>(d.behaviour)].name;
    out.status = StatusName(d.status);
    out.state = d.state;
    out.next_state = d.next_state;
    out.new_instance = d.new_instance;
    out.replanned = d.replanned;
    const task::PlannerState& st = planner_.state();
    for (std::size_t w = 0; w < st.set.size(); ++w) {
      for (int b = 0; b < 64; ++b) {
        if ((st.set[w] >> b) & 1u) out.state_set.push_back(static_cast<std::uint32_t>(w * 64 + b));
      }
    }
    return out;
  }
  py::dict Explain() const {
    const task::Explanation e = planner_.Explain();
    py::dict d;
    d["state_set"] = e.state_set;
    d["plan"] = e.plan;
    d["plan_loop_start"] = e.plan_loop_start;
    d["edge_label"] = e.edge_label;
    d["behaviour"] = e.behaviour;
    d["reason"] = e.reason;
    return d;
  }
  void Reset() { planner_.Reset(); }

 private:
  PySpec spec_;
  task::Planner planner_;
};

struct PyCheck {
  bool holds = false;
  std::string verdict, message;
  std::vector<py::dict> witness;
  std::vector<py::dict> grammar;
  std::uint32_t reachable_states = 0;
  std::uint64_t configurations = 0;
  std::vector<std::string> relevant;
};

PyCheck Check(PySpec& s) {
  const task::PlannerConfig& config = s.Config();
  task::Planner planner(config);
  task::Assumptions assumptions;
  try {
    assumptions = task::Assumptions(*s.spec);
  } catch (const std::exception& e) {
    RaiseMessage(e.what());
  }
  task::DeadlockReport r;
  {
    py::gil_scoped_release release;
    r = task::AnalyzeDeadlocks(planner, assumptions);
  }
  PyCheck out;
  out.holds = r.deadlock_free();
  switch (r.verdict) {
    case task::DeadlockReport::Verdict::kHolds:
      out.verdict = "holds";
      break;
    case task::DeadlockReport::Verdict::kDeadlock:
      out.verdict = "deadlock";
      break;
    case task::DeadlockReport::Verdict::kUnsatisfiable:
      out.verdict = "unsatisfiable";
      break;
    case task::DeadlockReport::Verdict::kTooLarge:
      out.verdict = "too large";
      break;
  }
  out.message = r.message;
  out.reachable_states = r.reachable_states;
  out.configurations = r.configurations;
  const spec::Spec& sp = *s.spec;
  for (std::size_t i = 0; i < sp.observations.size(); ++i)
    if ((r.relevant >> i) & 1u) out.relevant.push_back(sp.observations[i].name);
  for (const task::WitnessStep& w : r.witness) {
    py::dict step = ObservationDict(sp, w.sigma_u);
    out.witness.push_back(step);
  }
  for (const spec::GrammarReport::Conjunct& c : spec::CheckGrammar(sp).conjuncts) {
    py::dict d;
    d["conjunct"] = c.text;
    d["in_fragment"] = c.in_fragment;
    d["reason"] = c.reason;
    out.grammar.push_back(d);
  }
  return out;
}

}  // namespace
}  // namespace rtlplan::python

PYBIND11_MODULE(_rtlplan, m) {
  using namespace rtlplan;
  using namespace rtlplan::python;
  m.doc() = "rtlplan's C++ core: formulas, automata, specs, the planner, closed-loop runs";
  m.attr("__version__") = RTLPLAN_VERSION;

  ErrorType() = py::reinterpret_borrow<py::object>(
      PyErr_NewExceptionWithDoc("rtlplan.Error",
                                "Bad input: the message is the located diagnostic; .source, "
                                ".line and .column say where (None where unknown).",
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

  py::class_<PyFormula>(m, "Formula", "An LTL formula in Spot's syntax (parsed and checked).")
      .def(py::init(&ParseFormula), py::arg("text"))
      .def("__str__", [](const PyFormula& f) { return logic::ToString(f.f); })
      .def("__repr__",
           [](const PyFormula& f) {
             return "rtlplan.Formula(" +
                    py::repr(py::str(logic::ToString(f.f))).cast<std::string>() + ")";
           })
      .def("__eq__",
           [](const PyFormula& a, const py::object& b) -> py::object {
             if (!py::isinstance<PyFormula>(b))
               return py::reinterpret_borrow<py::object>(Py_NotImplemented);
             return py::bool_(a.f == b.cast<const PyFormula&>().f);
           })
      .def("__hash__",
           [](const PyFormula& f) { return std::hash<std::string>{}(logic::ToString(f.f)); })
      .def("to_spin", [](const PyFormula& f) { return logic::ToString(f.f, logic::Syntax::kSpin); })
      .def("to_unicode",
           [](const PyFormula& f) { return logic::ToString(f.f, logic::Syntax::kUnicode); })
      .def_property_readonly(
          "aps", [](const PyFormula& f) { return f.aps; }, "the atomic propositions, sorted")
      .def(
          "evaluate",
          [](const PyFormula& f, const std::string& word) {
            Result<logic::LassoWord> w = logic::ParseWord(word, f.aps, "<word>", true);
            if (!w.ok()) Raise(w.diagnostics(), word);
            return logic::Evaluate(f.f, w.value());
          },
          py::arg("word"), "whether the lasso word 'u; cycle{v}' satisfies the formula");
  m.def(
      "simplify",
      [](const py::object& f, std::uint64_t max_work) {
        PyFormula p = AsFormula(f);
        WorkBudget budget(max_work, "simplifying the formula", "--max-work");
        BudgetScope scope(&budget);
        p.f = logic::Simplify(p.f);
        return p;
      },
      py::arg("formula"), py::arg("max_work") = automata::kDefaultMaxWork,
      "the formula simplified as the translator does first, in at most max_work steps");

  py::class_<automata::Automaton>(m, "Automaton", "A Büchi automaton (state-based or TGBA).")
      .def_property_readonly("num_states", &automata::Automaton::num_states)
      .def_property_readonly("num_edges", &automata::Automaton::num_edges)
      .def_property_readonly("is_deterministic", &automata::Automaton::IsDeterministic)
      .def_property_readonly("is_state_based", &automata::Automaton::state_based)
      .def_property_readonly("aps", &automata::Automaton::aps)
      .def_property_readonly("initial", &automata::Automaton::initial)
      .def("to_hoa", [](const automata::Automaton& a) { return automata::ToHoa(a); })
      .def(
          "to_dot",
          [](const automata::Automaton& a, const std::string& title) {
            return automata::ToDot(a, title);
          },
          py::arg("title") = "", "Graphviz DOT; title names the graph")
      .def("accepts", &Accepts, py::arg("word"),
           "whether the automaton accepts the lasso word 'u; cycle{v}'")
      .def("__repr__", [](const automata::Automaton& a) {
        return "<rtlplan.Automaton: " + std::to_string(a.num_states()) + " states, " +
               std::to_string(a.num_edges()) + " edges>";
      });
  m.def("translate", &TranslateFormula, py::arg("formula"), py::arg("tgba") = false,
        py::arg("max_states") = automata::TranslateOptions{}.max_states,
        py::arg("max_work") = automata::kDefaultMaxWork,
        "LTL to a Büchi automaton (a TGBA with tgba=True); max_states bounds the tableau, "
        "max_work the steps of work (a bound on time that does not depend on the machine)");
  m.def(
      "read_hoa",
      [](const std::string& text) {
        Result<automata::Automaton> a = automata::ReadHoa(text);
        if (!a.ok()) Raise(a.diagnostics(), text);
        return std::move(a).value();
      },
      py::arg("text"), "an automaton from HOA v1 text");

  py::class_<PyDecision>(m, "Decision", "What the planner chose this tick.")
      .def_readonly("behaviour", &PyDecision::behaviour, "the behaviour's name, None for hold")
      .def_readonly("status", &PyDecision::status, "'ok', 'holding', 'deadlock' or 'rejected'")
      .def_readonly("state", &PyDecision::state, "the committed automaton state")
      .def_readonly("next_state", &PyDecision::next_state)
      .def_readonly("state_set", &PyDecision::state_set, "the states consistent with the run")
      .def_readonly("new_instance", &PyDecision::new_instance)
      .def_readonly("replanned", &PyDecision::replanned)
      .def("__repr__", [](const PyDecision& d) {
        return "<rtlplan.Decision " + (d.behaviour ? *d.behaviour : std::string("hold")) + " (" +
               d.status + ")>";
      });

  py::class_<PyPlanner>(m, "Planner", "The reactive task planner of a spec.")
      .def("tick", &PyPlanner::Tick, py::arg("observations"),
           py::arg("complete").noconvert() = true,
           "one 200 Hz tick: observations is {name: bool} for every observation of the spec; "
           "complete says whether a running reach has finished")
      .def("explain", &PyPlanner::Explain, "the last decision's reason, state set and plan")
      .def("reset", &PyPlanner::Reset);

  py::class_<PyCheck>(m, "CheckReport", "The static deadlock analysis and the grammar (6).")
      .def_readonly("holds", &PyCheck::holds, "no schedule of observations deadlocks the planner")
      .def_readonly("verdict", &PyCheck::verdict,
                    "'holds', 'deadlock', 'unsatisfiable' or 'too large'")
      .def_readonly("message", &PyCheck::message)
      .def_readonly("witness", &PyCheck::witness, "observations tick by tick to the deadlock")
      .def_readonly("grammar", &PyCheck::grammar, "per conjunct: in the fragment, and why not")
      .def_readonly("reachable_states", &PyCheck::reachable_states)
      .def_readonly("configurations", &PyCheck::configurations)
      .def_readonly("relevant", &PyCheck::relevant, "the observations that matter")
      .def("__bool__", [](const PyCheck& c) { return c.holds; });

  py::class_<PySpec>(m, "Spec", "A Reactive Temporal Logic spec (YAML).")
      .def_static(
          "load",
          [](const py::object& path, std::uint32_t max_states, std::uint64_t max_work) {
            PySpec s = SpecFrom(spec::LoadSpecFile(PathArg(path)), "", true);
            s.translate = TranslateLimits(max_states, max_work);
            return s;
          },
          py::arg("path"), py::arg("max_states") = automata::TranslateOptions{}.max_states,
          py::arg("max_work") = automata::kDefaultMaxWork,
          "a spec file; max_states and max_work bound the translation of its formula "
          "(rtlplan check's --max-states, --max-work)")
      .def_static(
          "from_yaml",
          [](const std::string& text, const std::string& name, std::uint32_t max_states,
             std::uint64_t max_work) {
            PySpec s = SpecFrom(spec::LoadSpec(text, name), text, false);
            s.translate = TranslateLimits(max_states, max_work);
            return s;
          },
          py::arg("text"), py::arg("name") = "<spec>",
          py::arg("max_states") = automata::TranslateOptions{}.max_states,
          py::arg("max_work") = automata::kDefaultMaxWork)
      .def_property_readonly("task", [](const PySpec& s) { return s.spec->task; })
      .def_property_readonly("observations",
                             [](const PySpec& s) {
                               std::vector<std::string> out;
                               for (const auto& o : s.spec->observations) out.push_back(o.name);
                               return out;
                             })
      .def_property_readonly("behaviours",
                             [](const PySpec& s) {
                               std::vector<std::string> out;
                               for (const auto& b : s.spec->behaviours) out.push_back(b.name);
                               return out;
                             })
      .def_property_readonly(
          "formula", [](const PySpec& s) { return ParseFormula(logic::ToString(s.spec->formula)); })
      .def_property_readonly(
          "automaton", [](PySpec& s) { return s.Config().automaton; },
          "the planner's state-based automaton")
      .def("check", &Check, "the static deadlock analysis (rtlplan check)")
      .def(
          "planner",
          [](PySpec& s) {
            s.Config();  // built once, shared by the planners
            return std::make_unique<PyPlanner>(s);
          },
          "a new task planner for the spec");

  BindRuns(m);
  BindLearning(m);
}
