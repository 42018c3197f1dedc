"""rtlplan: reactive temporal-logic planning and safe motion control, from Python.

The same C++ as the ``rtlplan`` command: LTL formulas and their automata, RTL specs,
the static deadlock analysis, the reactive task planner, closed-loop runs and
sessions ticked from Python, and nominal motions learned from demonstrations.

>>> import rtlplan
>>> a = rtlplan.translate("G(hot -> F stir)")
>>> a.accepts("hot; cycle{stir}")
True

Bad input raises :class:`rtlplan.Error`, whose message is the located diagnostic
the command line prints, with ``.source``, ``.line`` and ``.column``. The package is
typed (``_rtlplan.pyi``, ``py.typed``): mypy checks code that uses it.
"""
from . import _build_info


def _not_loaded(error: ImportError) -> str:
    """Why the extension module did not load: the interpreter it was built for against
    this one, and whether numpy imports here (pybind11's "initialization failed" hides
    both in a chained exception)."""
    import sys

    here = f"Python {sys.version.split()[0]} ({sys.executable or 'unknown executable'})"
    built = f"Python {_build_info.python_version} ({_build_info.python_executable})"
    cause = error.__cause__ or error.__context__
    because = f" ({type(cause).__name__}: {cause})" if cause is not None else ""
    lines = [f"rtlplan's extension module did not load: {error}{because}"]
    same = sys.version.split()[0] == _build_info.python_version
    if same:
        lines.append(f"It was built for {built}, the same version as this {here}.")
    else:
        lines.append(f"It was built for {built}; this is {here}.")
    try:
        import numpy  # noqa: F401
    except ImportError as e:
        lines.append(f"numpy does not import here ({e}); the module needs it.")
    else:
        lines.append("numpy imports here.")
    if not same:
        lines.append(f"Run {_build_info.python_executable}, or build rtlplan for this "
                     f"interpreter: cmake -DPython3_EXECUTABLE={sys.executable} ...")
    return "\n".join(lines)


try:
    from ._rtlplan import (  # noqa: F401
        Automaton,
        CheckReport,
        Decision,
        Error,
        Formula,
        Model,
        Planner,
        RunResult,
        Scenario,
        Session,
        Spec,
        __version__,
        bridge,
        bridge_topics,
        has_node_trainer,
        import_model,
        learn,
        load_model,
        read_hoa,
        read_recording,
        run,
        sim_robot,
        simplify,
        translate,
    )
except ImportError as _error:
    raise ImportError(_not_loaded(_error)) from _error

from .sweeps import SweepError, falsify, sweep, sweep_report  # noqa: E402,F401

__all__ = [
    "Automaton", "CheckReport", "Decision", "Error", "Formula", "Model", "Planner",
    "RunResult", "Scenario", "Session", "Spec", "has_node_trainer", "import_model", "learn",
    "load_model", "read_hoa", "read_recording", "run", "simplify", "translate", "sweep",
    "falsify", "sweep_report", "SweepError", "bridge", "bridge_topics", "sim_robot",
]


def _automaton_svg(self: Automaton) -> str | None:
    """The automaton drawn by Graphviz (``dot``), for Jupyter.

    Returns
    -------
    str or None
        SVG text; None without Graphviz's ``dot`` or when it fails.
    """
    import shutil
    import subprocess

    dot = shutil.which("dot")
    if dot is None:
        return None
    done = subprocess.run([dot, "-Tsvg"], input=self.to_dot().encode(), capture_output=True,
                          timeout=30, check=False)
    return done.stdout.decode() if done.returncode == 0 else None


def _run_to_pandas(self: RunResult):
    """The run's log as a pandas DataFrame, with the CSV log's columns.

    The columns are those ``rtlplan run --log FILE`` writes, by the same names, in the
    same order and units (docs/formats.md §7): ``t`` (s), ``q1`` … ``q7`` (rad), ``x``,
    ``y``, ``z`` (m), ``xd_ref``, ``yd_ref``, ``zd_ref`` (m/s), ``behaviour`` (the
    behaviour's name, ``'hold'``; a categorical), ``state``, ``state_set``, ``sigma_u``,
    ``barrier``, ``stl_barrier``, ``lyapunov`` (m²), ``eta``, ``contact_force`` (N),
    ``plan_status``, ``qp_status``, ``blending`` (bool), ``x_star``, ``y_star``,
    ``z_star`` (m), ``orientation_error`` (rad). After them: ``status`` (the plan
    status's name) and one bool column ``sigma.NAME`` per observation (σu decoded).
    One row per 10 ms; ``pandas.read_csv`` of the CSV gives the same first 30 columns.

    Returns
    -------
    pandas.DataFrame

    Raises
    ------
    ImportError
        Without pandas (Debian's ``python3-pandas``).
    """
    try:
        import pandas as pd  # type: ignore[import]  # (no stubs in Debian)
    except ImportError as e:
        raise ImportError("RunResult.to_pandas() needs pandas "
                          "(Debian: apt-get install python3-pandas)") from e
    log = self.log
    columns = {"t": log["t"]}
    for j in range(7):
        columns[f"q{j + 1}"] = log["q"][:, j]
    for a, name in enumerate("xyz"):
        columns[name] = log["x"][:, a]
    for a, name in enumerate("xyz"):
        columns[f"{name}d_ref"] = log["x_ref_dot"][:, a]
    behaviours = list(dict.fromkeys(["hold", *self.behaviours]))
    columns["behaviour"] = pd.Categorical(log["behaviour_name"], categories=behaviours)
    for name in ["state", "state_set", "sigma_u", "barrier", "stl_barrier", "lyapunov", "eta",
                 "contact_force", "plan_status", "qp_status", "blending"]:
        columns[name] = log[name]
    for a, name in enumerate("xyz"):
        columns[f"{name}_star"] = log["target"][:, a]
    columns["orientation_error"] = log["orientation_error"]
    columns["status"] = pd.Categorical(log["status"],
                                       categories=["ok", "holding", "deadlock", "rejected"])
    for name in self.observations:
        columns[f"sigma.{name}"] = log["sigma"][name]
    return pd.DataFrame(columns)


# Methods written in Python (set with setattr: the stubs declare them on the classes).
setattr(Automaton, "_repr_svg_", _automaton_svg)
setattr(RunResult, "to_pandas", _run_to_pandas)
