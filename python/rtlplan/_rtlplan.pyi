"""Types of rtlplan's extension module, the C++ core (bindings in python/src/).

python/tests/test_typing.py checks these against the module (its names, and the keys
of the dicts it returns) and runs mypy with them on the README's Python session.
"""
import os
from typing import Any, Sequence, TypedDict

import numpy
import numpy.typing

__version__: str

_Path = str | bytes | os.PathLike[str]
_Demos = numpy.typing.ArrayLike | str | os.PathLike[str] | Sequence[
    numpy.typing.ArrayLike | str | os.PathLike[str]]
# The log: a structured array, one row per 10 ms (RunResult.log's fields).
_Log = numpy.ndarray[Any, numpy.dtype[numpy.void]]
# A pandas.DataFrame (Debian's pandas ships no type stubs).
_DataFrame = Any

class Error(ValueError):
    source: str | None
    line: int | None
    column: int | None
    diagnostics: list[str]

# --- Formulas and automata ---------------------------------------------------------

class Formula:
    def __init__(self, text: str) -> None: ...
    def to_spin(self) -> str: ...
    def to_unicode(self) -> str: ...
    @property
    def aps(self) -> list[str]: ...
    def evaluate(self, word: str) -> bool: ...
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...

def simplify(formula: Formula | str, max_work: int = ...) -> Formula: ...

class Automaton:
    @property
    def num_states(self) -> int: ...
    @property
    def num_edges(self) -> int: ...
    @property
    def is_deterministic(self) -> bool: ...
    @property
    def is_state_based(self) -> bool: ...
    @property
    def aps(self) -> list[str]: ...
    @property
    def initial(self) -> int: ...
    def to_hoa(self) -> str: ...
    def to_dot(self, title: str = ...) -> str: ...
    def accepts(self, word: str) -> bool: ...
    def _repr_svg_(self) -> str | None: ...  # set by the package (rtlplan/__init__.py)

def translate(formula: Formula | str, tgba: bool = ..., max_states: int = ...,
              max_work: int = ...) -> Automaton: ...
def read_hoa(text: str) -> Automaton: ...

# --- Specs and the planner ---------------------------------------------------------

class Decision:
    @property
    def behaviour(self) -> str | None: ...
    @property
    def status(self) -> str: ...
    @property
    def state(self) -> int: ...
    @property
    def next_state(self) -> int: ...
    @property
    def state_set(self) -> list[int]: ...
    @property
    def new_instance(self) -> bool: ...
    @property
    def replanned(self) -> bool: ...

class _Explanation(TypedDict):
    state_set: list[int]
    plan: list[int]
    plan_loop_start: int
    edge_label: str
    behaviour: str
    reason: str

class Planner:
    def tick(self, observations: dict[str, bool], complete: bool = ...) -> Decision: ...
    def explain(self) -> _Explanation: ...
    def reset(self) -> None: ...

class _Conjunct(TypedDict):
    conjunct: str
    in_fragment: bool
    reason: str

class CheckReport:
    @property
    def holds(self) -> bool: ...
    @property
    def verdict(self) -> str: ...
    @property
    def message(self) -> str: ...
    @property
    def witness(self) -> list[dict[str, bool]]: ...
    @property
    def grammar(self) -> list[_Conjunct]: ...
    @property
    def reachable_states(self) -> int: ...
    @property
    def configurations(self) -> int: ...
    @property
    def relevant(self) -> list[str]: ...
    def __bool__(self) -> bool: ...

class Spec:
    @staticmethod
    def load(path: _Path, max_states: int = ..., max_work: int = ...) -> Spec: ...
    @staticmethod
    def from_yaml(text: str, name: str = ..., max_states: int = ...,
                  max_work: int = ...) -> Spec: ...
    @property
    def task(self) -> str: ...
    @property
    def observations(self) -> list[str]: ...
    @property
    def behaviours(self) -> list[str]: ...
    @property
    def formula(self) -> Formula: ...
    @property
    def automaton(self) -> Automaton: ...
    def check(self) -> CheckReport: ...
    def planner(self) -> Planner: ...

# --- Runs, scenarios, sessions -----------------------------------------------------

class _Verdict(TypedDict):
    holds: bool
    detail: str
    margin: float | None
    unit: str

class _Stuck(TypedDict):
    at: float
    distance: float
    by: str | None
    clearance: float

class _Reach(TypedDict):
    behaviour: str | None
    target: str
    start: float
    deadline: float
    epsilon: float
    reached_at: float | None
    met: bool
    judged: bool
    interrupted: bool
    min_distance: float
    stuck: _Stuck | None

class _Switching(TypedDict):
    count: int
    most_in_a_second: int
    most_at: float
    shortest_back: float | None
    switch_rate_limit: float
    dwell_limit: float

class _Figures(TypedDict):
    min_barrier: float | None
    min_barrier_controller: float | None
    min_person_distance: float | None
    min_person_clearance: float | None
    deadlock_ticks: int
    rejected_ticks: int
    qp_infeasible: int
    qp_relaxed: int
    watchdog_trips: int
    switches: int
    most_switches_in_a_second: int

class _Timing(TypedDict):
    median_us: float
    p99_us: float
    max_us: float
    max_at: float
    max_cause: str
    first_us: float
    over_period: int
    slow: int
    involuntary_switches: int
    page_faults: int
    explain: str

class RunResult:
    @property
    def verdicts(self) -> dict[str, _Verdict]: ...
    @property
    def all_hold(self) -> bool: ...
    @property
    def satisfied(self) -> bool: ...
    @property
    def duration(self) -> float: ...
    @property
    def plant(self) -> str: ...
    @property
    def behaviours(self) -> list[str]: ...
    @property
    def observations(self) -> list[str]: ...
    @property
    def switches(self) -> list[tuple[float, str | None]]: ...
    @property
    def word(self) -> list[tuple[float, dict[str, bool], str | None]]: ...
    @property
    def reaches(self) -> list[_Reach]: ...
    @property
    def events(self) -> list[dict[str, Any]]: ...
    @property
    def switching(self) -> _Switching: ...
    @property
    def notes(self) -> str: ...
    @property
    def min_barrier(self) -> float: ...
    @property
    def figures(self) -> _Figures: ...
    @property
    def wall_seconds(self) -> float: ...
    @property
    def tick_us(self) -> tuple[float, float]: ...
    @property
    def timing(self) -> _Timing: ...
    @property
    def log(self) -> _Log: ...
    def to_pandas(self) -> _DataFrame: ...  # set by the package (rtlplan/__init__.py)
    def __bool__(self) -> bool: ...

class _SoFar(TypedDict):
    reaches_met: int
    reaches_judged: int
    switches: int
    min_barrier: float
    min_person_distance: float
    deadlock_ticks: int
    rejected_ticks: int

_State = TypedDict("_State", {
    "t": float,
    "q": numpy.typing.NDArray[numpy.float64],
    "x": numpy.typing.NDArray[numpy.float64],
    "x_ref_dot": numpy.typing.NDArray[numpy.float64],
    "target": numpy.typing.NDArray[numpy.float64],
    "speed": float,
    "contact_force": float,
    "behaviour": str | None,
    "status": str,
    "state": int,
    "next_state": int,
    "state_set": int,
    "observations": dict[str, bool],
    "overridden": list[str],
    "barrier": float,
    "stl_barrier": float,
    "lyapunov": float,
    "eta": float,
    "so_far": _SoFar,
})

class Session:
    def tick(self, n: int = ...) -> int: ...
    def observe(self, name: str, value: bool | None) -> None: ...
    def event(self, event: dict[str, Any]) -> None: ...
    def state(self) -> _State: ...
    def finish(self) -> RunResult: ...
    @property
    def log(self) -> _Log: ...
    @property
    def time(self) -> float: ...
    @property
    def finished(self) -> bool: ...
    @property
    def observation_names(self) -> list[str]: ...
    @property
    def behaviours(self) -> list[str]: ...

class Scenario:
    @staticmethod
    def load(path: _Path, overrides: dict[str, Any] | None = ...) -> Scenario: ...
    @property
    def name(self) -> str: ...
    @property
    def duration(self) -> float: ...
    @property
    def plant(self) -> str: ...
    @property
    def seed(self) -> int: ...
    @property
    def spec_path(self) -> str: ...
    @property
    def scene_path(self) -> str: ...
    @property
    def events(self) -> list[dict[str, Any]]: ...
    def run(self, plant: str | None = ..., seed: int | None = ..., duration: float | None = ...,
            record: _Path | None = ...) -> RunResult: ...
    def session(self, plant: str | None = ..., seed: int | None = ...,
                duration: float | None = ...) -> Session: ...

def run(scenario: _Path, plant: str | None = ..., seed: int | None = ...,
        duration: float | None = ..., record: _Path | None = ...,
        overrides: dict[str, Any] | None = ...) -> RunResult: ...
def read_recording(path: _Path) -> dict[str, Any]: ...

# --- The ROS 2 bridge ---------------------------------------------------------------

def bridge(scenario: _Path, duration: float | None = ...,
           overrides: dict[str, Any] | None = ...) -> tuple[RunResult, dict[str, Any]]: ...
def sim_robot(scenario: _Path, lockstep: bool = ..., rate: float = ..., idle: float = ...,
              wait: float = ..., duration: float | None = ...,
              overrides: dict[str, Any] | None = ...) -> dict[str, Any]: ...
def bridge_topics(scenario: _Path,
                  overrides: dict[str, Any] | None = ...) -> list[dict[str, Any]]: ...

# --- Learning ----------------------------------------------------------------------

class _ModelReport(TypedDict):
    rmse_per_demo: list[float]
    rmse: float
    orientation_rmse_per_demo: list[float]
    path_distance: tuple[float, float]
    diverged: int
    period: float
    demo_period: float
    warnings: list[str]
    bad_fit: bool

class Model:
    @property
    def method(self) -> str: ...
    @property
    def rmse(self) -> float | None: ...
    @property
    def rmse_per_demo(self) -> list[float] | None: ...
    @property
    def orientation_rmse_per_demo(self) -> list[float] | None: ...
    @property
    def period(self) -> float | None: ...
    @property
    def path_distance(self) -> tuple[float, float] | None: ...
    @property
    def seconds(self) -> float: ...
    @property
    def warnings(self) -> list[str]: ...
    @property
    def notes(self) -> list[str]: ...
    @property
    def bad_fit(self) -> bool: ...
    @property
    def training(self) -> dict[str, Any]: ...
    @property
    def full_pose(self) -> bool: ...
    def velocity(self, x: numpy.typing.ArrayLike) -> list[float]: ...
    def twist(self, x: numpy.typing.ArrayLike,
              q: numpy.typing.ArrayLike) -> tuple[list[float], list[float]]: ...
    def evaluate(self, demos: _Demos, demo: list[int] | None = ..., samples: int = ...,
                 max_rmse: float = ..., max_period_error: float = ...) -> _ModelReport: ...
    def rollout(self, x0: numpy.typing.ArrayLike, seconds: float,
                dt: float = ...) -> numpy.typing.NDArray[numpy.float64]: ...
    def save(self, path: _Path) -> None: ...

def learn(demos: _Demos, method: str = ..., samples: int = ..., harmonics: int | None = ...,
          gain: float = ..., look_ahead: int = ..., iterations: int = ...,
          max_seconds: float = ..., seed: int = ..., batch: int = ..., push_sigma: float = ...,
          demo: list[int] | None = ..., strict: bool = ..., max_rmse: float = ...,
          max_period_error: float = ..., stroke: str = ..., pose: str = ...,
          orientation_gain: float = ..., max_orientation_rmse: float = ...,
          max_work: int = ...) -> Model: ...
def import_model(weights: _Path, demo: _Demos, index: int = ..., samples: int = ...,
                 look_ahead: int = ..., max_rmse: float = ...,
                 max_period_error: float = ...) -> Model: ...
def has_node_trainer() -> bool: ...
def load_model(path: _Path) -> Model: ...
