// The bindings of formulas, automata, specs, the deadlock analysis and the task planner
// (the entry point, module.cc, calls BindCore), over the same C++ the command line
// uses.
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

#include "helpers.h"

namespace rtlplan::python {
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

RTLPLAN_PY_HINT(FormulaArg, "rtlplan.Formula | str");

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

automata::Automaton TranslateFormula(const FormulaArg& formula, bool tgba, std::uint32_t max_states,
                                     std::uint64_t max_work) {
  const PyFormula f = AsFormula(formula.value);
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
    out.status = task::PlanStatusName(d.status);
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
    ++ticks_;
    last_ = out;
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
  void Reset() {
    planner_.Reset();
    ticks_ = 0;
    last_.reset();
  }
  // <rtlplan.Planner hot_pan: 3 ticks, last stir (ok), automaton of 4 states>
  std::string Repr() const {
    std::string s = "<rtlplan.Planner " + spec_.spec->task + ": ";
    if (last_) {
      s += std::to_string(ticks_) + (ticks_ == 1 ? " tick" : " ticks") + ", last " +
           (last_->behaviour ? *last_->behaviour : std::string("hold")) + " (" + last_->status +
           ")";
    } else {
      s += "not ticked yet";
    }
    return s + ", automaton of " + std::to_string(spec_.config->automaton.num_states()) +
           " states>";
  }

 private:
  PySpec spec_;
  task::Planner planner_;
  long ticks_ = 0;                  // since the start or the last reset()
  std::optional<PyDecision> last_;  // the last tick's decision
};

struct PyCheck {
  bool holds = false;
  std::string verdict, message;
  std::vector<py::dict> witness;
  std::vector<py::dict> grammar;
  std::uint32_t reachable_states = 0;
  std::uint64_t configurations = 0;
  std::vector<std::string> relevant;
  std::string task;  ///< the spec's name, for the repr
};

// <rtlplan.CheckReport hot_pan: holds, 4 reachable states, 12 configurations>
std::string CheckRepr(const PyCheck& c) {
  std::string s = "<rtlplan.CheckReport " + c.task + ": " + c.verdict;
  if (c.verdict == "deadlock")
    s += ", witness of " + std::to_string(c.witness.size()) +
         (c.witness.size() == 1 ? " tick" : " ticks");
  return s + ", " + std::to_string(c.reachable_states) + " reachable states, " +
         std::to_string(c.configurations) + " configurations>";
}

// <rtlplan.Spec hot_pan: observations [hot], behaviours [stir, press]>
std::string NameList(const std::vector<std::string>& names) {
  std::string s = "[";
  for (std::size_t i = 0; i < names.size() && i < 8; ++i) s += (i ? ", " : "") + names[i];
  if (names.size() > 8) s += ", … " + std::to_string(names.size() - 8) + " more";
  return s + "]";
}

std::string SpecRepr(const PySpec& p) {
  std::vector<std::string> obs, beh;
  for (const auto& o : p.spec->observations) obs.push_back(o.name);
  for (const auto& b : p.spec->behaviours) beh.push_back(b.name);
  return "<rtlplan.Spec " + p.spec->task + ": observations " + NameList(obs) + ", behaviours " +
         NameList(beh) + ">";
}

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
  out.task = s.spec->task;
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

void BindCore(py::module_& m) {
  // --- Formulas ----------------------------------------------------------------------
  py::class_<PyFormula>(m, "Formula", R"doc(An LTL formula in Spot's syntax, parsed and checked.

``str(f)`` is the formula in Spot's syntax, ``f.to_spin()`` in Spin's, ``f.to_unicode()``
with □ and ◇. Two formulas are equal when their syntax trees are; formulas hash.

Parameters
----------
text : str
    The formula, e.g. ``"G(hot -> F stir)"``.

Raises
------
rtlplan.Error
    When the text is not a formula: the diagnostic, with ``.line`` and ``.column``.

Examples
--------
>>> rtlplan.Formula("G(hot -> F stir)").aps
['hot', 'stir']
)doc")
      .def(py::init(&ParseFormula), py::arg("text"), R"doc(Parses and checks a formula.

Parameters
----------
text : str
    The formula in Spot's syntax, e.g. ``"G(hot -> F stir)"``.
)doc")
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
      .def(
          "to_spin", [](const PyFormula& f) { return logic::ToString(f.f, logic::Syntax::kSpin); },
          R"doc(The formula in Spin's syntax (``[]``, ``<>``).

Returns
-------
str
    E.g. ``"[](hot -> <>stir)"``.
)doc")
      .def(
          "to_unicode",
          [](const PyFormula& f) { return logic::ToString(f.f, logic::Syntax::kUnicode); },
          R"doc(The formula with the logic's own symbols (□, ◇, ¬, ∧, ∨, →).

Returns
-------
str
)doc")
      .def_property_readonly(
          "aps", [](const PyFormula& f) { return f.aps; },
          "list of str: the atomic propositions, sorted")
      .def(
          "evaluate",
          [](const PyFormula& f, const std::string& word) {
            Result<logic::LassoWord> w = logic::ParseWord(word, f.aps, "<word>", true);
            if (!w.ok()) Raise(w.diagnostics(), word);
            return logic::Evaluate(f.f, w.value());
          },
          py::arg("word"), R"doc(Whether a lasso word satisfies the formula, evaluated exactly.

Parameters
----------
word : str
    The word ``u; cycle{v}``: letters separated by ``;``, each a conjunction of the
    propositions that hold (``hot & !stir``), the ``cycle{...}`` repeated forever.

Returns
-------
bool

Raises
------
rtlplan.Error
    When the word does not parse or names a proposition the formula does not have.
)doc");
  m.def(
      "simplify",
      [](const FormulaArg& f, std::uint64_t max_work) {
        PyFormula p = AsFormula(f.value);
        WorkBudget budget(max_work, "simplifying the formula", "--max-work");
        BudgetScope scope(&budget);
        p.f = logic::Simplify(p.f);
        return p;
      },
      py::arg("formula"), py::arg("max_work") = automata::kDefaultMaxWork,
      R"doc(The formula simplified as the translator does first.

Parameters
----------
formula : Formula or str
    The formula, or its text in Spot's syntax.
max_work : int, default 50_000_000
    The most steps of work (a bound on time that does not depend on the machine).

Returns
-------
Formula

Raises
------
rtlplan.Error
    When the text is not a formula, or the work runs out.
)doc");

  // --- Automata ----------------------------------------------------------------------
  py::class_<automata::Automaton>(m, "Automaton", R"doc(A Büchi automaton: state-based, or a TGBA.

Made by :func:`translate` and :func:`read_hoa`, and by :attr:`Spec.automaton`. In
Jupyter it draws itself (with Graphviz's ``dot``).
)doc")
      .def_property_readonly("num_states", &automata::Automaton::num_states,
                             "int: the number of states")
      .def_property_readonly("num_edges", &automata::Automaton::num_edges,
                             "int: the number of edges")
      .def_property_readonly("is_deterministic", &automata::Automaton::IsDeterministic,
                             "bool: at most one edge from a state matches any letter")
      .def_property_readonly("is_state_based", &automata::Automaton::state_based,
                             "bool: acceptance on states (else on edges: a TGBA)")
      .def_property_readonly("aps", &automata::Automaton::aps,
                             "list of str: the atomic propositions, in the automaton's order")
      .def_property_readonly("initial", &automata::Automaton::initial, "int: the initial state")
      .def(
          "to_hoa", [](const automata::Automaton& a) { return automata::ToHoa(a); },
          R"doc(The automaton in the Hanoi Omega-Automata format (HOA v1).

Returns
-------
str
    Text that :func:`read_hoa` (and Spot's tools) read back.
)doc")
      .def(
          "to_dot",
          [](const automata::Automaton& a, const std::string& title) {
            return automata::ToDot(a, title);
          },
          py::arg("title") = "", R"doc(The automaton as a Graphviz graph.

Parameters
----------
title : str, default ""
    The graph's title; none when empty.

Returns
-------
str
    DOT text, for ``dot -Tsvg``.
)doc")
      .def("accepts", &Accepts, py::arg("word"), R"doc(Whether the automaton accepts a lasso word.

Parameters
----------
word : str
    The word ``u; cycle{v}`` over the automaton's propositions.

Returns
-------
bool

Raises
------
rtlplan.Error
    When the word does not parse or names a proposition the automaton does not have.
)doc")
      .def("__repr__", [](const automata::Automaton& a) {
        return "<rtlplan.Automaton: " + std::to_string(a.num_states()) + " states, " +
               std::to_string(a.num_edges()) + " edges>";
      });
  m.def("translate", &TranslateFormula, py::arg("formula"), py::arg("tgba") = false,
        py::arg("max_states") = automata::TranslateOptions{}.max_states,
        py::arg("max_work") = automata::kDefaultMaxWork,
        R"doc(Translates LTL to a Büchi automaton (``rtlplan translate``).

Parameters
----------
formula : Formula or str
    The formula, or its text in Spot's syntax.
tgba : bool, default False
    A transition-based generalized Büchi automaton instead of a state-based one.
max_states : int, default 20000
    The most states of the tableau (``--max-states``), in [1, 10_000_000].
max_work : int, default 50_000_000
    The most steps of work (``--max-work``), a bound on time that does not depend on
    the machine, in [1, 10**12].

Returns
-------
Automaton

Raises
------
rtlplan.Error
    When the text is not a formula, a limit is out of range, or the translation exceeds
    a limit.
)doc");
  m.def(
      "read_hoa",
      [](const std::string& text) {
        Result<automata::Automaton> a = automata::ReadHoa(text);
        if (!a.ok()) Raise(a.diagnostics(), text);
        return std::move(a).value();
      },
      py::arg("text"), R"doc(Reads an automaton in the HOA v1 format.

Parameters
----------
text : str
    The HOA text (as :meth:`Automaton.to_hoa` or Spot's ``autfilt`` write it).

Returns
-------
Automaton

Raises
------
rtlplan.Error
    Located at the line and column of the first mistake.
)doc");

  // --- The planner -------------------------------------------------------------------
  py::class_<PyDecision>(m, "Decision",
                         R"doc(What the planner chose in one tick (:meth:`Planner.tick`).

Attributes
----------
behaviour : str or None
    The behaviour to run; None when the planner holds the tool still.
status : str
    ``'ok'``, ``'holding'``, ``'deadlock'`` or ``'rejected'``.
state, next_state : int
    The committed automaton state, and where the chosen edge leads.
state_set : list of int
    The automaton states consistent with the run so far.
new_instance, replanned : bool
    A new instance of the behaviour starts; the plan was computed again.
)doc")
      .def_readonly("behaviour", &PyDecision::behaviour,
                    "str or None: the behaviour's name, None for hold")
      .def_readonly("status", &PyDecision::status, "str: 'ok', 'holding', 'deadlock' or 'rejected'")
      .def_readonly("state", &PyDecision::state, "int: the committed automaton state")
      .def_readonly("next_state", &PyDecision::next_state,
                    "int: the state the chosen edge leads to")
      .def_readonly("state_set", &PyDecision::state_set,
                    "list of int: the states consistent with the run")
      .def_readonly("new_instance", &PyDecision::new_instance,
                    "bool: a new instance of the behaviour starts this tick")
      .def_readonly("replanned", &PyDecision::replanned,
                    "bool: the plan was computed again this tick")
      .def("__repr__", [](const PyDecision& d) {
        return "<rtlplan.Decision " + (d.behaviour ? *d.behaviour : std::string("hold")) + " (" +
               d.status + ")>";
      });

  py::class_<PyPlanner>(m, "Planner",
                        R"doc(The reactive task planner of a spec (:meth:`Spec.planner`).

Each :meth:`tick` reads the observations and chooses a behaviour, as the run's 200 Hz
planner does. Planners of one spec share its automaton.
)doc")
      .def("tick", &PyPlanner::Tick, py::arg("observations"),
           py::arg("complete").noconvert() = true,
           R"doc(One 200 Hz tick: reads the observations and chooses.

Parameters
----------
observations : dict of str to bool
    Every observation of the spec, each True or False (numpy's bools are taken).
complete : bool, default True
    Whether a running reach (a durative behaviour) has finished.

Returns
-------
Decision

Raises
------
rtlplan.Error
    An observation the spec does not have, one missing, or a value that is not a bool.
)doc")
      .def("explain", &PyPlanner::Explain, R"doc(Why the last decision was taken.

Returns
-------
dict
    ``'reason'`` (a sentence), ``'behaviour'``, ``'state_set'``, ``'plan'`` (the
    planned lasso's states), ``'plan_loop_start'`` and ``'edge_label'``.
)doc")
      .def("reset", &PyPlanner::Reset, "Starts again from the initial state.")
      .def("__repr__", &PyPlanner::Repr);

  py::class_<PyCheck>(m, "CheckReport",
                      R"doc(The static deadlock analysis and the grammar check (``rtlplan check``).

True when no schedule of observations deadlocks the planner.

Attributes
----------
holds : bool
verdict : str
    ``'holds'``, ``'deadlock'``, ``'unsatisfiable'`` or ``'too large'``.
message : str
witness : list of dict of str to bool
    The observations tick by tick that lead to the deadlock (empty when it holds).
grammar : list of dict
    Per conjunct of the formula: ``'conjunct'``, ``'in_fragment'``, ``'reason'``.
reachable_states, configurations : int
relevant : list of str
)doc")
      .def_readonly("holds", &PyCheck::holds,
                    "bool: no schedule of observations deadlocks the planner")
      .def_readonly("verdict", &PyCheck::verdict,
                    "str: 'holds', 'deadlock', 'unsatisfiable' or 'too large'")
      .def_readonly("message", &PyCheck::message, "str: the verdict in a sentence")
      .def_readonly("witness", &PyCheck::witness,
                    "list of dict of str to bool: observations tick by tick to the deadlock")
      .def_readonly("grammar", &PyCheck::grammar,
                    "list of dict: per conjunct, 'conjunct', 'in_fragment' and 'reason'")
      .def_readonly("reachable_states", &PyCheck::reachable_states,
                    "int: automaton states the analysis reached")
      .def_readonly("configurations", &PyCheck::configurations,
                    "int: planner configurations the analysis explored")
      .def_readonly("relevant", &PyCheck::relevant,
                    "list of str: the observations that matter to the verdict")
      .def("__bool__", [](const PyCheck& c) { return c.holds; })
      .def("__repr__", &CheckRepr);

  py::class_<PySpec>(m, "Spec",
                     R"doc(A Reactive Temporal Logic spec: observations, behaviours, formula.

Read with :meth:`Spec.load` or :meth:`Spec.from_yaml` (the YAML of ``examples/``);
:meth:`check` is ``rtlplan check``, :meth:`planner` a task planner of it.
)doc")
      .def_static(
          "load",
          [](const PathLike& path, std::uint32_t max_states, std::uint64_t max_work) {
            PySpec s = SpecFrom(spec::LoadSpecFile(PathArg(path.value)), "", true);
            s.translate = TranslateLimits(max_states, max_work);
            return s;
          },
          py::arg("path"), py::arg("max_states") = automata::TranslateOptions{}.max_states,
          py::arg("max_work") = automata::kDefaultMaxWork, R"doc(Reads a spec file.

Parameters
----------
path : str, bytes or os.PathLike
    The spec's YAML file.
max_states : int, default 20000
    The most states when its formula is translated (``rtlplan check --max-states``).
max_work : int, default 50_000_000
    The most steps of work for the translation (``--max-work``).

Returns
-------
Spec

Raises
------
rtlplan.Error
    The file cannot be read or is not a spec: located diagnostics.
)doc")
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
          py::arg("max_work") = automata::kDefaultMaxWork, R"doc(Reads a spec from its YAML text.

Parameters
----------
text : str
    The spec's YAML.
name : str, default "<spec>"
    The name its diagnostics give as the source.
max_states : int, default 20000
    The most states when its formula is translated.
max_work : int, default 50_000_000
    The most steps of work for the translation.

Returns
-------
Spec

Raises
------
rtlplan.Error
    The text is not a spec: located diagnostics.
)doc")
      .def_property_readonly(
          "task", [](const PySpec& s) { return s.spec->task; }, "str: the task's name")
      .def_property_readonly(
          "observations",
          [](const PySpec& s) {
            std::vector<std::string> out;
            for (const auto& o : s.spec->observations) out.push_back(o.name);
            return out;
          },
          "list of str: the uncontrollable propositions, in the spec's order (bit i of "
          "``sigma_u``)")
      .def_property_readonly(
          "behaviours",
          [](const PySpec& s) {
            std::vector<std::string> out;
            for (const auto& b : s.spec->behaviours) out.push_back(b.name);
            return out;
          },
          "list of str: the controllable propositions (behaviours), in the spec's order")
      .def_property_readonly(
          "formula", [](const PySpec& s) { return ParseFormula(logic::ToString(s.spec->formula)); },
          "Formula: the spec's LTL formula")
      .def_property_readonly(
          "automaton", [](PySpec& s) { return s.Config().automaton; },
          "Automaton: the planner's state-based automaton (translated on first use)")
      .def("check", &Check,
           R"doc(The static deadlock analysis and the grammar check (``rtlplan check``).

Returns
-------
CheckReport

Raises
------
rtlplan.Error
    When the formula's translation exceeds the spec's ``max_states`` or ``max_work``.
)doc")
      .def(
          "planner",
          [](PySpec& s) {
            s.Config();  // built once, shared by the planners
            return std::make_unique<PyPlanner>(s);
          },
          R"doc(A new task planner for the spec, at its initial state.

Returns
-------
Planner
)doc")
      .def("__repr__", &SpecRepr);
}

}  // namespace rtlplan::python
