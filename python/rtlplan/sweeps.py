"""Sweeps and falsification: thousands of closed-loop runs on Dask, results in SQLite.

A sweep file (docs/sweeps.md) names scenarios, seeds and parameter axes; it expands,
always in the same order, into numbered runs. Each run is ``rtlplan.run(scenario,
overrides=...)`` on a Dask worker; the client stores every finished run (its
parameters, every verdict with the margin behind it, the figures, wall time, build) in
one SQLite file, one transaction per run. A sweep started again runs only what the file
lacks; a run is stored at most once (its key is the primary key).

>>> import rtlplan
>>> rtlplan.sweep("examples/sweeps/whiteboard_pushes.yaml", "pushes.sqlite")  # doctest: +SKIP
>>> print(rtlplan.sweep_report("pushes.sqlite").text())                      # doctest: +SKIP

Front ends: ``rtlplan sweep``, ``rtlplan falsify`` (the command line runs ``python3 -m
rtlplan``) and the functions here.
"""
from __future__ import annotations

import argparse
import contextlib
import datetime
import hashlib
import itertools
import json
import math
import os
import shlex
import socket
import sqlite3
import sys
import time
from dataclasses import dataclass, field
from typing import Any, Callable, Iterable, Iterator

__all__ = [
    "SweepError", "Sweep", "Run", "Falsification", "Parameter", "Report", "Worst",
    "load_sweep", "sweep", "falsify", "sweep_report", "clopper_pearson", "write_slurm",
    "run_slurm_task", "collect",
]

MAX_FILE_BYTES = 1 << 20
MAX_RUNS = 1_000_000
MAX_AXES = 16
MAX_VALUES = 10_000
MAX_SCENARIOS = 64
MAX_NODES = 200_000
MAX_BUDGET = 100_000
SCHEMA_VERSION = 1


# --- Errors --------------------------------------------------------------------------

class SweepError(ValueError):
    """A mistake in a sweep file, a results file or an argument, with its place.

    ``str(e)`` is ``file:line:column: error: message``; ``.source``, ``.line`` and
    ``.column`` (1-based, 0 when the mistake has no place) say where.

    Parameters
    ----------
    message : str
        What is wrong, without the place (``.message``).
    source : str, default ""
        The file the mistake is in; none when empty.
    line, column : int, default 0
        Where in it, 1-based; 0 when the mistake has no place.
    """

    def __init__(self, message: str, source: str = "", line: int = 0, column: int = 0):
        self.message, self.source, self.line, self.column = message, source, line, column
        place = source
        if source and line > 0:
            place += f":{line}:{column}"
        super().__init__(f"{place}: error: {message}" if place else f"error: {message}")


# --- Reading the sweep file ------------------------------------------------------------

class _Reader:
    """Typed reads over PyYAML's composed nodes, every mistake placed in the file."""

    def __init__(self, text: str, source: str):
        import yaml  # Debian's python3-yaml

        self.source = source
        self.nodes = 0
        if len(text.encode("utf-8", "surrogatepass")) > MAX_FILE_BYTES:
            raise SweepError(f"the file has more than {MAX_FILE_BYTES} bytes", source, 1, 1)
        for i, ch in enumerate(text):
            if (ord(ch) < 0x20 and ch not in "\n\r\t") or ch == "\x7f":
                line = text.count("\n", 0, i) + 1
                col = i - (text.rfind("\n", 0, i) + 1) + 1
                raise SweepError("a control character in the file", source, line, col)
        try:
            docs = list(yaml.compose_all(text, Loader=yaml.SafeLoader))
        except yaml.MarkedYAMLError as e:
            m = e.problem_mark or e.context_mark
            raise SweepError(f"YAML syntax: {e.problem or e.context}", source,
                             (m.line + 1) if m else 0, (m.column + 1) if m else 0) from None
        except (yaml.YAMLError, RecursionError) as e:
            raise SweepError(f"YAML cannot be read: {type(e).__name__}", source, 1, 1) from None
        if len(docs) > 1:
            raise SweepError("a second YAML document: one file holds one sweep", source,
                             docs[1].start_mark.line + 1, docs[1].start_mark.column + 1)
        self.root = docs[0] if docs else None

    def fail(self, node, message: str):
        if node is None:
            raise SweepError(message, self.source, 1, 1)
        raise SweepError(message, self.source, node.start_mark.line + 1,
                         node.start_mark.column + 1)

    def mapping(self, node, what: str) -> dict:
        import yaml

        if not isinstance(node, yaml.MappingNode):
            self.fail(node, f"{what} must be a mapping")
        out = {}
        for k, v in node.value:
            if not isinstance(k, yaml.ScalarNode):
                self.fail(k, "a key must be a name, not a list or a mapping")
            if k.value in out:
                self.fail(k, f"key '{k.value}' is given twice in this mapping")
            out[k.value] = (k, v)
        return out

    def check_keys(self, entries: dict, known: Iterable[str], context: str):
        known = list(known)
        for name, (k, _) in entries.items():
            if name not in known:
                import difflib

                near = difflib.get_close_matches(name, known, n=1)
                hint = f"; did you mean '{near[0]}'?" if near else f" (expected {', '.join(known)})"
                self.fail(k, f"unknown key '{name}' in {context}{hint}")

    def value(self, node, depth: int = 0) -> Any:
        """A YAML value as Python: plain scalars as int or float when they read as one
        (finite), true/false/null; quoted ones as str; lists and mappings."""
        import yaml

        self.nodes += 1
        if self.nodes > MAX_NODES:
            self.fail(node, f"more than {MAX_NODES} YAML nodes (aliases that expand?)")
        if depth > 32:
            self.fail(node, "nested more than 32 levels deep")
        plain_tags = ("tag:yaml.org,2002:str", "tag:yaml.org,2002:int", "tag:yaml.org,2002:float",
                      "tag:yaml.org,2002:bool", "tag:yaml.org,2002:null",
                      "tag:yaml.org,2002:seq", "tag:yaml.org,2002:map",
                      "tag:yaml.org,2002:timestamp")
        if node.tag not in plain_tags:
            self.fail(node, f"a YAML tag ({node.tag}) is not taken: write the value plainly")
        if isinstance(node, yaml.ScalarNode):
            if node.style in ("'", '"', "|", ">"):
                return node.value
            text = node.value
            if not text.isascii():
                return text
            if text in ("true", "True", "TRUE"):
                return True
            if text in ("false", "False", "FALSE"):
                return False
            if text in ("", "~", "null", "Null", "NULL"):
                return None
            if text.lower() in (".nan", ".inf", "+.inf", "-.inf"):
                self.fail(node, f"'{text}' is not a finite number")
            with contextlib.suppress(ValueError):
                return int(text, 10)
            try:
                f = float(text)
            except ValueError:
                return text
            if not math.isfinite(f):
                self.fail(node, f"'{text}' is not a finite number")
            return f
        if isinstance(node, yaml.SequenceNode):
            return [self.value(v, depth + 1) for v in node.value]
        entries = self.mapping(node, "a value")
        return {name: self.value(v, depth + 1) for name, (_, v) in entries.items()}

    def integer(self, node, what: str, lo: int, hi: int) -> int:
        v = self.value(node)
        if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
            self.fail(node, f"'{what}' must be a whole number in [{lo}, {hi}]")
        return v

    def number(self, node, what: str) -> float:
        v = self.value(node)
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            self.fail(node, f"'{what}' must be a number")
        return float(v)

    def string(self, node, what: str) -> str:
        import yaml

        if not isinstance(node, yaml.ScalarNode) or node.value == "":
            self.fail(node, f"'{what}' must be a name or a path (text)")
        if len(node.value) > 4096:
            self.fail(node, f"'{what}' is longer than 4096 bytes")
        return node.value

    def items(self, node, what: str, limit: int) -> list:
        import yaml

        if isinstance(node, yaml.SequenceNode):
            if len(node.value) > limit:
                self.fail(node, f"'{what}' has more than {limit} items")
            if not node.value:
                self.fail(node, f"'{what}' is empty")
            return list(node.value)
        return [node]


def _canonical(key: str) -> str:
    """scenario:a.b is a.b (the scenario is the file a plain key names)."""
    return key[len("scenario:"):] if key.startswith("scenario:") else key


def _overlap(a: str, b: str) -> bool:
    """Whether two key paths set the same value, or one a part of the other's."""
    return a == b or a.startswith(b + ".") or b.startswith(a + ".")


class _Keys:
    """The key paths a sweep sets, each once: a second one that overlaps is an error."""

    def __init__(self, r: _Reader):
        self.r = r
        self.seen: dict[str, str] = {}

    def add(self, node, key: str, what: str) -> str:
        key = _canonical(key)
        for other, other_what in self.seen.items():
            if _overlap(key, other):
                self.r.fail(node, f"'{key}' ({what}) and '{other}' ({other_what}) set the same "
                                  "value: give it once")
        self.seen[key] = what
        return key


def _check_key_path(r: _Reader, node, key: str):
    """An override key as the C++ reader takes it ([scene:|spec:]a.b.0.c)."""
    body = key
    for prefix in ("scene:", "spec:", "scenario:"):
        if body.startswith(prefix):
            body = body[len(prefix):]
            break
    parts = body.split(".")
    if len(parts) > 16 or any(not p for p in parts) or any(
            not all(c.isascii() and (c.isalnum() or c in "_-/") for c in p) for p in parts):
        r.fail(node, f"'{key}' is not a key path: KEY.KEY.INDEX (letters, digits, _-/), "
                     "with scene: or spec: first for those files")


def _did_you_mean(word: str, names: list[str]) -> str:
    import difflib

    near = difflib.get_close_matches(word, names, n=1)
    return f"; did you mean '{near[0]}'?" if near else ""


def _yaml_text(value: Any) -> str:
    """A value as the YAML flow text an override carries (JSON is YAML)."""
    return json.dumps(value, allow_nan=False, separators=(", ", ": "))


def _as_overrides(values: dict) -> dict:
    """The values as the YAML texts rtlplan.run takes: a str stays a string (quoted), as the
    worst-case file writes it."""
    return {k: _yaml_text(v) for k, v in values.items()}


def _same_value_key(value: Any) -> str:
    """Equal values compare equal (0 and 0.0 are one value)."""
    def norm(v):
        if isinstance(v, bool) or v is None or isinstance(v, str):
            return v
        if isinstance(v, (int, float)):
            return float(v)
        if isinstance(v, list):
            return [norm(x) for x in v]
        if isinstance(v, dict):
            return {k: norm(x) for k, x in v.items()}
        return v
    return json.dumps(norm(value), sort_keys=True)


@dataclass(frozen=True)
class Parameter:
    """A falsification parameter: a key path and its range.

    Attributes
    ----------
    key : str
        The key path it sets, as ``rtlplan run --set`` writes it.
    lo, hi : float
        Its range, in the key's own unit.
    integer : bool, default False
        Whether its values are whole numbers.
    """
    key: str
    lo: float
    hi: float
    integer: bool = False

    def value(self, u: float) -> float | int:
        """The parameter's value at a point of the unit interval.

        Parameters
        ----------
        u : float
            In [0, 1] (clamped): 0 is ``lo``, 1 is ``hi``.

        Returns
        -------
        float or int
            An int, rounded, for an integer parameter.
        """
        x = self.lo + min(max(u, 0.0), 1.0) * (self.hi - self.lo)
        return int(round(x)) if self.integer else float(x)


@dataclass
class Falsification:
    """A sweep file's ``falsify:`` section (docs/sweeps.md §5).

    Attributes
    ----------
    verdict : str, default "STL deadlines"
        The verdict whose margin is minimised.
    parameters : list of Parameter
        What the search varies, each within its range.
    budget : int, default 100
        Candidates to try.
    method : {'de', 'random'}, default 'de'
        Differential evolution, or random search.
    seed : int, default 1
        The search's own random seed.
    seeds : list of int, default [1]
        The scenario's seeds each candidate runs with (its margin is the worst of them).
    scenario : str
        The scenario file searched (absolute).
    """
    verdict: str = "STL deadlines"
    parameters: list[Parameter] = field(default_factory=list)
    budget: int = 100
    method: str = "de"
    seed: int = 1
    seeds: list[int] = field(default_factory=lambda: [1])
    scenario: str = ""


@dataclass(frozen=True)
class Run:
    """One run of a sweep: its number, scenario, seed, plant and the values set.

    Attributes
    ----------
    index : int
        Its number in the sweep's order, from 0.
    scenario : str
        The scenario file, an absolute path.
    scenario_name : str
        The scenario as the sweep file wrote it.
    seed : int
        The seed of its random events.
    params : dict
        Axis to value (the plant included when it is an axis).
    overrides : dict
        Everything set: the sweep's ``set:``, the axes, ``random.seed``, the plant.
    """
    index: int
    scenario: str          # absolute path
    scenario_name: str     # as the sweep file wrote it
    seed: int
    params: dict           # axis -> value (plant included when it is an axis)
    overrides: dict        # everything set: the sweep's set:, the axes, random.seed, plant

    @property
    def key(self) -> str:
        """str: the run's identity, a sha256 of its scenario and everything set."""
        return run_key(self.scenario, self.overrides)


def run_key(scenario: str, overrides: dict) -> str:
    """The run's identity: its scenario and everything set, canonically (sha256)."""
    canon = json.dumps({"scenario": os.path.normpath(scenario), "set": overrides},
                       sort_keys=True, allow_nan=False, separators=(",", ":"))
    return hashlib.sha256(canon.encode()).hexdigest()


@dataclass
class Sweep:
    """A sweep file, read and checked: expands into runs (``runs()``, ``count``).

    Attributes
    ----------
    path : str
        The sweep file.
    name : str
        The sweep's name.
    scenarios : list of (str, str)
        Each scenario as written, and its absolute path.
    seeds : list of int
        The seeds every point runs with.
    fixed : dict
        The ``set:`` values every run has.
    axes : list of (str, list)
        Each axis's key path and its values, in the file's order.
    falsification : Falsification or None
        The ``falsify:`` section.
    text_sha : str
        The sha256 of the file's text.
    """
    path: str
    name: str
    scenarios: list[tuple[str, str]]   # (as written, absolute)
    seeds: list[int]
    fixed: dict
    axes: list[tuple[str, list]]
    falsification: Falsification | None
    text_sha: str

    @property
    def count(self) -> int:
        """int: the number of runs: scenarios x axis values x seeds."""
        n = len(self.scenarios) * len(self.seeds)
        for _, values in self.axes:
            n *= len(values)
        return n

    def runs(self) -> Iterator[Run]:
        """Every run, always in the same order: scenario, then axis values (the file's
        order, the last axis fastest), then seed.

        Yields
        ------
        Run
        """
        index = 0
        names = [k for k, _ in self.axes]
        for written, scenario in self.scenarios:
            for point in itertools.product(*[v for _, v in self.axes]):
                params = dict(zip(names, point))
                for seed in self.seeds:
                    overrides = dict(self.fixed)
                    overrides.update(params)
                    overrides["random.seed"] = seed
                    yield Run(index, scenario, written, seed, params, overrides)
                    index += 1

    def files(self) -> list[str]:
        """The scenario files, absolute.

        Returns
        -------
        list of str
        """
        return [s for _, s in self.scenarios]


def load_sweep(path: str | os.PathLike) -> Sweep:
    """Reads and checks a sweep file (docs/sweeps.md).

    Parameters
    ----------
    path : str or os.PathLike
        The sweep file (YAML, at most 1 MiB).

    Returns
    -------
    Sweep

    Raises
    ------
    SweepError
        With the place of the mistake.
    """
    path = os.fspath(path)
    try:
        with open(path, "rb") as f:
            raw = f.read(MAX_FILE_BYTES + 1)
    except OSError as e:
        raise SweepError(f"cannot read the sweep file: {e.strerror}", path) from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise SweepError(f"the file is not UTF-8 text (byte {e.start})", path, 1, 1) from None
    r = _Reader(text, path)
    if r.root is None:
        r.fail(None, "the sweep file is empty: it needs 'scenarios'")
    top = r.mapping(r.root, "a sweep")
    r.check_keys(top, ["name", "scenarios", "seeds", "plant", "set", "axes", "falsify"],
                 "the sweep")
    if "scenarios" not in top:
        r.fail(r.root, "a sweep needs 'scenarios: [FILE, ...]' (relative to the sweep file)")
    base = os.path.dirname(os.path.abspath(path))
    scenarios: list[tuple[str, str]] = []
    for node in r.items(top["scenarios"][1], "scenarios", MAX_SCENARIOS):
        written = r.string(node, "scenarios")
        full = os.path.realpath(os.path.join(base, written))
        if not os.path.isfile(full):
            r.fail(node, f"scenario file '{full}' does not exist")
        if any(full == f for _, f in scenarios):
            r.fail(node, f"scenario '{written}' is given twice (as {full})")
        scenarios.append((written, full))
    keys = _Keys(r)
    seeds = [1]
    if "seeds" in top:
        seeds = _read_seeds(r, top["seeds"][1])
    fixed: dict = {}
    if "set" in top:
        for name, (k, v) in r.mapping(top["set"][1], "'set'").items():
            _check_key_path(r, k, name)
            if _overlap(_canonical(name), "random.seed"):
                r.fail(k, "the seed of each run is the sweep's 'seeds:', not a value of 'set'")
            fixed[keys.add(k, name, "set")] = r.value(v)
    axes: list[tuple[str, list]] = []
    if "plant" in top:
        plants = []
        for node in r.items(top["plant"][1], "plant", 2):
            p = r.string(node, "plant")
            if p not in ("kinematic", "mujoco"):
                r.fail(node, f"unknown plant '{p}' (expected kinematic or mujoco)")
            if p in plants:
                r.fail(node, f"plant '{p}' is given twice")
            plants.append(p)
        keys.add(top["plant"][0], "plant", "plant")
        if len(plants) == 1:
            fixed["plant"] = plants[0]
        else:
            axes.append(("plant", plants))
    if "axes" in top:
        entries = r.mapping(top["axes"][1], "'axes'")
        if len(entries) > MAX_AXES:
            r.fail(top["axes"][1], f"at most {MAX_AXES} axes")
        for name, (k, v) in entries.items():
            _check_key_path(r, k, name)
            if _overlap(_canonical(name), "random.seed"):
                r.fail(k, f"'{name}' is set already (by 'seeds')")
            name = keys.add(k, name, "an axis")
            import yaml

            if not isinstance(v, yaml.SequenceNode) or not v.value:
                r.fail(v, f"axis '{name}' is a list of the values to try")
            if len(v.value) > MAX_VALUES:
                r.fail(v, f"axis '{name}' has more than {MAX_VALUES} values")
            values = [r.value(x) for x in v.value]
            seen = set()
            for x, node in zip(values, v.value):
                canon = _same_value_key(x)
                if canon in seen:
                    r.fail(node, f"axis '{name}' gives the value {_yaml_text(x)} twice")
                seen.add(canon)
            axes.append((name, values))
    name = r.string(top["name"][1], "name") if "name" in top else os.path.basename(path)
    falsification = _read_falsify(r, top["falsify"][1], scenarios, seeds, keys) \
        if "falsify" in top else None
    s = Sweep(path=os.path.abspath(path), name=name, scenarios=scenarios, seeds=seeds,
              fixed=fixed, axes=axes, falsification=falsification,
              text_sha=hashlib.sha256(raw).hexdigest())
    if s.count > MAX_RUNS:
        r.fail(r.root, f"the sweep expands into {s.count} runs; at most {MAX_RUNS} are taken")
    return s


def _read_seeds(r: _Reader, node) -> list[int]:
    import yaml

    if isinstance(node, yaml.MappingNode):
        entries = r.mapping(node, "'seeds'")
        r.check_keys(entries, ["from", "count"], "'seeds'")
        if "count" not in entries:
            r.fail(node, "'seeds' is a list, or {from: FIRST, count: N}")
        first = r.integer(entries["from"][1], "from", 0, 2**62) if "from" in entries else 1
        count = r.integer(entries["count"][1], "count", 1, MAX_RUNS)
        return list(range(first, first + count))
    seeds = [r.integer(n, "seeds", 0, 2**62) for n in r.items(node, "seeds", MAX_RUNS)]
    if len(set(seeds)) != len(seeds):
        r.fail(node, "'seeds' gives a seed twice")
    return seeds


def _read_falsify(r: _Reader, node, scenarios, seeds, keys: "_Keys") -> Falsification:
    import yaml

    entries = r.mapping(node, "'falsify'")
    r.check_keys(entries, ["verdict", "parameters", "budget", "method", "seed", "seeds",
                           "scenario"], "'falsify'")
    f = Falsification(seeds=seeds[:1], scenario=scenarios[0][1])
    if "verdict" in entries:
        f.verdict = r.string(entries["verdict"][1], "verdict")
    if "budget" in entries:
        f.budget = r.integer(entries["budget"][1], "budget", 2, MAX_BUDGET)
    if "method" in entries:
        f.method = r.string(entries["method"][1], "method")
        if f.method not in ("de", "random"):
            r.fail(entries["method"][1], f"unknown method '{f.method}' (expected de or random)")
    if "seed" in entries:
        f.seed = r.integer(entries["seed"][1], "seed", 0, 2**62)
    if "seeds" in entries:
        f.seeds = _read_seeds(r, entries["seeds"][1])
        if len(f.seeds) > 1000:
            r.fail(entries["seeds"][1], "at most 1000 seeds per candidate")
    if "scenario" in entries:
        written = r.string(entries["scenario"][1], "scenario")
        match = [full for w, full in scenarios if w == written]
        if not match:
            r.fail(entries["scenario"][1], f"'{written}' is not one of the sweep's scenarios")
        f.scenario = match[0]
    if "parameters" not in entries:
        r.fail(node, "'falsify' needs 'parameters: {KEY.PATH: [LOW, HIGH], ...}'")
    params = r.mapping(entries["parameters"][1], "'parameters'")
    if not params or len(params) > MAX_AXES:
        r.fail(entries["parameters"][1], f"'parameters' names 1 to {MAX_AXES} key paths")
    for name, (k, v) in params.items():
        _check_key_path(r, k, name)
        if _overlap(_canonical(name), "random.seed"):
            r.fail(k, "the seeds of the candidates are falsify's 'seeds:', not a parameter")
        # A parameter may be an axis of the sweep (the sweep tries its values, the search
        # its range), not a value of 'set'.
        for other, what in keys.seen.items():
            if what != "an axis" and _overlap(_canonical(name), other):
                r.fail(k, f"'{name}' is set by the sweep's {what} already")
        name = _canonical(name)
        integer = False
        rng = v
        if isinstance(v, yaml.MappingNode):
            e = r.mapping(v, f"parameter '{name}'")
            r.check_keys(e, ["range", "integer"], f"parameter '{name}'")
            if "range" not in e:
                r.fail(v, f"parameter '{name}' needs 'range: [LOW, HIGH]'")
            rng = e["range"][1]
            if "integer" in e:
                integer = r.value(e["integer"][1])
                if not isinstance(integer, bool):
                    r.fail(e["integer"][1], "'integer' is true or false")
        if not isinstance(rng, yaml.SequenceNode) or len(rng.value) != 2:
            r.fail(rng, f"parameter '{name}' is [LOW, HIGH]")
        lo, hi = (r.number(x, name) for x in rng.value)
        if not lo < hi:
            r.fail(rng, f"parameter '{name}': LOW must be below HIGH")
        f.parameters.append(Parameter(name, lo, hi, integer))
    return f


# --- Results in SQLite ----------------------------------------------------------------

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS runs (
  run_key TEXT PRIMARY KEY,
  kind TEXT NOT NULL,               -- 'sweep' or 'falsify'
  idx INTEGER,                      -- the run's number in the sweep (NULL: falsification)
  scenario TEXT NOT NULL, seed INTEGER NOT NULL, plant TEXT,
  params TEXT NOT NULL,             -- JSON: axis (or parameter) -> value
  overrides TEXT NOT NULL,          -- JSON: everything set
  all_hold INTEGER NOT NULL,
  min_stl_margin REAL, min_barrier REAL, min_person_clearance REAL,
  max_switch_rate REAL, deadlock_ticks INTEGER, rejected_ticks INTEGER,
  infeasible_qps INTEGER, watchdog_trips INTEGER,
  duration REAL, wall_seconds REAL, build TEXT, host TEXT, finished_at TEXT);
CREATE UNIQUE INDEX IF NOT EXISTS runs_idx ON runs(idx) WHERE idx IS NOT NULL;
CREATE TABLE IF NOT EXISTS verdicts (
  run_key TEXT NOT NULL REFERENCES runs(run_key), name TEXT NOT NULL,
  holds INTEGER NOT NULL, margin REAL, unit TEXT, detail TEXT,
  PRIMARY KEY (run_key, name));
CREATE TABLE IF NOT EXISTS errors (
  run_key TEXT PRIMARY KEY, idx INTEGER, message TEXT NOT NULL, finished_at TEXT);
CREATE TABLE IF NOT EXISTS falsify (
  evaluation INTEGER PRIMARY KEY, run_key TEXT NOT NULL, generation INTEGER NOT NULL,
  candidate TEXT NOT NULL, objective REAL);
"""

_RUN_COLUMNS = ("run_key", "kind", "idx", "scenario", "seed", "plant", "params", "overrides",
                "all_hold", "min_stl_margin", "min_barrier", "min_person_clearance",
                "max_switch_rate", "deadlock_ticks", "rejected_ticks", "infeasible_qps",
                "watchdog_trips", "duration", "wall_seconds", "build", "host", "finished_at")


class Results:
    """One sweep's SQLite file: a row per run, a row per verdict of it."""

    def __init__(self, path: str | os.PathLike, create: bool = True):
        self.path = os.fspath(path)
        if not create and not os.path.isfile(self.path):
            raise SweepError("no such results file", self.path)
        try:
            self.db = sqlite3.connect(self.path, timeout=60, isolation_level=None)
            self.db.execute("PRAGMA journal_mode=WAL")
            self.db.execute("PRAGMA synchronous=NORMAL")
            if create:
                self.db.executescript(_SCHEMA)
            else:
                self.db.execute("SELECT 1 FROM runs LIMIT 1")
        except sqlite3.DatabaseError as e:
            raise SweepError(f"not an rtlplan results file ({e})", self.path) from None

    def close(self):
        self.db.close()

    def meta(self, key: str) -> str | None:
        row = self.db.execute("SELECT value FROM meta WHERE key = ?", (key,)).fetchone()
        return row[0] if row else None

    def set_meta(self, key: str, value: str):
        self.db.execute("INSERT OR REPLACE INTO meta VALUES (?, ?)", (key, value))

    def begin(self, s: Sweep, files: dict[str, str]):
        """Ties the file to the sweep; a second start must be the same sweep on the same
        files (else SweepError: results of two sweeps never mix)."""
        identity = _identity(s)
        stored = self.meta("identity")
        if stored is not None and stored != identity:
            raise SweepError("this results file holds another sweep (its runs differ from "
                             f"{s.path}'s): give a new --out", self.path)
        old = self.meta("files")
        if old is not None:
            changed = [f for f, h in json.loads(old).items() if files.get(f, h) != h]
            if changed:
                raise SweepError("the files changed since the sweep started: " +
                                 ", ".join(changed) + "; their runs would not compare: give a "
                                 "new --out", self.path)
        if stored is None:
            self.db.execute("BEGIN IMMEDIATE")
            self.set_meta("schema", str(SCHEMA_VERSION))
            self.set_meta("identity", identity)
            self.set_meta("sweep", s.path)
            self.set_meta("name", s.name)
            self.set_meta("total", str(s.count))
            self.set_meta("axes", json.dumps([k for k, _ in s.axes]))
            self.set_meta("started", _now())
            self.db.execute("COMMIT")
        merged = dict(json.loads(old)) if old else {}
        merged.update(files)
        self.set_meta("files", json.dumps(merged, sort_keys=True))

    def adopt(self, run: "Run") -> bool:
        """A run a falsification made already, now one of the sweep's (the same run: its
        key is its scenario and every value set)."""
        cur = self.db.execute("UPDATE runs SET kind = 'sweep', idx = ?, params = ? "
                              "WHERE run_key = ? AND kind = 'falsify'",
                              (run.index, json.dumps(run.params, sort_keys=True), run.key))
        return cur.rowcount == 1

    def done_keys(self) -> set[str]:
        return {k for (k,) in self.db.execute("SELECT run_key FROM runs")} | \
               {k for (k,) in self.db.execute("SELECT run_key FROM errors")}

    def store(self, row: dict) -> bool:
        """Stores one finished run (its verdicts with it) in one transaction; False when it
        was stored already."""
        self.db.execute("BEGIN IMMEDIATE")
        try:
            if "error" in row:
                cur = self.db.execute("INSERT OR IGNORE INTO errors VALUES (?, ?, ?, ?)",
                                      (row["run_key"], row.get("idx"), row["error"], _now()))
            else:
                cur = self.db.execute(
                    f"INSERT OR IGNORE INTO runs ({', '.join(_RUN_COLUMNS)}) VALUES "
                    f"({', '.join('?' * len(_RUN_COLUMNS))})",
                    tuple(row.get(c) for c in _RUN_COLUMNS))
                if cur.rowcount == 1:
                    self.db.executemany(
                        "INSERT INTO verdicts VALUES (?, ?, ?, ?, ?, ?)",
                        [(row["run_key"], v["name"], int(v["holds"]), v["margin"], v["unit"],
                          v["detail"]) for v in row["verdicts"]])
            self.db.execute("COMMIT")
        except BaseException:
            self.db.execute("ROLLBACK")
            raise
        return cur.rowcount == 1

    def row(self, key: str) -> dict | None:
        cur = self.db.execute("SELECT * FROM runs WHERE run_key = ?", (key,))
        r = cur.fetchone()
        if r is None:
            return None
        out = dict(zip([d[0] for d in cur.description], r))
        out["verdicts"] = [
            dict(name=n, holds=bool(h), margin=m, unit=u, detail=d) for n, h, m, u, d in
            self.db.execute("SELECT name, holds, margin, unit, detail FROM verdicts "
                            "WHERE run_key = ? ORDER BY rowid", (key,))]
        return out


def _identity(s: Sweep) -> str:
    """The sweep's runs, all of them, in order: one digest (a sweep file edited so that any
    run differs is another sweep)."""
    h = hashlib.sha256(str(s.count).encode())
    for r in s.runs():
        h.update(r.key.encode())
    return json.dumps({"count": s.count, "runs": h.hexdigest()})


def _now() -> str:
    return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="milliseconds")


def _base_chain(path: str) -> list[str]:
    """A scenario file and the files it is made of (base: FILE, at most 4 deep)."""
    import yaml

    chain = [path]
    for _ in range(5):
        try:
            with open(chain[-1], "rb") as fh:
                doc = yaml.safe_load(fh.read(MAX_FILE_BYTES))
        except (OSError, yaml.YAMLError):
            break
        if not isinstance(doc, dict) or not isinstance(doc.get("base"), str):
            break
        chain.append(os.path.normpath(os.path.join(os.path.dirname(chain[-1]), doc["base"])))
    return chain


def _file_hashes(paths: Iterable[str]) -> dict[str, str]:
    """The scenario files, the files they are made of, and their spec and scene, by
    content."""
    import rtlplan

    out = {}
    for p in paths:
        sc = rtlplan.Scenario.load(p)
        for f in _base_chain(p) + [sc.spec_path, sc.scene_path]:
            with contextlib.suppress(OSError):
                with open(f, "rb") as fh:
                    out[f] = hashlib.sha256(fh.read()).hexdigest()
    return out


# --- One run, on a worker -------------------------------------------------------------

_BUILD = None


def build_id() -> str:
    """The build a run ran on: the package version and the extension's sha256 (12 digits)."""
    global _BUILD
    if _BUILD is None:
        import rtlplan._rtlplan as ext

        with open(ext.__file__, "rb") as f:
            digest = hashlib.sha256(f.read()).hexdigest()[:12]
        _BUILD = f"rtlplan {getattr(ext, '__version__', '?')} {digest}"
    return _BUILD


def execute(task: dict) -> dict:
    """Runs one task (a sweep's run or a falsification candidate) and returns its row.
    A scenario that cannot be loaded with these values gives a row with 'error'."""
    import rtlplan

    t0 = time.perf_counter()
    try:
        r = rtlplan.run(task["scenario"], overrides=_as_overrides(task["overrides"]))
    except rtlplan.Error as e:
        return {"run_key": task["run_key"], "idx": task.get("idx"), "error": str(e)}
    wall = time.perf_counter() - t0
    verdicts = [dict(name=n, holds=bool(v["holds"]), margin=v["margin"], unit=v["unit"],
                     detail=v["detail"]) for n, v in r.verdicts.items()]
    by = {v["name"]: v for v in verdicts}
    fig = r.figures
    sw = r.switching
    return {
        "run_key": task["run_key"], "kind": task["kind"], "idx": task.get("idx"),
        "scenario": task["scenario"], "seed": task["seed"], "plant": r.plant,
        "params": json.dumps(task["params"], sort_keys=True),
        "overrides": json.dumps(task["overrides"]),  # in the order applied
        "all_hold": int(r.all_hold),
        "min_stl_margin": by.get("STL deadlines", {}).get("margin"),
        "min_barrier": fig["min_barrier"],
        "min_person_clearance": fig["min_person_clearance"],
        "max_switch_rate": float(sw["most_in_a_second"]),
        "deadlock_ticks": fig["deadlock_ticks"], "rejected_ticks": fig["rejected_ticks"],
        "infeasible_qps": fig["qp_infeasible"], "watchdog_trips": fig["watchdog_trips"],
        "duration": r.duration, "wall_seconds": wall, "build": build_id(),
        "host": socket.gethostname(), "finished_at": _now(), "verdicts": verdicts,
    }


def _task(run: Run) -> dict:
    return {"run_key": run.key, "kind": "sweep", "idx": run.index, "scenario": run.scenario,
            "seed": run.seed, "params": run.params, "overrides": run.overrides}


# --- Executors: Dask (embedded or a scheduler's), or in this process ------------------

def _package_path() -> str:
    import rtlplan

    return os.path.dirname(os.path.dirname(os.path.abspath(rtlplan.__file__)))


@contextlib.contextmanager
def _client(scheduler: str | None, workers: int | None):
    """A Dask client: of an existing scheduler (tcp://HOST:PORT), or of an embedded local
    cluster on loopback, one process per core, one thread each."""
    from distributed import Client, LocalCluster

    if scheduler:
        try:
            c = Client(scheduler, timeout="30s")
        except (OSError, ValueError, TypeError) as e:
            raise SweepError(f"no Dask scheduler answers at {scheduler} ({e})") from None
        with c:
            yield c
        return
    # The workers are new processes: they find the package where this one did.
    path = _package_path()
    old = os.environ.get("PYTHONPATH", "")
    if path not in old.split(os.pathsep):
        os.environ["PYTHONPATH"] = path + (os.pathsep + old if old else "")
    n = workers or len(os.sched_getaffinity(0))
    with LocalCluster(n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None, silence_logs=40) as cluster, \
            Client(cluster) as c:
        yield c


class Progress:
    """Runs done, rate, failures so far and the time left, at most once a second."""

    def __init__(self, total: int, done: int, out=sys.stderr, every: float = 1.0,
                 describe: Callable[[], str] | None = None):
        self.total, self.done, self.fresh, self.failing, self.errors = total, done, 0, 0, 0
        self.out, self.every = out, every
        self.describe = describe  # the line printed instead of line()'s
        self.t0 = self.last = time.monotonic()

    def add(self, row: dict):
        self.done += 1
        self.fresh += 1
        if "error" in row:
            self.errors += 1
        elif not row["all_hold"]:
            self.failing += 1
        now = time.monotonic()
        if self.out is not None and (now - self.last >= self.every or self.done == self.total):
            self.last = now
            print(self.describe() if self.describe else self.line(), file=self.out, flush=True)

    def line(self) -> str:
        elapsed = max(time.monotonic() - self.t0, 1e-9)
        rate = self.fresh / elapsed
        left = (self.total - self.done) / rate if rate > 0 else float("inf")
        pct = 100.0 * self.done / self.total if self.total else 100.0
        s = (f"sweep: {self.done}/{self.total} runs ({pct:.0f} %), {rate:.2f} runs/s, "
             f"{self.failing} failing")
        if self.errors:
            s += f", {self.errors} not loadable"
        if self.done < self.total:
            s += f", ~{_duration(left)} left"
        return s


def _duration(s: float) -> str:
    if not math.isfinite(s):
        return "?"
    if s < 90:
        return f"{s:.0f} s"
    if s < 5400:
        return f"{s / 60:.0f} min"
    return f"{s / 3600:.1f} h"


def _map(tasks: list[dict], on_row: Callable[[dict], None], client=None,
         in_flight: int | None = None):
    """Runs the tasks (on the client's cluster, else here) and hands each row over as it
    comes; at most `in_flight` tasks are submitted at a time."""
    if client is None:
        for t in tasks:
            on_row(execute(t))
        return
    from distributed import as_completed
    from distributed.scheduler import KilledWorker

    n = in_flight or max(8, 4 * max(1, len(client.scheduler_info().get("workers", {}))))
    it = iter(tasks)
    by_future = {}

    def submit(t):
        f = client.submit(execute, t, key=f"rtlplan-run-{t['run_key'][:40]}", pure=False,
                          retries=1)
        by_future[f] = t
        return f

    pending = as_completed([submit(t) for t in itertools.islice(it, n)])
    for f in pending:
        t = by_future.pop(f)
        try:
            row = f.result()
        except KilledWorker:
            row = {"run_key": t["run_key"], "idx": t.get("idx"),
                   "error": "the run killed every worker it was given (a crash: rerun it alone "
                            "with rtlplan run --set ...)"}
        f.release()
        on_row(row)
        nxt = next(it, None)
        if nxt is not None:
            pending.add(submit(nxt))


# --- The sweep ------------------------------------------------------------------------

def check_values(s: Sweep):
    """Every scenario loads with the sweep's set: values, and with each axis's every value
    (one axis at a time: the cost is the axes' lengths, not their product); SweepError
    naming the value otherwise."""
    import rtlplan

    for written, scenario in s.scenarios:
        checks: list[tuple[dict, str]] = [({}, "the sweep's set:")]
        for axis, values in s.axes:
            checks += [({axis: v}, f"axis {axis} = {_yaml_text(v)}") for v in values]
        for extra, what in checks:
            overrides = dict(s.fixed)
            overrides.update(extra)
            try:
                rtlplan.Scenario.load(scenario, overrides=_as_overrides(overrides))
            except rtlplan.Error as e:
                raise SweepError(f"scenario {written} with {what}:\n{e}", s.path) from None


def sweep(path: str | os.PathLike, out: str | os.PathLike, scheduler: str | None = None,
          workers: int | None = None, local: bool = False, progress: bool = True,
          limit: int | None = None) -> "Report":
    """Runs the sweep's runs that `out` lacks and returns the report of all of them.

    Parameters
    ----------
    path : str or os.PathLike
        The sweep file.
    out : str or os.PathLike
        The results file (SQLite); made when missing, added to when not.
    scheduler : str, optional
        ``tcp://HOST:PORT`` of a running Dask scheduler (``dask-scheduler``); else an
        embedded local cluster.
    workers : int, optional
        The local cluster's worker processes (default: one per core).
    local : bool, default False
        Run in this process, without Dask.
    progress : bool, default True
        Print the progress on stderr, at most once a second.
    limit : int, optional
        At most this many runs now (the rest another time).

    Returns
    -------
    Report
    """
    s = load_sweep(path)
    import rtlplan

    check_values(s)
    results = Results(out)
    try:
        results.begin(s, _file_hashes(s.files()))
        done = results.done_keys()
        made = {k for (k,) in results.db.execute("SELECT run_key FROM runs WHERE kind = 'falsify'")}
        if made:
            results.db.execute("BEGIN IMMEDIATE")
            for r in s.runs():
                if r.key in made:
                    results.adopt(r)
            results.db.execute("COMMIT")
        tasks = [_task(r) for r in s.runs() if r.key not in done]
        if limit is not None:
            tasks = tasks[:limit]
        meter = Progress(s.count, s.count - len([1 for r in s.runs() if r.key not in done]),
                         out=sys.stderr if progress else None)

        def on_row(row):
            results.store(row)
            meter.add(row)

        if tasks:
            if local:
                _map(tasks, on_row)
            else:
                with _client(scheduler, workers) as c:
                    _map(tasks, on_row, c)
        results.set_meta("finished" if meter.done >= s.count else "interrupted", _now())
        return Report(results.path)
    finally:
        results.close()


# --- Statistics -----------------------------------------------------------------------

def _betacf(a: float, b: float, x: float) -> float:
    # The continued fraction of the incomplete beta function (modified Lentz).
    tiny = 1e-300
    qab, qap, qam = a + b, a + 1.0, a - 1.0
    c, d = 1.0, 1.0 - qab * x / qap
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 10000):
        m2 = 2 * m
        aa = m * (b - m) * x / ((qam + m2) * (a + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        h *= d * c
        aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        delta = d * c
        h *= delta
        if abs(delta - 1.0) < 1e-15:
            break
    return h


def betainc(a: float, b: float, x: float) -> float:
    """The regularized incomplete beta function I_x(a, b)."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    ln = (math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) +
          b * math.log1p(-x))
    if x < (a + 1.0) / (a + b + 2.0):
        return math.exp(ln) * _betacf(a, b, x) / a
    return 1.0 - math.exp(ln) * _betacf(b, a, 1.0 - x) / b


def _beta_quantile(q: float, a: float, b: float) -> float:
    lo, hi = 0.0, 1.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if betainc(a, b, mid) < q:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-15:
            break
    return 0.5 * (lo + hi)


def clopper_pearson(k: int, n: int, confidence: float = 0.95) -> tuple[float, float]:
    """The exact (Clopper–Pearson) two-sided interval of a rate from k failures in n runs.

    Parameters
    ----------
    k : int
        Failures, in [0, n].
    n : int
        Runs, > 0.
    confidence : float, default 0.95
        The interval's coverage.

    Returns
    -------
    (float, float)
        The interval's low and high ends, in [0, 1].
    """
    if n <= 0 or not 0 <= k <= n:
        raise ValueError("need 0 <= k <= n and n > 0")
    alpha = 1.0 - confidence
    lo = 0.0 if k == 0 else _beta_quantile(alpha / 2, k, n - k + 1)
    hi = 1.0 if k == n else _beta_quantile(1 - alpha / 2, k + 1, n - k)
    return lo, hi


def upper_bound(k: int, n: int, confidence: float = 0.95) -> float:
    """The one-sided exact upper bound (0 of n: 1 - (1 - confidence)^(1/n))."""
    if k == n:
        return 1.0
    return _beta_quantile(confidence, k + 1, n - k)


def rate_text(k: int, n: int) -> str:
    """'0 of 10000: below 3.0e-4' or '3 of 40: 7.5e-2, 95 % in [1.6e-2, 2.0e-1]'."""
    if n == 0:
        return "no runs"
    if k == 0:
        return f"0 of {n}: below {upper_bound(0, n):.1e} (95 %, one-sided)"
    lo, hi = clopper_pearson(k, n)
    return f"{k} of {n}: {k / n:.1e}, 95 % in [{lo:.1e}, {hi:.1e}]"


# --- The report -----------------------------------------------------------------------

MARGINS = [("min_stl_margin", "smallest STL deadline margin (s)"),
           ("min_barrier", "smallest B(x)"),
           ("min_person_clearance", "closest person beyond the margin (m)"),
           ("max_switch_rate", "most switches in 1 s")]


class Report:
    """What a results file says: per verdict the failure rate with its interval, overall
    and per parameter value, and the margins' plots.

    ``str(report)`` is :meth:`text`.

    Parameters
    ----------
    path : str or os.PathLike
        The results file a sweep wrote.

    Raises
    ------
    SweepError
        No such file, or not an rtlplan results file.
    """

    def __init__(self, path: str | os.PathLike):
        self.path = os.fspath(path)
        res = Results(self.path, create=False)
        try:
            db = res.db
            self.name = res.meta("name") or ""
            self.total = int(res.meta("total") or 0)
            self.axes = json.loads(res.meta("axes") or "[]")
            self.finished = res.meta("finished")
            self.done = db.execute("SELECT COUNT(*) FROM runs WHERE kind = 'sweep'").fetchone()[0]
            self.errors = [m for (m,) in db.execute("SELECT message FROM errors LIMIT 5")]
            self.error_count = db.execute("SELECT COUNT(*) FROM errors").fetchone()[0]
            self.builds = [b for (b,) in db.execute(
                "SELECT DISTINCT build FROM runs WHERE kind = 'sweep'")]
            rows = db.execute(
                "SELECT r.params, v.name, v.holds FROM verdicts v JOIN runs r USING (run_key) "
                "WHERE r.kind = 'sweep' ORDER BY v.rowid").fetchall()
            self.margins = db.execute(
                "SELECT params, all_hold, " + ", ".join(c for c, _ in MARGINS) +
                " FROM runs WHERE kind = 'sweep' ORDER BY idx").fetchall()
            self.failing = db.execute(
                "SELECT COUNT(*) FROM runs WHERE kind = 'sweep' AND all_hold = 0").fetchone()[0]
            span = db.execute("SELECT MIN(finished_at), MAX(finished_at) FROM runs "
                              "WHERE kind = 'sweep'").fetchone()
            self.span = _seconds_between(*span) if span[0] else 0.0
            self.last_at = span[1]
            wall = db.execute("SELECT SUM(wall_seconds) FROM runs").fetchone()[0]
            self.wall_seconds = wall or 0.0
            self.falsified = db.execute(
                "SELECT COUNT(*), MIN(objective) FROM falsify").fetchone()
        finally:
            res.close()
        self.verdicts: dict[str, list[int]] = {}          # name -> [failures, runs]
        self.by_value: dict[tuple[str, str], dict[str, list[int]]] = {}
        for params, name, holds in rows:
            tally = self.verdicts.setdefault(name, [0, 0])
            tally[0] += 0 if holds else 1
            tally[1] += 1
            for axis, value in json.loads(params).items():
                d = self.by_value.setdefault((axis, _yaml_text(value)), {})
                t = d.setdefault(name, [0, 0])
                t[0] += 0 if holds else 1
                t[1] += 1

    def text(self) -> str:
        """The report as ``rtlplan sweep report`` prints it.

        Returns
        -------
        str
        """
        lines = [f"sweep '{self.name}': {self.done} of {self.total} runs"
                 + ("" if self.done + self.error_count >= self.total
                    else " (not finished: run the sweep again to add the rest)")
                 + (f", {self.error_count} not loadable" if self.error_count else "")
                 + f", {self.wall_seconds:.0f} s of runs",
                 "build: " + (", ".join(self.builds) if self.builds else "-")]
        left = self.total - self.done - self.error_count
        if left > 0:
            # A sweep still running (or interrupted): its pace from the stored runs' times.
            line = f"progress: {self.done} done, {self.failing} failing so far, {left} left"
            if self.done > 1 and self.span > 0:
                rate = (self.done - 1) / self.span
                line += (f"; {rate:.2f} runs/s until {self.last_at}, "
                         f"~{_duration(left / rate)} more at that pace")
            lines.append(line)
        for e in self.errors:
            lines.append("  not loadable: " + e.splitlines()[0])
        if not self.verdicts:
            return "\n".join(lines) + "\n"
        width = max(len(n) for n in self.verdicts)
        lines.append("failure rate per verdict (exact Clopper-Pearson bounds):")
        for name, (k, n) in self.verdicts.items():
            lines.append(f"  {'FAIL' if k else 'ok  '}  {name:<{width}}  {rate_text(k, n)}")
        failing = [n for n, (k, _) in self.verdicts.items() if k]
        if self.axes:
            lines.append("per parameter value" +
                         (" (the verdicts that failed somewhere):" if failing
                          else ": every verdict held at every value"))
            for (axis, value), d in sorted(self.by_value.items(),
                                           key=lambda kv: (self.axes.index(kv[0][0])
                                                           if kv[0][0] in self.axes else 99)):
                if not failing:
                    continue
                parts = [f"{n}: {rate_text(*d[n])}" for n in failing if n in d]
                lines.append(f"  {axis} = {value}: " + "; ".join(parts))
        if self.falsified and self.falsified[0]:
            lines.append(f"falsification: {self.falsified[0]} candidates, smallest objective "
                         f"{self.falsified[1]:.4g}")
        return "\n".join(lines) + "\n"

    def __str__(self) -> str:
        return self.text()

    def __repr__(self) -> str:
        return f"<rtlplan sweep report {self.name!r}: {self.done} of {self.total} runs>"

    def plot(self, folder: str | os.PathLike, fmt: str = "svg") -> list[str]:
        """One figure per axis: each margin against the axis's values (failing runs red).

        Parameters
        ----------
        folder : str or os.PathLike
            Where the figures are written (made when missing).
        fmt : str, default "svg"
            The figures' format, as matplotlib names it ("svg", "png", "pdf").

        Returns
        -------
        list of str
            The figures' paths.
        """
        import matplotlib  # type: ignore[import]  # (no stubs in Debian)

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt  # type: ignore[import]

        folder = os.fspath(folder)
        os.makedirs(folder, exist_ok=True)
        written = []
        present = [(i, col, label) for i, (col, label) in enumerate(MARGINS)
                   if any(row[2 + i] is not None for row in self.margins)]
        for axis in self.axes or [None]:
            if not present:
                break
            fig, axs = plt.subplots(len(present), 1, figsize=(6.4, 2.2 * len(present) + 0.6),
                                    sharex=True, squeeze=False)
            values = []
            for row in self.margins:
                v = json.loads(row[0]).get(axis) if axis else None
                values.append(_yaml_text(v) if axis else "all runs")
            order = sorted(set(values), key=lambda t: _sort_key(t))
            where = {v: i for i, v in enumerate(order)}
            for plot_row, (i, col, label) in enumerate(present):
                ax = axs[plot_row][0]
                for ok in (True, False):
                    xs, ys = [], []
                    for k, row in enumerate(self.margins):
                        if row[2 + i] is None or bool(row[1]) != ok:
                            continue
                        jitter = ((hash((k, col)) % 1000) / 1000.0 - 0.5) * 0.3
                        xs.append(where[values[k]] + jitter)
                        ys.append(row[2 + i])
                    if xs:
                        ax.scatter(xs, ys, s=10, alpha=0.7,
                                   color="tab:blue" if ok else "tab:red",
                                   label="every verdict holds" if ok else "some verdict fails")
                if col != "max_switch_rate":
                    ax.axhline(0.0, color="0.4", linewidth=0.8, linestyle="--")
                ax.set_ylabel(label, fontsize=8)
                ax.grid(True, linewidth=0.3)
            axs[-1][0].set_xticks(range(len(order)))
            axs[-1][0].set_xticklabels(order, rotation=20, fontsize=8)
            axs[-1][0].set_xlabel(axis or "")
            axs[0][0].legend(fontsize=7, loc="best")
            fig.suptitle(f"{self.name}: margins against {axis or 'the runs'}", fontsize=10)
            fig.tight_layout()
            safe = "".join(c if c.isalnum() else "_" for c in (axis or "runs"))
            path = os.path.join(folder, f"margins_{safe}.{fmt}")
            fig.savefig(path)
            plt.close(fig)
            written.append(path)
        return written


def _seconds_between(a: str, b: str) -> float:
    try:
        return (datetime.datetime.fromisoformat(b) - datetime.datetime.fromisoformat(a)) \
            .total_seconds()
    except (TypeError, ValueError):
        return 0.0


def _sort_key(text: str):
    try:
        v = json.loads(text)
    except ValueError:
        return (2, text)
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return (0, float(v), text)
    return (1, text)


def sweep_report(path: str | os.PathLike) -> Report:
    """The report of a results file (``rtlplan sweep report``).

    Parameters
    ----------
    path : str or os.PathLike
        The results file a sweep wrote.

    Returns
    -------
    Report
    """
    return Report(path)


# --- Falsification --------------------------------------------------------------------

def _objective(row: dict, verdict: str) -> tuple[bool, float]:
    """(holds, margin) of the verdict in a run; a verdict without a margin counts 1 when
    it holds and -1 when it fails; a verdict the run does not have holds (margin inf)."""
    for v in row.get("verdicts", []):
        if v["name"] == verdict:
            m = v["margin"]
            if m is None:
                m = 1.0 if v["holds"] else -1.0
            return bool(v["holds"]), float(m)
    return True, math.inf


@dataclass
class Worst:
    """The worst case a falsification found.

    Attributes
    ----------
    holds : bool
        Whether the verdict still holds there.
    margin : float
        Its margin there (negative: it fails), in the verdict's unit.
    values : dict
        Parameter to value.
    seed : int
        The seed of the worst run.
    run_key : str
        The worst run's key in the results file.
    evaluations : int
        Candidates tried.
    scenario_file : str
        The scenario file written (``worst=``); empty when none was.
    """
    holds: bool
    margin: float
    values: dict
    seed: int
    run_key: str
    evaluations: int
    scenario_file: str = ""


def falsify(path: str | os.PathLike, out: str | os.PathLike, worst: str | os.PathLike | None = None,
            verdict: str | None = None, budget: int | None = None, method: str | None = None,
            scheduler: str | None = None, workers: int | None = None, local: bool = False,
            progress: bool = True) -> Worst:
    """Searches the sweep's `falsify:` parameters for the smallest margin of a verdict
    (random search, or differential evolution) and writes the worst case as a scenario
    file that ``rtlplan run`` replays to the same margin.

    Parameters
    ----------
    path : str or os.PathLike
        The sweep file, with a ``falsify:`` section.
    out : str or os.PathLike
        The results file (SQLite): every candidate's runs.
    worst : str or os.PathLike, optional
        Where to write the worst case as a scenario file.
    verdict : str, optional
        The verdict to falsify; the file's when None.
    budget : int, optional
        Candidates to try, in [2, 100000]; the file's when None.
    method : {'de', 'random'}, optional
        The search; the file's when None.
    scheduler : str, optional
        ``tcp://HOST:PORT`` of a running Dask scheduler; else an embedded local cluster.
    workers : int, optional
        The local cluster's worker processes (default: one per core).
    local : bool, default False
        Run in this process, without Dask.
    progress : bool, default True
        Print the progress on stderr.

    Returns
    -------
    Worst
    """
    s = load_sweep(path)
    if s.falsification is None:
        raise SweepError("the sweep has no 'falsify:' section (docs/sweeps.md §5)", s.path)
    f = s.falsification
    verdict = verdict or f.verdict
    budget = budget or f.budget
    method = method or f.method
    if not 2 <= budget <= MAX_BUDGET:
        raise SweepError(f"the budget must lie in [2, {MAX_BUDGET}] candidates")
    import numpy as np
    import rtlplan

    if worst is not None:
        folder = os.path.dirname(os.path.abspath(os.fspath(worst)))
        try:
            os.makedirs(folder, exist_ok=True)
            existed = os.path.exists(os.fspath(worst))
            with open(os.fspath(worst), "a", encoding="utf-8"):
                pass
            if not existed:
                os.remove(os.fspath(worst))
        except OSError as e:
            raise SweepError(f"the worst case cannot be written there: {e.strerror}",
                             os.fspath(worst)) from None
    rng = np.random.default_rng(f.seed)
    d = len(f.parameters)
    results = Results(out)
    try:
        results.begin(s, _file_hashes(s.files()))
        best: list = []
        evaluation = [0]  # the same search again numbers its candidates the same

        def best_text():
            if not best:
                return "nothing yet"
            b = best[0]
            return f"worst {verdict} margin {b[1]:.4g}" + ("" if b[0] else " (FAILS)")

        def describe() -> str:
            return f"falsify: {meter.done}/{meter.total} runs, {best_text()}"

        meter = Progress(budget * len(f.seeds), 0, out=sys.stderr if progress else None,
                         describe=describe)

        def candidate_tasks(u):
            values = {p.key: p.value(x) for p, x in zip(f.parameters, u)}
            tasks = []
            for seed in f.seeds:
                overrides = dict(s.fixed)
                overrides.update(values)
                overrides["random.seed"] = seed
                key = run_key(f.scenario, overrides)
                tasks.append({"run_key": key, "kind": "falsify", "idx": None,
                              "scenario": f.scenario, "seed": seed, "params": values,
                              "overrides": overrides})
            return values, tasks

        # Check the parameters once: the scenario loads at both ends of every range.
        for corner in (np.zeros(d), np.ones(d)):
            values, tasks = candidate_tasks(corner)
            try:
                rtlplan.Scenario.load(f.scenario, overrides=_as_overrides(tasks[0]["overrides"]))
            except rtlplan.Error as e:
                raise SweepError(f"the falsification's parameters at {values}: {e}",
                                 s.path) from None

        def evaluate(population, generation, client):
            """The objective of each candidate: its worst (holds, margin) over the seeds."""
            rows: dict[str, dict] = {}
            todo = []
            all_tasks = []
            for u in population:
                values, tasks = candidate_tasks(u)
                all_tasks.append((values, tasks))
                for t in tasks:
                    stored = results.row(t["run_key"])
                    if stored is not None:
                        rows[t["run_key"]] = stored
                        meter.add(stored)
                    elif t["run_key"] not in {x["run_key"] for x in todo}:
                        todo.append(t)

            def on_row(row):
                if "error" in row:
                    raise SweepError(f"a candidate does not load: {row['error']}", s.path)
                results.store(row)
                rows[row["run_key"]] = row
                meter.add(row)

            _map(todo, on_row, client)
            names = {v["name"] for row in rows.values() for v in row.get("verdicts", [])}
            if rows and verdict not in names:
                raise SweepError(f"no verdict '{verdict}' in these runs" +
                                 _did_you_mean(verdict, sorted(names)) + " (they have: " +
                                 ", ".join(sorted(names)) + ")", s.path)
            scores = []
            for values, tasks in all_tasks:
                worst_seed = None
                for t in tasks:
                    holds, m = _objective(rows[t["run_key"]], verdict)
                    score = (holds, m)
                    if worst_seed is None or score < worst_seed[0]:
                        worst_seed = (score, t)
                (holds, m), t = worst_seed
                evaluation[0] += 1
                results.db.execute(
                    "INSERT OR REPLACE INTO falsify VALUES (?, ?, ?, ?, ?)",
                    (evaluation[0], t["run_key"], generation,
                     json.dumps(values, sort_keys=True), m))
                cand = (holds, m, values, t["seed"], t["run_key"])
                if not best or cand[:2] < best[0][:2]:
                    best[:] = [cand]
                # Any failing candidate ranks below every holding one.
                scores.append(m if holds else min(m, 0.0) - 1e9)
            return scores

        ctx = contextlib.nullcontext(None) if local else _client(scheduler, workers)
        with ctx as client:
            if method == "random" or d == 0:
                done = 0
                while done < budget:
                    n = min(budget - done, 64)
                    evaluate(list(rng.random((n, d))), done // 64, client)
                    done += n
            else:
                _differential_evolution(evaluate, d, budget, rng, client)
        holds, margin, values, seed, key = best[0]
        w = Worst(holds, margin, values, seed, key, evaluation[0])
        if worst is not None:
            row = results.row(key)
            if row is None:
                raise SweepError(f"the worst run {key[:12]} is missing from {results.path}")
            w.scenario_file = write_scenario(worst, f.scenario, row, verdict, margin, holds)
        results.set_meta("falsified", _now())
        return w
    finally:
        results.close()


def _differential_evolution(evaluate, d: int, budget: int, rng, client):
    """DE/rand/1/bin in the unit cube: a population of max(8, 5 d) (within the budget),
    F = 0.7, CR = 0.9, greedy selection; each generation evaluated at once."""
    import numpy as np

    n = int(min(max(8, 5 * d), budget))
    # Latin hypercube start.
    pop = (np.argsort(rng.random((d, n)), axis=1).T + rng.random((n, d))) / n
    scores = evaluate(list(pop), 0, client)
    used, generation = n, 1
    while used < budget:
        m = min(n, budget - used)
        trials = []
        for i in range(m):
            a, b, c = rng.choice([j for j in range(n) if j != i], 3, replace=False)
            mutant = np.clip(pop[a] + 0.7 * (pop[b] - pop[c]), 0.0, 1.0)
            cross = rng.random(d) < 0.9
            cross[rng.integers(d)] = True
            trials.append(np.where(cross, mutant, pop[i]))
        trial_scores = evaluate(trials, generation, client)
        for i in range(m):
            if trial_scores[i] <= scores[i]:
                pop[i], scores[i] = trials[i], trial_scores[i]
        used += m
        generation += 1


def write_scenario(path: str | os.PathLike, scenario: str, row: dict, verdict: str,
                   margin: float, holds: bool) -> str:
    """A scenario file made of `scenario` with the run's values set (base: and set:), so
    that ``rtlplan run PATH`` replays the run."""
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    overrides = json.loads(row["overrides"], object_pairs_hook=dict)
    base = os.path.relpath(scenario, folder)
    lines = [
        f"# The worst case rtlplan falsify found for '{verdict}': margin {margin!r}"
        + ("" if holds else " (the verdict FAILS)") + ".",
        f"# `rtlplan run {os.path.basename(path)}` replays it (run {row['run_key'][:12]}, "
        f"{row.get('build', '')}).",
        f"name: {json.dumps('worst case: ' + os.path.basename(scenario))}",
        f"base: {json.dumps(base)}",
        "set:",
    ]
    for k, v in overrides.items():  # in the order the run applied them
        lines.append(f"  {k}: {_yaml_text(v)}")
    with open(path, "w", encoding="utf-8") as fh:
        fh.write("\n".join(lines) + "\n")
    return path


# --- Slurm ----------------------------------------------------------------------------

def write_slurm(path: str | os.PathLike, folder: str | os.PathLike, out: str | os.PathLike,
                chunk: int | None = None, max_array: int = 1000, python: str | None = None,
                sbatch_options: Iterable[str] = ()) -> str:
    """Writes, into `folder`, a Slurm job array for the sweep (each array task runs a
    chunk of runs into its own SQLite part) and a collect job that merges the parts into
    `out`; `submit.sh` submits both.

    Parameters
    ----------
    path : str or os.PathLike
        The sweep file.
    folder : str or os.PathLike
        Where the job scripts, the parts and the logs go.
    out : str or os.PathLike
        The results file the collect job writes.
    chunk : int, optional
        Runs per array task; by default as few tasks as `max_array` allows.
    max_array : int, default 1000
        The cluster's largest job array, in [1, 1000000].
    python : str, optional
        The interpreter the jobs run; this one when None.
    sbatch_options : iterable of str, default ()
        Extra ``#SBATCH`` lines, e.g. ``"--partition=short"``.

    Returns
    -------
    str
        submit.sh's path.
    """
    s = load_sweep(path)
    folder = os.path.abspath(os.fspath(folder))
    out = os.path.abspath(os.fspath(out))
    if not 1 <= max_array <= 1_000_000:
        raise SweepError("max_array must lie in [1, 1000000]")
    chunk = chunk or max(1, math.ceil(s.count / max_array))
    tasks = math.ceil(s.count / chunk)
    if tasks > max_array:
        raise SweepError(f"{tasks} array tasks of {chunk} runs exceed the array limit "
                         f"{max_array}: a larger chunk")
    os.makedirs(os.path.join(folder, "parts"), exist_ok=True)
    os.makedirs(os.path.join(folder, "logs"), exist_ok=True)
    py = python or sys.executable
    env = f"export PYTHONPATH={shlex.quote(_package_path())}${{PYTHONPATH:+:$PYTHONPATH}}"
    q = shlex.quote
    extra = "".join(f"#SBATCH {o}\n" for o in sbatch_options)
    array = (f"#!/bin/bash\n"
             f"# rtlplan sweep {s.name}: {s.count} runs in {tasks} array tasks of {chunk}.\n"
             f"#SBATCH --job-name=rtlplan-sweep\n#SBATCH --array=0-{tasks - 1}\n"
             f"#SBATCH --cpus-per-task=1\n#SBATCH --ntasks=1\n"
             f"#SBATCH --output={q(os.path.join(folder, 'logs', 'task-%a.out'))}\n{extra}"
             f"set -euo pipefail\n{env}\n"
             f": \"${{SLURM_ARRAY_TASK_ID:?run me as a Slurm array task}}\"\n"
             f"exec {q(py)} -m rtlplan slurm-task {q(s.path)} --chunk {chunk} "
             f"--task \"$SLURM_ARRAY_TASK_ID\" --parts {q(os.path.join(folder, 'parts'))}\n")
    collect_script = (f"#!/bin/bash\n#SBATCH --job-name=rtlplan-collect\n#SBATCH --ntasks=1\n"
                      f"#SBATCH --output={q(os.path.join(folder, 'logs', 'collect.out'))}\n"
                      f"{extra}set -euo pipefail\n{env}\n"
                      f"exec {q(py)} -m rtlplan collect {q(s.path)} "
                      f"--parts {q(os.path.join(folder, 'parts'))} --out {q(out)}\n")
    submit = (f"#!/bin/bash\n# Submits the array, then the collect step after it.\n"
              f"set -euo pipefail\ncd {q(folder)}\n"
              f"jid=$(sbatch --parsable array.sbatch)\n"
              f"sbatch --dependency=afterany:\"${{jid%%;*}}\" collect.sbatch\n")
    for name, text in (("array.sbatch", array), ("collect.sbatch", collect_script),
                       ("submit.sh", submit)):
        p = os.path.join(folder, name)
        with open(p, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.chmod(p, 0o755)
    return os.path.join(folder, "submit.sh")


def run_slurm_task(path: str | os.PathLike, task: int, chunk: int, parts: str | os.PathLike,
                   progress: bool = False) -> str:
    """Runs chunk `task` of the sweep (runs task*chunk .. task*chunk+chunk-1) into its own
    part file, skipping what the part holds already (a requeued task resumes).

    Parameters
    ----------
    path : str or os.PathLike
        The sweep file.
    task : int
        The array task's number, from 0.
    chunk : int
        Runs per task, >= 1.
    parts : str or os.PathLike
        The folder of the part files.
    progress : bool, default False
        Print the progress on stderr.

    Returns
    -------
    str
        The part file's path.
    """
    s = load_sweep(path)
    if chunk < 1 or task < 0 or task * chunk >= s.count:
        raise SweepError(f"array task {task} of chunk {chunk} is outside the sweep's "
                         f"{s.count} runs")
    part = os.path.join(os.fspath(parts), f"part-{task:06d}.sqlite")
    results = Results(part)
    try:
        results.begin(s, _file_hashes(s.files()))
        done = results.done_keys()
        mine = itertools.islice(s.runs(), task * chunk, task * chunk + chunk)
        tasks = [_task(r) for r in mine if r.key not in done]
        meter = Progress(len(tasks), 0, out=sys.stderr if progress else None)

        def on_row(row: dict) -> None:
            results.store(row)
            meter.add(row)

        _map(tasks, on_row)
    finally:
        results.close()
    return part


def collect(path: str | os.PathLike, parts: str | os.PathLike, out: str | os.PathLike) -> Report:
    """Merges the parts of a Slurm sweep into one results file (each run once).

    Parameters
    ----------
    path : str or os.PathLike
        The sweep file.
    parts : str or os.PathLike
        The folder of the part files (``part-*.sqlite``).
    out : str or os.PathLike
        The results file.

    Returns
    -------
    Report
    """
    s = load_sweep(path)
    results = Results(out)
    try:
        results.begin(s, _file_hashes(s.files()))
        folder = os.fspath(parts)
        for name in sorted(os.listdir(folder)):
            if not (name.startswith("part-") and name.endswith(".sqlite")):
                continue
            part = Results(os.path.join(folder, name), create=False)
            try:
                for (key,) in part.db.execute("SELECT run_key FROM runs").fetchall():
                    row = part.row(key)
                    if row is not None:
                        results.store(row)
                for key, idx, msg, _ in part.db.execute("SELECT * FROM errors").fetchall():
                    results.store({"run_key": key, "idx": idx, "error": msg})
            finally:
                part.close()
        n = results.db.execute("SELECT COUNT(*) FROM runs WHERE kind='sweep'").fetchone()[0]
        results.set_meta("finished" if n >= s.count else "interrupted", _now())
    finally:
        results.close()
    return Report(out)


# --- The command line -----------------------------------------------------------------

def main(argv: list[str] | None = None) -> int:
    """``rtlplan sweep`` and ``rtlplan falsify`` (python3 -m rtlplan ...)."""
    p = argparse.ArgumentParser(prog="rtlplan", description="sweeps and falsification")
    sub = p.add_subparsers(dest="command", required=True)
    sw = sub.add_parser("sweep", help="run a sweep file's runs on Dask into SQLite")
    sw.add_argument("sweep", help="the sweep file (YAML), or 'report'")
    sw.add_argument("rest", nargs="*", help=argparse.SUPPRESS)
    sw.add_argument("--out", help="the results file (SQLite)")
    sw.add_argument("--scheduler", help="tcp://HOST:PORT of a running dask-scheduler")
    sw.add_argument("--workers", type=int, help="processes of the local cluster (default: cores)")
    sw.add_argument("--local", action="store_true", help="run in this process, without Dask")
    sw.add_argument("--slurm", metavar="DIR", help="write a Slurm job array into DIR instead")
    sw.add_argument("--chunk", type=int, help="runs per Slurm array task")
    sw.add_argument("--max-array", type=int, default=1000, help="Slurm's array size limit")
    sw.add_argument("--limit", type=int, help="at most this many runs now")
    sw.add_argument("--plots", metavar="DIR", help="(report) write the margins' plots here")
    sw.add_argument("--quiet", action="store_true", help="no progress lines")
    fa = sub.add_parser("falsify", help="search a sweep's parameters for its worst case")
    fa.add_argument("sweep")
    fa.add_argument("--out", required=True, help="the results file (SQLite)")
    fa.add_argument("--worst", help="write the worst case here as a scenario file")
    fa.add_argument("--verdict", help="the verdict to falsify (default: the file's)")
    fa.add_argument("--budget", type=int, help="candidates to try")
    fa.add_argument("--method", choices=["de", "random"])
    fa.add_argument("--scheduler")
    fa.add_argument("--workers", type=int)
    fa.add_argument("--local", action="store_true")
    fa.add_argument("--quiet", action="store_true")
    st = sub.add_parser("slurm-task", help=argparse.SUPPRESS)
    st.add_argument("sweep")
    st.add_argument("--task", type=int, required=True)
    st.add_argument("--chunk", type=int, required=True)
    st.add_argument("--parts", required=True)
    co = sub.add_parser("collect", help="merge a Slurm sweep's parts")
    co.add_argument("sweep")
    co.add_argument("--parts", required=True)
    co.add_argument("--out", required=True)
    a = p.parse_args(argv)
    for name, lo in (("workers", 1), ("limit", 0), ("budget", 2), ("chunk", 1), ("max_array", 1)):
        v = getattr(a, name, None)
        if v is not None and v < lo:
            p.error(f"--{name.replace('_', '-')} must be at least {lo} (got {v})")
    try:
        if a.command == "sweep" and a.sweep == "report":
            if len(a.rest) != 1:
                p.error("usage: rtlplan sweep report RESULTS.sqlite [--plots DIR]")
            r = Report(a.rest[0])
            sys.stdout.write(r.text())
            if a.plots:
                for f in r.plot(a.plots):
                    print(f"plot: {f}")
            failing = any(k for k, _ in r.verdicts.values())
            return 3 if failing or r.error_count else 0
        if a.command == "sweep":
            if a.rest:
                p.error(f"unexpected arguments: {' '.join(a.rest)}")
            if a.slurm:
                if not a.out:
                    p.error("--slurm needs --out (where the collect step writes)")
                submit = write_slurm(a.sweep, a.slurm, a.out, a.chunk, a.max_array)
                print(f"slurm: {submit} submits the array and the collect step")
                return 0
            if not a.out:
                p.error("--out RESULTS.sqlite is required")
            r = sweep(a.sweep, a.out, scheduler=a.scheduler, workers=a.workers, local=a.local,
                      progress=not a.quiet, limit=a.limit)
            sys.stdout.write(r.text())
            print(f"results: {a.out}")
            if r.done + r.error_count < r.total:
                return 4  # runs left for another time (--limit)
            return 3 if any(k for k, _ in r.verdicts.values()) or r.error_count else 0
        if a.command == "falsify":
            w = falsify(a.sweep, a.out, worst=a.worst, verdict=a.verdict, budget=a.budget,
                        method=a.method, scheduler=a.scheduler, workers=a.workers,
                        local=a.local, progress=not a.quiet)
            print(f"falsify: {w.evaluations} candidates; worst margin {w.margin!r}"
                  + ("" if w.holds else " (the verdict FAILS)") + f" at {w.values}, seed {w.seed}")
            if w.scenario_file:
                print(f"worst case: {w.scenario_file} (rtlplan run replays it)")
            return 0 if w.holds else 3
        if a.command == "slurm-task":
            print(run_slurm_task(a.sweep, a.task, a.chunk, a.parts))
            return 0
        if a.command == "collect":
            r = collect(a.sweep, a.parts, a.out)
            sys.stdout.write(r.text())
            return 0
    except SweepError as e:
        print(f"rtlplan {a.command}: {e}", file=sys.stderr)
        return 2
    except OSError as e:  # a scheduler that does not answer, a file that cannot be written
        print(f"rtlplan {a.command}: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"rtlplan {a.command}: interrupted; what finished is stored, run it again to "
              "go on", file=sys.stderr)
        return 130
    return 2


if __name__ == "__main__":
    sys.exit(main())
