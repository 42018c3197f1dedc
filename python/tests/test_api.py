"""The package reads like Python: every public name has a numpy-style docstring that
names its parameters (and what it returns), every class a repr that says what the
object is, signatures name rtlplan's types (never C++'s), and the namespace holds only
rtlplan's names."""
import dataclasses
import inspect
import os
import pathlib
import re
import types

import numpy as np
import pytest

import rtlplan
import rtlplan.sweeps

ROOT = pathlib.Path(os.environ.get("RTLPLAN_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
MODULES = [rtlplan, rtlplan.sweeps]
DEFAULT_REPR = re.compile(r"<[\w.]+ object at 0x[0-9a-f]+>")


# --- Walking the public names --------------------------------------------------------

def public_names():
    """(qualified name, object) for every name in the modules' __all__, and for every
    public member a public class defines itself (its constructor included)."""
    seen = set()
    for module in MODULES:
        for name in module.__all__:
            obj = getattr(module, name)
            if id(obj) in seen:
                continue
            seen.add(id(obj))
            yield f"{module.__name__}.{name}", obj
            if isinstance(obj, type):
                for member, value in vars(obj).items():
                    if member.startswith("_") and member != "__init__":
                        continue
                    if member == "__init__" and isinstance(value, types.FunctionType):
                        continue  # a Python class: its docstring says its parameters
                    yield f"{module.__name__}.{name}.{member}", value


def split_top_level(text):
    """Splits a parameter list at the commas outside brackets and quotes."""
    parts, depth, quote, start = [], 0, None, 0
    for i, c in enumerate(text):
        if quote:
            quote = None if c == quote else quote
        elif c in "'\"":
            quote = c
        elif c in "([{":
            depth += 1
        elif c in ")]}":
            depth -= 1
        elif c == "," and depth == 0:
            parts.append(text[start:i])
            start = i + 1
    parts.append(text[start:])
    return [p.strip() for p in parts if p.strip()]


def pybind_signature(f):
    """(parameters, returns) from the signature line pybind11 puts first in __doc__."""
    line = (f.__doc__ or "").split("\n", 1)[0]
    m = re.match(r"^\w+\((.*)\)(?: -> (.*))?$", line)
    assert m, f"{f!r}: no signature line in its docstring: {line!r}"
    params = [re.split(r"[:=]", p, 1)[0].strip() for p in split_top_level(m.group(1))]
    return [p for p in params if p != "self"], m.group(2) or "None", line


def describe(obj):
    """(docstring body, parameter names, what it returns, signature text) of a
    callable, its constructor for a class; None for what is not called."""
    if isinstance(obj, (staticmethod, classmethod)):
        obj = obj.__func__
    if isinstance(obj, property):
        return None
    if isinstance(obj, type):
        init = vars(obj).get("__init__")
        if init is None or isinstance(init, types.WrapperDescriptorType):  # made elsewhere
            return obj.__doc__ or "", [], "None", ""
        if isinstance(init, types.FunctionType):
            params = list(inspect.signature(init).parameters)[1:]
        else:
            params, _, _ = pybind_signature(init)
        return obj.__doc__ or "", params, "None", ""
    if isinstance(obj, types.BuiltinFunctionType) or type(obj).__name__ == "instancemethod":
        f = getattr(obj, "__func__", obj)
        params, returns, line = pybind_signature(f)
        return f.__doc__.split("\n", 1)[1] if "\n" in f.__doc__ else "", params, returns, line
    if isinstance(obj, types.FunctionType):
        sig = inspect.signature(obj)
        params = [p for p in sig.parameters if p not in ("self", "cls")]
        returns = sig.return_annotation
        returns = "None" if returns in (None, "None") else str(returns)
        return obj.__doc__ or "", params, returns, ""
    return None


def documents(doc, param):
    """Whether a numpy-style Parameters (or Attributes) section names `param`:
    a line ``param : type`` (or ``a, param : type``)."""
    return re.search(rf"^\s*(\w+, )*{re.escape(param)}(, \w+)* :", doc, re.M) is not None


CALLABLES = [(name, obj) for name, obj in public_names()
             if not isinstance(obj, property) and describe(obj) is not None]


def test_the_walk_covers_the_package():
    names = {name for name, _ in public_names()}
    # Spot checks that the walk reaches members, constructors and the sweeps.
    for expected in ["rtlplan.Spec.load", "rtlplan.Session.tick", "rtlplan.Formula.__init__",
                     "rtlplan.RunResult.to_pandas", "rtlplan.learn",
                     "rtlplan.sweeps.Report.plot", "rtlplan.sweeps.clopper_pearson",
                     "rtlplan.sweeps.Sweep.runs"]:
        assert expected in names
    assert len(CALLABLES) > 60


@pytest.mark.parametrize("name,obj", CALLABLES, ids=[n for n, _ in CALLABLES])
def test_every_public_callable_documents_its_parameters(name, obj):
    doc, params, returns, _ = describe(obj)
    summary = doc.strip().split("\n", 1)[0]
    assert summary, f"{name} has no docstring"
    if params:
        section = "Attributes" if isinstance(obj, type) and "Parameters" not in doc else "Parameters"
        assert re.search(rf"^\s*{section}\n\s*-{{{len(section)}}}$", doc, re.M), \
            f"{name}: no numpy-style Parameters section for {params}"
        missing = [p for p in params if not documents(doc, p)]
        assert not missing, f"{name}: the docstring does not describe {missing}"
    if returns not in ("None", "") and not isinstance(obj, type):
        assert re.search(r"^\s*(Returns\n\s*-{7}|Yields\n\s*-{6})$", doc, re.M), \
            f"{name}: returns {returns} but has no Returns section"


PROPERTIES = [(name, obj) for name, obj in public_names() if isinstance(obj, property)]


@pytest.mark.parametrize("name,obj", PROPERTIES, ids=[n for n, _ in PROPERTIES])
def test_every_property_says_what_it_holds(name, obj):
    doc = (obj.__doc__ or "").strip()
    assert doc, f"{name} has no docstring"
    # pybind11 puts the getter's signature first; what follows is ours.
    assert not doc.startswith("(self"), f"{name} has only pybind11's signature: {doc!r}"


def test_dataclass_fields_are_documented():
    for module in MODULES:
        for name in module.__all__:
            cls = getattr(module, name)
            if dataclasses.is_dataclass(cls):
                for f in dataclasses.fields(cls):
                    assert documents(cls.__doc__, f.name), f"{name}.{f.name} is not documented"


# --- Signatures ----------------------------------------------------------------------

SIGNATURES = [(name, describe(obj)[3]) for name, obj in CALLABLES if describe(obj)[3]]


@pytest.mark.parametrize("name,line", SIGNATURES, ids=[n for n, _ in SIGNATURES])
def test_signatures_name_python_types(name, line):
    assert "::" not in line, f"{name}: a C++ type in the signature: {line}"
    assert "_rtlplan" not in line, f"{name}: the private module in the signature: {line}"
    assert not re.search(r": object\b|-> object\b", line), f"{name}: an untyped object: {line}"


def test_classes_and_functions_say_they_are_rtlplans():
    assert repr(rtlplan.Session) == "<class 'rtlplan.Session'>"
    assert rtlplan.Spec.__module__ == "rtlplan" and rtlplan.translate.__module__ == "rtlplan"
    assert rtlplan._rtlplan.__name__ == "rtlplan._rtlplan"  # the module keeps its own name
    assert "-> rtlplan.Session" in rtlplan.Scenario.session.__doc__.split("\n", 1)[0]


def test_the_namespace_holds_only_rtlplans_names():
    stray = [n for n, v in vars(rtlplan).items()
             if not n.startswith("_") and isinstance(v, types.ModuleType)
             and not v.__name__.startswith("rtlplan")]
    assert stray == []  # no shutil, subprocess, ...
    assert set(rtlplan.__all__) <= set(dir(rtlplan))
    assert re.fullmatch(r"\d+\.\d+\.\d+", rtlplan.__version__)


# --- Reprs ---------------------------------------------------------------------------

def test_every_public_class_has_its_own_repr():
    for module in MODULES:
        for name in module.__all__:
            cls = getattr(module, name)
            if isinstance(cls, type):
                assert cls.__repr__ is not object.__repr__, f"{name} has the default repr"


def circle_demo(period=4.0, n=400, radius=0.08):
    t = np.linspace(0.0, period, n)
    a = 2 * np.pi * t / period
    return np.column_stack([t, 0.45 + radius * np.cos(a), radius * np.sin(a), 0.02 + 0 * t])


def test_reprs_say_what_the_object_is(tmp_path):
    spec = rtlplan.Spec.load(ROOT / "examples/hot_pan/hot_pan.yaml")
    planner = spec.planner()
    assert repr(planner).startswith("<rtlplan.Planner hot pan: not ticked yet, automaton of ")
    scenario = rtlplan.Scenario.load(ROOT / "examples/kitchen.yaml")
    session = scenario.session(duration=0.5)
    assert repr(session) == "<rtlplan.Session kitchen: t = 0 s of 0.5 s, hold (ok)>"
    try:
        rtlplan.Formula("G (a")
    except rtlplan.Error as e:
        error = e
    sweep = rtlplan.sweeps.load_sweep(ROOT / "examples/sweeps/whiteboard_pushes.yaml")
    expected = {
        "Formula": (rtlplan.Formula("G(hot -> F stir)"), "rtlplan.Formula('G(hot -> Fstir)')"),
        "Automaton": (rtlplan.translate("G F a"), "<rtlplan.Automaton: "),
        "Spec": (spec, "<rtlplan.Spec hot pan: observations [hot], behaviours [stir, press]>"),
        "CheckReport": (spec.check(), "<rtlplan.CheckReport hot pan: holds, "),
        "Decision": (planner.tick({"hot": True}), "<rtlplan.Decision stir (ok)>"),
        "Scenario": (scenario, "<rtlplan.Scenario kitchen: 60 s, kinematic, "),
        "Model": (rtlplan.learn(circle_demo(), harmonics=4), "<rtlplan.Model fourier, rmse "),
        "Error": (error, 'Error("<formula>:1:5: error: expected'),
        "SweepError": (rtlplan.SweepError("bad", "f.yaml", 2, 3),
                       "SweepError('f.yaml:2:3: error: bad')"),
        "Sweep": (sweep, "Sweep(path="),
        "Run": (next(sweep.runs()), "Run(index=0, "),
    }
    expected["Planner"] = (planner, "<rtlplan.Planner hot pan: 1 tick, last stir (ok), ")
    session.tick(250)
    assert repr(session).startswith("<rtlplan.Session kitchen: t = 0.25 s of 0.5 s, scoop")
    result = session.finish()
    expected["Session"] = (session, "<rtlplan.Session kitchen: finished, judged by finish()>")
    expected["RunResult"] = (result, "<rtlplan.RunResult kitchen: 0.25 s, ")
    for name, (obj, start) in expected.items():
        text = repr(obj)
        assert not DEFAULT_REPR.search(text), f"{name}: {text}"
        assert text.startswith(start), f"{name}: {text!r} does not start with {start!r}"
    # Durations as a person writes them, never std::to_string's 60.000000.
    assert "60.000000" not in repr(scenario) and "000000" not in repr(result)


# --- Under another interpreter -------------------------------------------------------

def test_the_build_names_the_interpreter_it_is_for():
    import platform

    from rtlplan import _build_info

    assert _build_info.python_version == platform.python_version()  # the suite runs it
    assert _build_info.version == rtlplan.__version__


def test_another_interpreter_is_told_which_one_the_module_is_for(tmp_path):
    """pybind11 says only "initialization failed"; the package says which interpreter
    the module was built for, which one this is, and whether numpy imports."""
    import platform
    import shutil
    import subprocess
    import sys

    package = tmp_path / "rtlplan"
    shutil.copytree(pathlib.Path(rtlplan.__file__).parent, package)
    info = package / "_build_info.py"
    text = re.sub(r'python_version = ".*"', 'python_version = "3.99.0"', info.read_text())
    text = re.sub(r'python_executable = ".*"', 'python_executable = "/opt/py399/bin/python3"', text)
    info.write_text(text)
    code = "import sys\nsys.modules['numpy'] = None  # as an interpreter without numpy\nimport rtlplan\n"
    # From tmp_path: `-c` puts the working directory first on sys.path (ctest's holds
    # the build's package).
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env=dict(os.environ, PYTHONPATH=str(tmp_path)), cwd=tmp_path,
                          timeout=120, check=False)
    assert done.returncode == 1
    message = done.stderr[done.stderr.index("ImportError: rtlplan's"):]
    lines = message.splitlines()
    assert lines[0].startswith("ImportError: rtlplan's extension module did not load: "
                               "initialization failed (") and "numpy" in lines[0]
    assert lines[1:] == [
        f"It was built for Python 3.99.0 (/opt/py399/bin/python3); this is Python "
        f"{platform.python_version()} ({sys.executable}).",
        "numpy does not import here (import of numpy halted; None in sys.modules); "
        "the module needs it.",
        f"Run /opt/py399/bin/python3, or build rtlplan for this interpreter: "
        f"cmake -DPython3_EXECUTABLE={sys.executable} ...",
    ]
