"""Timings of the Python package, medians over repeats (pytest-benchmark is not in
Debian). What a caller pays from a Python loop, the loop included:

  planner.tick      one 200 Hz decision on the whiteboard spec, observations changing
                    every tick (each tick replans) or every 200 ticks
  session.tick      one 1 ms closed-loop step of the kitchen scenario (kinematic plant)
  own loop period   state() + observe() + tick(5): one planner period of a node that
                    computes its own observations (examples/python/own_loop.py)
  Scenario.run      a 60 s kitchen episode: load, set up and run, against the wall time
                    of `rtlplan run` for the same file (both interleaved)

    PYTHONPATH=build/release/python taskset -c 1 python3 benchmarks/python/bench_python.py \
        --cli build/release/apps/cli/rtlplan

Pin it to one CPU (taskset): on this project's virtual machines the two CPUs have run some
30 % apart, and a process keeps the speed of the CPU it started on.
"""
import argparse
import os
import pathlib
import re
import statistics
import subprocess
import tempfile
import time

import rtlplan

ROOT = pathlib.Path(__file__).resolve().parents[2]


def per_call(fn, calls, repeats):
    samples = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(calls):
            fn()
        samples.append((time.perf_counter() - t0) / calls)
    return statistics.median(samples)


def planner_ticks(period, calls=200000, repeats=7):
    spec = rtlplan.Spec.load(str(ROOT / "examples/whiteboard/whiteboard.yaml"))
    names = spec.observations
    # The planner benchmark's pattern of observations (benchmarks/planner_benchmark.cc).
    pattern = [0b0101, 0b0110, 0b1101, 0b0101, 0b0100, 0b0110]
    letters = [{n: bool((v >> i) & 1) for i, n in enumerate(names)} for v in pattern]
    sequence = [letters[(k // period) % 6] for k in range(6 * period)]
    planner = spec.planner()
    state = {"k": 0}

    def tick():
        k = state["k"]
        planner.tick(sequence[k % len(sequence)])
        state["k"] = k + 1

    return per_call(tick, calls, repeats)


def session_ticks(calls=20000, repeats=5):
    scenario = rtlplan.Scenario.load(str(ROOT / "examples/kitchen.yaml"))
    samples = []
    for _ in range(repeats):
        session = scenario.session(duration=calls * 1e-3)
        t0 = time.perf_counter()
        for _ in range(calls):
            session.tick()
        samples.append((time.perf_counter() - t0) / calls)
    return statistics.median(samples)


def own_loop_periods(periods=4000, repeats=5):
    scenario = rtlplan.Scenario.load(str(ROOT / "examples/python/kitchen_own_loop.yaml"))
    samples = []
    for _ in range(repeats):
        session = scenario.session(duration=periods * 5e-3)
        t0 = time.perf_counter()
        for k in range(periods):
            state = session.state()
            session.observe("hot", bool(state["t"] > 3.0))
            session.tick(5)
        samples.append((time.perf_counter() - t0) / periods)
    return statistics.median(samples)


def episodes(cli, repeats=5):
    """Whole calls (Python: load, set up, run; the CLI: its process, report included), and
    the loop alone as each reports it (RunResult.wall_seconds; the CLI's summary line)."""
    path = str(ROOT / "examples/kitchen.yaml")
    py, py_loop, sh, sh_loop = [], [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(repeats):
            t0 = time.perf_counter()
            r = rtlplan.run(path)
            py.append(time.perf_counter() - t0)
            py_loop.append(r.wall_seconds)
            if cli:
                t0 = time.perf_counter()
                done = subprocess.run([cli, "run", path, "--report", os.path.join(tmp, "r")],
                                      check=False, capture_output=True, text=True)
                sh.append(time.perf_counter() - t0)
                m = re.search(r" in ([0-9.]+) s \(", done.stdout)
                if m:
                    sh_loop.append(float(m.group(1)))
    med = lambda v: statistics.median(v) if v else None  # noqa: E731
    return med(py), med(py_loop), med(sh), med(sh_loop)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cli", help="the rtlplan command, for the episode comparison")
    ap.add_argument("--quick", action="store_true", help="fewer calls (a smoke run)")
    a = ap.parse_args()
    scale = 20 if a.quick else 1
    empty = per_call(lambda: None, 200000 // scale, 7)
    print(f"empty Python call:            {empty * 1e6:7.3f} us")
    for period in (1, 200):
        t = planner_ticks(period, calls=200000 // scale)
        print(f"planner.tick (period {period:3d}):   {t * 1e6:7.3f} us median")
    t = session_ticks(calls=20000 // scale)
    print(f"session.tick():               {t * 1e6:7.3f} us median per 1 ms step")
    t = own_loop_periods(periods=4000 // scale)
    print(f"own loop period (5 ms):       {t * 1e6:7.3f} us median")
    py, py_loop, sh, sh_loop = episodes(a.cli, repeats=1 if a.quick else 5)
    print(f"60 s kitchen episode:         rtlplan.run {py:.3f} s (its loop {py_loop:.3f} s)")
    if sh is not None:
        print(f"                              rtlplan run {sh:.3f} s (its loop {sh_loop:.2f} s), "
              f"whole call {(py / sh - 1) * 100:+.1f} %")


if __name__ == "__main__":
    main()
