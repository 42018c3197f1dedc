"""Sweeps and falsification (docs/sweeps.md): the sweep file and its mistakes, the exact
rates, a sweep on a Dask cluster of two workers on loopback that loses a worker and its
client mid-sweep and is started again, the Slurm array run task by task, and the worst
case of a falsification replayed to the same margin."""
import json
import math
import os
import pathlib
import shutil
import signal
import socket
import sqlite3
import subprocess
import sys
import time

import pytest

import rtlplan
from rtlplan import sweeps

ROOT = pathlib.Path(os.environ.get("RTLPLAN_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
WHITEBOARD = ROOT / "examples/whiteboard.yaml"
PYTHONPATH = os.path.dirname(os.path.dirname(os.path.abspath(rtlplan.__file__)))


def short_scenario(folder, seconds=4):
    """The whiteboard without its timeline, `seconds` long: runs of a fraction of a second."""
    path = folder / "short.yaml"
    path.write_text(f"base: {json.dumps(str(WHITEBOARD))}\n"
                    f"set: {{events: [{{t: 0, choose: left}}], duration: {seconds}}}\n")
    return path


def write_sweep(folder, body):
    short_scenario(folder)
    path = folder / "sweep.yaml"
    path.write_text("scenarios: [short.yaml]\n" + body)
    return path


SWEEP = """\
seeds: {from: 1, count: 3}
set: {random.push: 1}
axes:
  scene:random.push.force: [[5, 10], [10, 20]]
  random.stain: [0, 1]
"""


# --- The sweep file -------------------------------------------------------------------

def test_a_sweep_expands_in_a_fixed_order_into_distinct_runs(tmp_path):
    s = sweeps.load_sweep(write_sweep(tmp_path, SWEEP))
    runs = list(s.runs())
    assert s.count == len(runs) == 12
    assert [r.index for r in runs] == list(range(12))
    assert len({r.key for r in runs}) == 12
    # The last axis fastest, the seed innermost.
    assert runs[0].params == {"scene:random.push.force": [5, 10], "random.stain": 0}
    assert [r.seed for r in runs[:3]] == [1, 2, 3]
    assert runs[3].params == {"scene:random.push.force": [5, 10], "random.stain": 1}
    assert runs[0].overrides == {"random.push": 1, "scene:random.push.force": [5, 10],
                                 "random.stain": 0, "random.seed": 1}
    # The same file again: the same runs, the same keys.
    assert [r.key for r in sweeps.load_sweep(tmp_path / "sweep.yaml").runs()] == \
        [r.key for r in runs]


@pytest.mark.parametrize("body,line,column,expect", [
    ("seeds: 3\naxis: {}\n", 3, 1, "unknown key 'axis' in the sweep; did you mean 'axes'?"),
    ("axes:\n  random.push: 3\n", 3, 16, "is a list of the values to try"),
    ("axes:\n  random.push: [1, 2, 1]\n", 3, 23, "gives the value 1 twice"),
    ("axes:\n  random..push: [1]\n", 3, 3, "is not a key path"),
    ("seeds: {from: 1, count: -2}\n", 2, 25, "'count' must be a whole number"),
    ("seeds: [1, 2, 1]\n", 2, 8, "gives a seed twice"),
    ("set: {random.push: .nan}\n", 2, 20, "not a finite number"),
    ("plant: [kinematic, real]\n", 2, 20, "unknown plant 'real'"),
    ("axes:\n  random.seed: [1, 2]\n", 3, 3, "is set already"),
    ("seeds: {from: 1, count: 10000}\naxes:\n  random.push: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]\n"
     "  random.stain: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19]\n",
     1, 1, "expands into 2000000"),
    ("falsify: {parameters: {random.push: [3, 1]}}\n", 2, 37, "LOW must be below HIGH"),
    ("falsify: {parameters: {}}\n", 2, 23, "names 1 to 16 key paths"),
    ("falsify: {method: cmaes, parameters: {random.push: [0, 3]}}\n", 2, 19,
     "unknown method 'cmaes'"),
    ("plant: [kinematic, kinematic]\n", 2, 20, "plant 'kinematic' is given twice"),
    ("set: {random.seed: 7}\n", 2, 7, "the seed of each run is the sweep's 'seeds:'"),
    ("set: {plant: mujoco}\nplant: kinematic\n", 3, 1, "set the same value"),
    ("set: {random.push: 2}\naxes:\n  random: [{push: 1}]\n", 4, 3, "set already (by 'seeds')"),
    ("set: {random.push: 2}\naxes:\n  random.push.x: [1]\n", 4, 3, "set the same value"),
    ("axes:\n  scenario:random.push: [1]\n  random.push: [2]\n", 4, 3, "set the same value"),
    ("axes:\n  random.push: [0, 0.0]\n", 3, 20, "gives the value 0.0 twice"),
    ("set: {random.push: !!binary aGVsbG8=}\n", 2, 20, "a YAML tag"),
    ("falsify: {parameters: {random.push: {range: [0, 3], integer: yes}}}\n", 2, 62,
     "'integer' is true or false"),
    ("set: {random.push: 1}\nfalsify: {parameters: {random.push: [0, 3]}}\n", 3, 24,
     "set by the sweep's set already"),
    ("name: [a\n", 3, 1, "YAML syntax"),
    ("name: a\n---\nname: b\n", 4, 1, "a second YAML document"),
])
def test_a_mistake_in_a_sweep_file_is_placed(tmp_path, body, line, column, expect):
    path = write_sweep(tmp_path, body)
    with pytest.raises(sweeps.SweepError) as e:
        sweeps.load_sweep(path)
    assert expect in e.value.message, str(e.value)
    assert (e.value.source, e.value.line, e.value.column) == (str(path), line, column), str(e.value)


def test_a_scenario_given_twice_is_refused(tmp_path):
    short_scenario(tmp_path)
    path = tmp_path / "twice.yaml"
    path.write_text("scenarios: [short.yaml, ./short.yaml]\n")
    with pytest.raises(sweeps.SweepError, match="is given twice"):
        sweeps.load_sweep(path)


def test_digits_other_than_ascii_are_text_not_numbers(tmp_path):
    path = write_sweep(tmp_path, "set: {random.push: \u0661\u0662}\n")
    assert sweeps.load_sweep(path).fixed == {"random.push": "\u0661\u0662"}


def test_hostile_sweep_files_are_refused_quickly(tmp_path):
    short_scenario(tmp_path)
    bomb = "  a: &a [x, x, x, x, x, x, x, x, x, x]\n"
    for i in range(1, 9):
        bomb += f"  {chr(97 + i)}: &{chr(97 + i)} [" + ", ".join([f"*{chr(96 + i)}"] * 10) + "]\n"
    cases = {
        "missing.yaml": None,
        "nul.yaml": b"scenarios: [short.yaml]\nname: a\x00b\n",
        "latin1.yaml": b"name: caf\xe9\n",
        "deep.yaml": ("scenarios: [short.yaml]\nset: {x: " + "[" * 2000 + "]" * 2000 + "}\n"),
        "big.yaml": "scenarios: [short.yaml]\n# " + "x" * (2 << 20) + "\n",
        "bomb.yaml": "scenarios: [short.yaml]\nset:\n" + bomb,
        "noscenario.yaml": "name: a\n",
        "badscenario.yaml": "scenarios: [nowhere.yaml]\n",
    }
    for name, text in cases.items():
        path = tmp_path / name
        if text is not None:
            path.write_bytes(text if isinstance(text, bytes) else text.encode())
        with pytest.raises(sweeps.SweepError) as e:
            sweeps.load_sweep(path)
        assert str(path) in str(e.value), (name, str(e.value))


# --- Exact rates ----------------------------------------------------------------------

def binomial_tail(k, n, p, upper):
    """P(X >= k) (upper) or P(X <= k) of a binomial, summed exactly (the independent answer)."""
    terms = range(k, n + 1) if upper else range(0, k + 1)
    def term(i):
        return math.exp(math.lgamma(n + 1) - math.lgamma(i + 1) - math.lgamma(n - i + 1) +
                        i * math.log(p) + (n - i) * math.log1p(-p))
    return math.fsum(term(i) for i in terms)


@pytest.mark.parametrize("k,n", [(0, 10), (1, 10), (5, 10), (10, 10), (3, 40), (17, 200),
                                 (0, 10000), (2, 10000)])
def test_clopper_pearson_bounds_are_the_exact_binomial_tails(k, n):
    lo, hi = sweeps.clopper_pearson(k, n)
    if k > 0:
        assert binomial_tail(k, n, lo, upper=True) == pytest.approx(0.025, rel=1e-6)
    else:
        assert lo == 0.0
    if k < n:
        assert binomial_tail(k, n, hi, upper=False) == pytest.approx(0.025, rel=1e-6)
    else:
        assert hi == 1.0
    assert lo <= k / n <= hi


def test_zero_failures_give_the_one_sided_bound():
    assert sweeps.upper_bound(0, 10000) == pytest.approx(1 - 0.05 ** (1 / 10000), rel=1e-9)
    assert sweeps.rate_text(0, 10000) == "0 of 10000: below 3.0e-04 (95 %, one-sided)"
    assert sweeps.clopper_pearson(5, 10) == pytest.approx((0.187086, 0.812914), abs=1e-6)


# --- Running it -----------------------------------------------------------------------

def stored(db):
    with sqlite3.connect(db) as c:
        return c.execute("SELECT idx FROM runs WHERE kind = 'sweep' ORDER BY idx").fetchall()


def test_a_sweep_in_process_resumes_and_stores_each_run_once(tmp_path):
    path = write_sweep(tmp_path, SWEEP)
    db = tmp_path / "results.sqlite"
    report = sweeps.sweep(path, db, local=True, progress=False, limit=5)
    assert report.done == 5 and report.total == 12
    report = sweeps.sweep(path, db, local=True, progress=False)
    assert [i for (i,) in stored(db)] == list(range(12))
    assert report.done == 12
    with sqlite3.connect(db) as c:
        n_verdicts = c.execute("SELECT COUNT(DISTINCT name) FROM verdicts").fetchone()[0]
        row = c.execute("SELECT params, seed, all_hold, min_barrier, build, wall_seconds "
                        "FROM runs WHERE idx = 4").fetchone()
        assert c.execute("SELECT COUNT(*) FROM verdicts").fetchone()[0] == 12 * n_verdicts
    assert json.loads(row[0]) == {"scene:random.push.force": [5, 10], "random.stain": 1}
    assert row[1] == 2 and row[3] is not None and row[4].startswith("rtlplan ")
    # The stored verdicts are those of the same run done again.
    again = rtlplan.run(str(tmp_path / "short.yaml"),
                        overrides={"random.push": 1, "scene:random.push.force": [5, 10],
                                   "random.stain": 1, "random.seed": 2})
    with sqlite3.connect(db) as c:
        key = c.execute("SELECT run_key FROM runs WHERE idx = 4").fetchone()[0]
        margins = dict(c.execute("SELECT name, margin FROM verdicts WHERE run_key = ?", (key,)))
    assert margins == {n: v["margin"] for n, v in again.verdicts.items()}
    # Another sweep into the same file is refused.
    other = tmp_path / "other.yaml"
    other.write_text("scenarios: [short.yaml]\nseeds: [9]\n")
    with pytest.raises(sweeps.SweepError, match="holds another sweep"):
        sweeps.sweep(other, db, local=True, progress=False)
    text = sweeps.sweep_report(db).text()
    assert "12 of 12 runs" in text and "0 of 12: below 2.2e-01" in text


def test_an_edited_sweep_is_refused_and_a_falsifications_runs_are_the_sweeps(tmp_path):
    body = ("axes: {random.push: [0, 1]}\nfalsify:\n  parameters:\n"
            "    random.push: {range: [0, 1], integer: true}\n  budget: 4\n  method: random\n")
    path = write_sweep(tmp_path, body)
    db = tmp_path / "both.sqlite"
    sweeps.falsify(path, db, local=True, progress=False)
    report = sweeps.sweep(path, db, local=True, progress=False)  # runs only what is missing
    assert report.done == 2 and [i for (i,) in stored(db)] == [0, 1]
    with sqlite3.connect(db) as c:
        assert c.execute("SELECT COUNT(*) FROM runs").fetchone()[0] == 2
    path.write_text(path.read_text().replace("[0, 1]}", "[0, 2]}"))
    with pytest.raises(sweeps.SweepError, match="holds another sweep"):
        sweeps.sweep(path, db, local=True, progress=False)
    # A file the scenario is made of, edited, is refused too.
    path.write_text(path.read_text().replace("[0, 2]}", "[0, 1]}"))
    (tmp_path / "short.yaml").write_text((tmp_path / "short.yaml").read_text() + "# edited\n")
    with pytest.raises(sweeps.SweepError, match="the files changed"):
        sweeps.sweep(path, db, local=True, progress=False)


def test_an_unknown_verdict_is_named_with_the_known_ones(tmp_path):
    path = write_sweep(tmp_path, FALSIFY % "random")
    with pytest.raises(sweeps.SweepError, match="did you mean 'STL deadlines'"):
        sweeps.falsify(path, tmp_path / "v.sqlite", verdict="STL deadline", budget=2,
                       local=True, progress=False)


def test_a_string_value_replays_as_the_string_it_was(tmp_path):
    short = short_scenario(tmp_path)
    path = tmp_path / "names.yaml"
    path.write_text(f"scenarios: [{short.name}]\nset: {{name: '[not, a, list]'}}\n"
                    "falsify:\n  verdict: safety barriers\n  parameters:\n"
                    "    scene:random.push.force.1: [10, 20]\n  budget: 2\n  method: random\n")
    w = sweeps.falsify(path, tmp_path / "n.sqlite", worst=tmp_path / "w.yaml", local=True,
                       progress=False)
    replay = rtlplan.run(str(tmp_path / "w.yaml"))
    assert replay.verdicts["safety barriers"]["margin"] == w.margin


@pytest.mark.parametrize("args,expect", [
    (["--workers", "0"], "--workers must be at least 1"),
    (["--limit", "-1"], "--limit must be at least 0"),
    (["--chunk", "-1"], "--chunk must be at least 1"),
    (["--scheduler", "nonsense"], "no Dask scheduler answers at nonsense"),
])
def test_bad_options_are_refused_with_status_2(tmp_path, args, expect, capsys):
    path = write_sweep(tmp_path, "seeds: [1]\n")
    code = None
    try:
        code = sweeps.main(["sweep", str(path), "--out", str(tmp_path / "o.sqlite"), *args])
    except SystemExit as e:  # argparse's own refusals
        code = e.code
    assert code == 2
    assert expect in capsys.readouterr().err


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for(predicate, what, tries=600, step=0.1):
    """Waits for a state, checking `tries` times (a bound, not a timing assertion)."""
    for _ in range(tries):
        if predicate():
            return
        time.sleep(step)
    raise AssertionError(f"never happened: {what}")


def count_rows(db):
    try:
        with sqlite3.connect(db, timeout=5) as c:
            return c.execute("SELECT COUNT(*) FROM runs").fetchone()[0]
    except sqlite3.OperationalError:
        return 0


def test_a_sweep_on_a_cluster_survives_a_killed_worker_and_a_restart(tmp_path):
    """Two Debian dask-worker processes on loopback; one is killed mid-sweep, and so is
    the client; the sweep started again runs only what is missing: every run once."""
    env = dict(os.environ, PYTHONPATH=PYTHONPATH + os.pathsep + os.environ.get("PYTHONPATH", ""),
               DASK_DISTRIBUTED__WORKER__DAEMON="False")
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    procs = []

    def start(program, *argv):
        # Debian's programs (python3-distributed), else the same modules under this python.
        found = shutil.which(program)
        cmd = [found] if found else [sys.executable, "-m",
                                     "distributed.cli." + program.replace("-", "_")]
        p = subprocess.Popen(cmd + list(argv), env=env, stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL, start_new_session=True)
        procs.append(p)
        return p

    def worker(name):
        return start("dask-worker", address, "--nthreads", "1", "--nworkers", "1",
                     "--no-nanny", "--host", "127.0.0.1", "--name", name, "--no-dashboard",
                     "--death-timeout", "60")

    path = write_sweep(tmp_path, SWEEP.replace("count: 3", "count: 4"))  # 16 runs
    db = tmp_path / "cluster.sqlite"
    try:
        start("dask-scheduler", "--host", "127.0.0.1", "--port", str(port),
              "--no-dashboard", "--no-show")
        w1, _ = worker("w1"), worker("w2")
        from distributed import Client

        def two_workers():
            try:
                with Client(address, timeout="2s") as c:
                    return len(c.scheduler_info()["workers"]) == 2
            except OSError:
                return False

        wait_for(two_workers, "two workers joined the scheduler")
        client = subprocess.Popen(
            [sys.executable, "-m", "rtlplan", "sweep", str(path), "--out", str(db),
             "--scheduler", address, "--quiet"], env=env, stdout=subprocess.PIPE,
            stderr=subprocess.PIPE, text=True, start_new_session=True)
        procs.append(client)
        wait_for(lambda: count_rows(db) >= 3, "three runs stored")
        os.killpg(w1.pid, signal.SIGKILL)         # a worker dies mid-sweep
        wait_for(lambda: count_rows(db) >= 6, "the sweep going on without it")
        client.send_signal(signal.SIGINT)         # then the client is interrupted
        client.communicate(timeout=120)
        before = count_rows(db)
        assert before < 16, "the sweep ended before it could be interrupted"
        report = sweeps.sweep_report(db).text()
        assert f"{before} of 16 runs (not finished" in report
        assert f"progress: {before} done, " in report and f"{16 - before} left" in report
        done = subprocess.run(
            [sys.executable, "-m", "rtlplan", "sweep", str(path), "--out", str(db),
             "--scheduler", address, "--quiet"], env=env, capture_output=True, text=True,
            timeout=600)
        assert done.returncode in (0, 3), done.stdout + done.stderr  # 3: some verdict failed
        assert "16 of 16 runs" in done.stdout
    finally:
        for p in procs:
            if p.poll() is None:
                try:
                    os.killpg(p.pid, signal.SIGKILL)  # each started in a session of its own
                except ProcessLookupError:
                    pass
            p.wait(timeout=60)
    assert [i for (i,) in stored(db)] == list(range(16))
    with sqlite3.connect(db) as c:
        assert c.execute("SELECT COUNT(*) FROM errors").fetchone()[0] == 0


def test_the_embedded_cluster_runs_a_sweep(tmp_path):
    path = write_sweep(tmp_path, "seeds: [1, 2, 3]\n")
    db = tmp_path / "local.sqlite"
    report = sweeps.sweep(path, db, workers=2, progress=False)
    assert report.done == 3 and [i for (i,) in stored(db)] == [0, 1, 2]


def test_the_slurm_array_run_task_by_task_stores_every_run_once(tmp_path):
    path = write_sweep(tmp_path, SWEEP)           # 12 runs
    out = tmp_path / "slurm.sqlite"
    submit = sweeps.write_slurm(path, tmp_path / "job", out, chunk=5, python=sys.executable)
    array = (tmp_path / "job" / "array.sbatch").read_text()
    assert "#SBATCH --array=0-2\n" in array and "#SBATCH --cpus-per-task=1" in array
    assert "sbatch --dependency=afterany" in pathlib.Path(submit).read_text()
    env = dict(os.environ)
    for task in (0, 1, 2, 1):                      # task 1 requeued: runs nothing again
        done = subprocess.run(["bash", str(tmp_path / "job" / "array.sbatch")],
                              env=dict(env, SLURM_ARRAY_TASK_ID=str(task)),
                              capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stderr
    # Outside Slurm the body refuses to run.
    assert subprocess.run(["bash", str(tmp_path / "job" / "array.sbatch")], env=env,
                          capture_output=True, timeout=60).returncode != 0
    done = subprocess.run(["bash", str(tmp_path / "job" / "collect.sbatch")], env=env,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert [i for (i,) in stored(out)] == list(range(12))
    # The same sweep as in one process: the same verdicts, run by run.
    local = tmp_path / "local.sqlite"
    sweeps.sweep(path, local, local=True, progress=False)
    q = "SELECT r.idx, v.name, v.holds, v.margin FROM verdicts v JOIN runs r USING (run_key) " \
        "ORDER BY r.idx, v.name"
    with sqlite3.connect(out) as a, sqlite3.connect(local) as b:
        assert a.execute(q).fetchall() == b.execute(q).fetchall()


# --- Falsification --------------------------------------------------------------------

FALSIFY = """\
set: {random.push: 2}
falsify:
  verdict: safety barriers
  parameters:
    scene:random.push.force.1: [10, 60]
    scene:random.push.up.1: [0, 20]
  budget: 10
  method: %s
  seeds: [1, 2]
"""


@pytest.mark.parametrize("method", ["random", "de"])
def test_the_worst_case_replays_to_the_same_margin(tmp_path, method):
    path = write_sweep(tmp_path, FALSIFY % method)
    db = tmp_path / "f.sqlite"
    worst = tmp_path / "cases" / "worst.yaml"
    w = sweeps.falsify(path, db, worst=worst, local=True, progress=False)
    assert w.evaluations == 10
    with sqlite3.connect(db) as c:
        objectives = [o for (o,) in c.execute("SELECT objective FROM falsify")]
        assert c.execute("SELECT COUNT(*) FROM runs WHERE kind = 'falsify'").fetchone()[0] == 20
    assert len(objectives) == 10 and min(objectives) == w.margin
    replay = rtlplan.run(str(worst))
    assert replay.verdicts["safety barriers"]["margin"] == w.margin
    assert replay.verdicts["safety barriers"]["holds"] == w.holds
    # Again into the same file: nothing runs again, the same answer.
    again = sweeps.falsify(path, db, local=True, progress=False)
    assert (again.margin, again.values) == (w.margin, w.values)
    cli = os.environ.get("RTLPLAN_CLI")
    if cli:
        done = subprocess.run([cli, "run", str(worst), "--report", str(tmp_path / "r")],
                              capture_output=True, text=True, timeout=300)
        assert done.returncode == (0 if replay.all_hold else 3), done.stderr
        assert "safety barriers" in done.stdout


def test_the_command_line_runs_and_reports_a_sweep(tmp_path):
    cli = os.environ.get("RTLPLAN_CLI")
    if not cli:
        pytest.skip("RTLPLAN_CLI is not set (the suite sets it)")
    path = write_sweep(tmp_path, "seeds: [1, 2]\naxes: {random.push: [0, 1]}\n")
    db = tmp_path / "cli.sqlite"
    done = subprocess.run([cli, "sweep", str(path), "--out", str(db), "--local", "--quiet"],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode in (0, 3), done.stderr
    assert "4 of 4 runs" in done.stdout
    done = subprocess.run([cli, "sweep", "report", str(db), "--plots", str(tmp_path / "p")],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode in (0, 3), done.stderr
    assert "random.push = 0" in done.stdout or "every verdict held" in done.stdout
    assert (tmp_path / "p" / "margins_random_push.svg").stat().st_size > 1000
    bad = tmp_path / "bad.yaml"
    bad.write_text("scenarios: [short.yaml]\nseeds: [1]\naxes: {random.pushy: [1]}\n")
    done = subprocess.run([cli, "sweep", str(bad), "--out", str(tmp_path / "b.sqlite"),
                           "--local"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 2
    assert "unknown key 'pushy'" in done.stderr and "--set random.pushy=1" in done.stderr


def test_overrides_from_python_are_checked_like_the_files():
    r = rtlplan.run(str(WHITEBOARD), overrides={"random.push": 2, "random.seed": 3,
                                                "scene:random.push.force": [20, 25]},
                    duration=5)
    assert r.verdicts["STL deadlines"]["unit"] == "s"
    with pytest.raises(rtlplan.Error) as e:
        rtlplan.run(str(WHITEBOARD), overrides={"random.push": "many"})
    assert "--set random.push=many" in str(e.value)
    with pytest.raises(rtlplan.Error, match="finite number"):
        rtlplan.run(str(WHITEBOARD), overrides={"random.push": float("nan")})
