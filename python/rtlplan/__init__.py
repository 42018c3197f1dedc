"""rtlplan: reactive temporal-logic planning and safe motion control, from Python.

The same C++ as the ``rtlplan`` command: LTL formulas and their automata, RTL specs,
the static deadlock analysis, the reactive task planner, closed-loop runs and
sessions ticked from Python, and nominal motions learned from demonstrations.

>>> import rtlplan
>>> a = rtlplan.translate("G(hot -> F stir)")
>>> a.accepts("hot; cycle{stir}")
True

Bad input raises :class:`rtlplan.Error`, whose message is the located diagnostic
the command line prints, with ``.source``, ``.line`` and ``.column``.
"""
import shutil
import subprocess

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
    has_node_trainer,
    import_model,
    learn,
    load_model,
    read_hoa,
    read_recording,
    run,
    simplify,
    translate,
)

from ._rtlplan import __version__  # noqa: E402,F401
from .sweeps import SweepError, falsify, sweep, sweep_report  # noqa: E402,F401

__all__ = [
    "Automaton", "CheckReport", "Decision", "Error", "Formula", "Model", "Planner",
    "RunResult", "Scenario", "Session", "Spec", "has_node_trainer", "import_model", "learn", "load_model", "read_hoa", "read_recording", "run",
    "simplify", "translate", "sweep", "falsify", "sweep_report", "SweepError",
]


def _automaton_svg(self):
    """The automaton drawn by Graphviz (``dot``), for Jupyter; None without it."""
    dot = shutil.which("dot")
    if dot is None:
        return None
    done = subprocess.run([dot, "-Tsvg"], input=self.to_dot().encode(), capture_output=True,
                          timeout=30, check=False)
    return done.stdout.decode() if done.returncode == 0 else None


Automaton._repr_svg_ = _automaton_svg
