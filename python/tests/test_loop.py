"""Closed loop from Python: scenarios, sessions ticked by the caller, the log as a
numpy structured array, learning motions, and the bring-your-own-loop example."""
import csv
import importlib.util
import os
import pathlib
import subprocess
import threading

import numpy as np
import pytest

import rtlplan

ROOT = pathlib.Path(os.environ.get("RTLPLAN_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
KITCHEN = str(ROOT / "examples/kitchen.yaml")


def read_cli_log(path, behaviours):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return rows


def test_session_ticked_from_python_gives_the_cli_log(tmp_path):
    """The same scenario and seed, run by `rtlplan run` and ticked 1 ms at a time from
    Python, give the same log row for row (the CSV holds 6 significant digits)."""
    cli = os.environ.get("RTLPLAN_CLI")
    if not cli:
        pytest.skip("RTLPLAN_CLI is not set (the suite sets it)")
    seed, seconds = 7, 12.0
    log_csv = tmp_path / "log.csv"
    done = subprocess.run([cli, "run", KITCHEN, "--seed", str(seed), "--duration", str(seconds),
                           "--log", str(log_csv), "--report", str(tmp_path / "report")],
                          capture_output=True, text=True, timeout=300, check=False)
    assert done.returncode in (0, 3), done.stderr
    session = rtlplan.Scenario.load(KITCHEN).session(seed=seed, duration=seconds)
    while not session.finished:
        session.tick()
    result = session.finish()
    assert (done.returncode == 0) == result.all_hold
    log = result.log
    rows = read_cli_log(log_csv, result.behaviours)
    assert len(rows) == len(log) > 1000
    def col(name):
        return np.array([float(r[name]) for r in rows])
    close = dict(rtol=2e-5, atol=2e-6)
    np.testing.assert_allclose(col("t"), log["t"], **close)
    for j in range(7):
        np.testing.assert_allclose(col(f"q{j + 1}"), log["q"][:, j], **close)
    for a, name in enumerate("xyz"):
        np.testing.assert_allclose(col(name), log["x"][:, a], **close)
        np.testing.assert_allclose(col(f"{name}d_ref"), log["x_ref_dot"][:, a], **close)
        np.testing.assert_allclose(col(f"{name}_star"), log["target"][:, a], **close)
    barrier = np.where(np.isfinite(log["barrier"]), log["barrier"], 1e9)
    np.testing.assert_allclose(col("barrier"), barrier, **close)
    for name in ["stl_barrier", "lyapunov", "eta", "contact_force"]:
        np.testing.assert_allclose(col(name), log[name], **close)
    for name in ["state", "state_set", "sigma_u", "plan_status", "qp_status", "blending"]:
        np.testing.assert_array_equal(col(name).astype(np.int64), log[name].astype(np.int64))
    names = [result.behaviours[b] if b >= 0 else "hold" for b in log["behaviour"]]
    assert [r["behaviour"] for r in rows] == names
    # And the whole-run call agrees with both.
    again = rtlplan.Scenario.load(KITCHEN).run(seed=seed, duration=seconds)
    np.testing.assert_array_equal(again.log["x"], log["x"])
    assert again.verdicts == result.verdicts


def test_session_overrides_and_events():
    session = rtlplan.Scenario.load(KITCHEN).session(duration=20.0)
    assert session.observation_names == ["ring", "spill", "at_spill", "hot"]
    assert session.tick(1000) == 1000
    s = session.state()
    assert s["t"] == pytest.approx(1.0)
    assert s["behaviour"] == "scoop" and s["q"].shape == (7,) and s["status"] == "ok"
    # The operator says the pan is hot: the planner stirs within a planner period.
    session.observe("hot", True)
    session.tick(10)
    s = session.state()
    assert s["behaviour"] == "stir" and s["observations"]["hot"] and s["overridden"] == ["hot"]
    session.observe("hot", None)  # the world's again (not hot until 5 s)
    session.tick(10)
    assert session.state()["behaviour"] == "scoop"
    # A spill seen by the caller's camera: reached, then wiped.
    session.event({"stain": [0.40, 0.30], "radius": 0.025})
    session.tick(3000)
    assert "go_spill" in [b for _, b in session.finish().switches]
    with pytest.raises(rtlplan.Error, match="finished"):
        session.tick()


def test_session_refuses_bad_commands():
    session = rtlplan.Scenario.load(KITCHEN).session(duration=2.0)
    with pytest.raises(rtlplan.Error, match="not an observation"):
        session.observe("cold", True)
    for value in ["yes", 1, 0.0, 2.5]:  # as planner.tick: a bool, or None
        with pytest.raises(rtlplan.Error, match="True, False or None"):
            session.observe("hot", value)
    session.observe("hot", np.bool_(True))
    for bad, why in [({"stain": [0.4]}, "list of 2"), ({"stain": [0.4, float("nan")]}, "stain"),
                     ({"drop": "nothing"}, "nothing"), ({"sett": "hot"}, "sett"),
                     ({"push": [1e9, 0, 0]}, "push"), ({}, "")]:
        with pytest.raises(rtlplan.Error, match=why):
            session.event(bad)
    with pytest.raises(rtlplan.Error):
        session.tick(-1)
    assert session.tick(10 ** 9) == 2000 and session.finished
    with pytest.raises(rtlplan.Error):
        rtlplan.Scenario.load(KITCHEN).session(duration=float("inf"))
    with pytest.raises(rtlplan.Error):
        rtlplan.Scenario.load(KITCHEN).run(seed=-1)


def test_bring_your_own_loop_example():
    spec = importlib.util.spec_from_file_location("own_loop", ROOT / "examples/python/own_loop.py")
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    result, told = example.main(seconds=25.0)
    assert result.all_hold, result.verdicts
    # What the node told the planner is what the log shows, period by period.
    hot_bit = 1 << result.observations.index("hot")
    log = result.log
    told_t = np.array([t for t, _ in told])
    told_hot = np.array([v for _, v in told])
    for row in log:
        # The row's σu is the last one the planner read at or before the row's time
        # (the override sent at period start t applies from the tick at t).
        i = np.searchsorted(told_t, row["t"] + 1e-9, side="right") - 1
        if i >= 0:
            assert bool(int(row["sigma_u"]) & hot_bit) == told_hot[i], row["t"]
    assert told_hot.any() and not told_hot.all()
    behaviours = [b for _, b in result.switches]
    assert "stir" in behaviours and "scoop" in behaviours and "go_spill" in behaviours
    assert result.verdicts["STL deadlines"]["holds"]


def circle_demo(period=4.0, n=400, radius=0.08, phase=0.0):
    t = np.linspace(0.0, period, n)
    a = 2 * np.pi * t / period + phase
    return np.column_stack([t, 0.45 + radius * np.cos(a), radius * np.sin(a), 0.02 + 0 * t])


def test_learn_from_arrays_and_files(tmp_path):
    model = rtlplan.learn([circle_demo(), circle_demo(radius=0.082)], method="fourier")
    assert model.method == "fourier"
    assert model.rmse < 0.003 and len(model.rmse_per_demo) == 2
    assert model.period == pytest.approx(4.0, rel=0.05)
    path = model.rollout([0.45 + 0.081, 0.0, 0.02], seconds=8.0, dt=0.01)
    assert path.shape == (801, 4)
    radius = np.hypot(path[:, 1] - 0.45, path[:, 2])
    assert np.all(np.abs(radius[-100:] - 0.081) < 0.005)  # stays on the cycle
    model.save(tmp_path / "circle")
    again = rtlplan.load_model(tmp_path / "circle.json")
    assert again.method == "fourier" and again.rmse is None
    np.testing.assert_allclose(again.velocity([0.5, 0.0, 0.02]), model.velocity([0.5, 0.0, 0.02]),
                               atol=1e-9)
    assert again.training["method"] == "fourier"
    demos = [ROOT / "tests/cli/data/demos/wipe_right_1.csv",
             str(ROOT / "tests/cli/data/demos/wipe_right_2.csv")]
    wipe = rtlplan.learn(demos, method="fourier", harmonics=10)
    assert wipe.rmse < 0.01 and wipe.training["harmonics"] == 10


def turning_circle_demo(period=4.0, n=400, tilt=0.4):
    """A circle while the tool, pointing down (q = (0, 1, 0, 0): w crosses zero), tilts
    about the tool's x axis by up to `tilt` rad: rows t, x, y, z, qw, qx, qy, qz."""
    base = circle_demo(period, n)
    a = 2 * np.pi * base[:, 0] / period
    half = 0.5 * tilt * np.sin(a)
    # (0, 1, 0, 0) ⊗ (cos h, sin h, 0, 0) = (−sin h, cos h, 0, 0)
    quats = np.column_stack([-np.sin(half), np.cos(half), 0 * a, 0 * a])
    return np.column_stack([base, quats])


def test_learn_full_pose_from_arrays(tmp_path):
    demo = turning_circle_demo()
    assert demo[:, 4].min() < 0 < demo[:, 4].max()
    model = rtlplan.learn(demo, method="fourier", pose="full", harmonics=6)
    assert model.rmse < 0.002
    (orientation,) = model.orientation_rmse_per_demo
    assert orientation < 0.005
    model.save(tmp_path / "turning")
    again = rtlplan.load_model(tmp_path / "turning.json")
    np.testing.assert_allclose(again.velocity([0.5, 0.0, 0.02]), model.velocity([0.5, 0.0, 0.02]),
                               atol=1e-9)
    assert model.full_pose and again.full_pose
    # The field's angular part, read back from the files. The loop tilts about x only; a
    # tool turned 0.2 rad about the base z axis, Exp(0.2 z) ⊗ (0, 1, 0, 0), is pulled back
    # at k_R = 5 /s: ω_z ≈ −5 · 0.2 = −1 rad/s.
    tilted = [0.0, np.cos(0.1), np.sin(0.1), 0.0]
    v1, w1 = model.twist([0.53, 0.0, 0.02], tilted)
    v2, w2 = again.twist([0.53, 0.0, 0.02], tilted)
    np.testing.assert_allclose(w1, w2, atol=1e-9)
    np.testing.assert_allclose(v1, v2, atol=1e-9)
    assert -1.2 < w1[2] < -0.8
    with pytest.raises(rtlplan.Error, match="unit quaternion"):
        model.twist([0.5, 0.0, 0.02], [0.0, 0.0, 0.0, 0.0])
    # Position-only, the same demo has no orientation figure.
    assert rtlplan.learn(demo, method="fourier").orientation_rmse_per_demo == []
    with pytest.raises(rtlplan.Error, match="no orientations"):
        rtlplan.learn(circle_demo(), method="fourier", pose="full")
    with pytest.raises(rtlplan.Error, match="unknown pose"):
        rtlplan.learn(demo, method="fourier", pose="sideways")


def test_learn_selects_demos_flags_repeats_and_bad_fits():
    demo = circle_demo()
    model = rtlplan.learn([demo, demo.copy()])
    assert len(model.rmse_per_demo) == 1 and not model.bad_fit
    assert "demos[1] is the same demonstration as demos[0]" in model.warnings[0]
    wipe = str(ROOT / "tests/cli/data/demos/wipe_right_1.csv")
    assert rtlplan.learn(wipe, demo=[0]).rmse == rtlplan.learn(wipe).rmse
    with pytest.raises(rtlplan.Error, match="out of range"):
        rtlplan.learn(wipe, demo=[1])
    with pytest.raises(rtlplan.Error, match="an array is one demonstration"):
        rtlplan.learn(circle_demo(), demo=[7])
    bad = rtlplan.learn(wipe, harmonics=1)
    assert bad.bad_fit and any("a bad fit" in w for w in bad.warnings)
    with pytest.raises(rtlplan.Error, match="the fit is bad"):
        rtlplan.learn(wipe, harmonics=1, strict=True)
    with pytest.raises(rtlplan.Error, match="max_rmse"):
        rtlplan.learn(wipe, max_rmse=float("nan"))


def test_an_open_stroke_is_run_once_by_default_or_there_and_back():
    t = np.linspace(0.0, 3.0, 200)
    u = 0.5 - 0.5 * np.cos(np.pi * t / 3.0)
    stroke = np.column_stack([t, 0.45 + 0.05 * np.sin(np.pi * u), -0.2 + 0.4 * u, 0.3 + 0 * t])
    # By default (as rtlplan learn): run once, it comes to rest at the stroke's end, and is
    # saved and loaded as it is.
    once = rtlplan.learn(stroke)
    assert once.method == "stroke"
    assert "run once" in once.notes[0] and once.rmse < 0.001 and not once.bad_fit
    assert once.period == pytest.approx(3.0)
    rest = once.rollout(stroke[0, 1:], seconds=9.0)
    assert np.linalg.norm(rest[-1, 1:] - stroke[-1, 1:]) < 0.002
    assert np.linalg.norm(once.velocity(rest[-1, 1:])) < 0.01
    assert rtlplan.learn(stroke, stroke="once").rmse == once.rmse
    # There and back, asked for: a cycle of period 2T.
    model = rtlplan.learn(stroke, stroke="there-and-back")
    assert "there and back" in model.notes[0] and model.period == pytest.approx(6.0, rel=0.01)
    path = model.rollout(stroke[0, 1:], seconds=3.0)
    assert np.linalg.norm(path[-1, 1:] - stroke[-1, 1:]) < 0.002  # at the end after T
    assert model.rmse < 0.004
    closed = rtlplan.learn(stroke, stroke="loop")
    assert not any("open stroke" in n for n in closed.notes)
    assert "closed loop" in closed.warnings[0]
    with pytest.raises(rtlplan.Error, match="unknown stroke"):
        rtlplan.learn(stroke, stroke="sideways")
    with pytest.raises(rtlplan.Error, match="some demos are open strokes"):
        rtlplan.learn([stroke, circle_demo()])
    assert rtlplan.learn([stroke, circle_demo()], stroke="loop").bad_fit


def test_the_order_is_chosen_by_held_out_error_and_recorded(tmp_path):
    """The command's defaults: method fourier, harmonics chosen (and said and stored)."""
    demos = [ROOT / "tests/cli/data/demos/wipe_right_1.csv"]
    model = rtlplan.learn(demos)
    assert model.method == "fourier"
    order = model.training["order"]
    assert order["chosen_by"] == "held-out stretches"
    assert any(n.startswith("order: %d harmonics" % model.training["harmonics"])
               and "held-out error" in n for n in model.notes)
    assert all(e >= order["held_out_rmse_m"] - 1e-15 for _, e in order["tried"])
    model.save(tmp_path / "wipe")
    assert rtlplan.load_model(tmp_path / "wipe.json").training["order"] == order
    given = rtlplan.learn(demos, harmonics=12)
    assert given.training["harmonics"] == 12 and given.training["order"]["chosen_by"] == "given"


def test_learn_refuses_bad_demos():
    with pytest.raises(rtlplan.Error, match=r"shape \(N, 4\).*got shape \(5, 3\)"):
        rtlplan.learn(np.zeros((5, 3)))
    bad = circle_demo()
    bad[10, 0] = bad[9, 0]
    with pytest.raises(rtlplan.Error, match="row 10: time must increase"):
        rtlplan.learn([circle_demo(), bad])
    bad = circle_demo()
    bad[3, 2] = np.nan
    with pytest.raises(rtlplan.Error, match="row 3"):
        rtlplan.learn(bad)
    with pytest.raises(rtlplan.Error, match="does not move"):
        rtlplan.learn(np.column_stack([np.linspace(0, 1, 50), np.zeros((50, 3))]))
    with pytest.raises(rtlplan.Error, match="unknown method"):
        rtlplan.learn(circle_demo(), method="spline")
    with pytest.raises(rtlplan.Error, match="harmonics"):
        rtlplan.learn(circle_demo(), harmonics=0)
    with pytest.raises(rtlplan.Error) as e:
        rtlplan.learn(str(ROOT / "tests/cli/data/demos/bad.csv"))
    assert e.value.line is not None and e.value.source.endswith("bad.csv")
    with pytest.raises(rtlplan.Error):
        rtlplan.learn([])
    with pytest.raises(rtlplan.Error):
        rtlplan.learn(42)
    with pytest.raises(rtlplan.Error):
        rtlplan.learn(np.array([["a", "b", "c", "d"]] * 5))
    model = rtlplan.learn(circle_demo())
    with pytest.raises(rtlplan.Error):
        model.rollout([0.5, 0.0], 1.0)
    with pytest.raises(rtlplan.Error):
        model.rollout([0.5, 0.0, 0.0], float("nan"))
    with pytest.raises(rtlplan.Error):
        rtlplan.load_model(ROOT / "examples/no_such_model.json")


@pytest.mark.skipif(not rtlplan.has_node_trainer(), reason="this build has no libtorch")
def test_learn_a_neural_ode(tmp_path):
    model = rtlplan.learn(circle_demo(), method="node", samples=100, iterations=30, seed=1)
    assert model.method == "node" and model.training["iterations"] == 30
    assert np.isfinite(model.rmse) and model.rmse < 0.2
    model.save(tmp_path / "circle")
    assert (tmp_path / "circle.npy").exists()
    again = rtlplan.load_model(tmp_path / "circle.json")
    np.testing.assert_allclose(again.velocity([0.5, 0.0, 0.02]), model.velocity([0.5, 0.0, 0.02]),
                               rtol=1e-5, atol=1e-7)


def test_import_weights_trained_elsewhere_and_evaluate(tmp_path):
    # The shipped model's weights under an .eqx name: the authors' layout.
    eqx = tmp_path / "authors.eqx"
    eqx.write_bytes((ROOT / "examples/models/wipe_right.npy").read_bytes())
    demo = ROOT / "examples/demos/wipe_right_1.csv"
    model = rtlplan.import_model(eqx, demo)
    assert model.method == "node" and not model.bad_fit and model.rmse < 0.005
    model.save(tmp_path / "wr")
    again = rtlplan.load_model(tmp_path / "wr.json")
    report = again.evaluate(demo)
    assert report["rmse"] == pytest.approx(model.rmse, abs=1e-9)
    # The shipped model judged against its own demos gives the figures its sidecar recorded.
    shipped = rtlplan.load_model(ROOT / "examples/models/wipe_right.json")
    demos = sorted(str(p) for p in (ROOT / "examples/demos").glob("wipe_right_*.csv"))
    report = shipped.evaluate(demos)
    np.testing.assert_allclose(report["rmse_per_demo"], shipped.training["rmse_m"], rtol=1e-6)
    wrong = rtlplan.load_model(ROOT / "examples/models/wipe_left.json").evaluate(demos[0])
    assert wrong["bad_fit"] and wrong["diverged"] > 0
    with pytest.raises(rtlplan.Error):
        rtlplan.import_model(ROOT / "examples/models/wipe_right.json", demo)
    with pytest.raises(rtlplan.Error, match="out of range"):
        rtlplan.import_model(eqx, demo, index=2)


@pytest.mark.skipif(not rtlplan.has_node_trainer(), reason="this build has no libtorch")
def test_ctrl_c_stops_a_training():
    """A training of hours (1,000,000 iterations) stopped by a SIGINT from another thread:
    KeyboardInterrupt at the next iteration. Were the interrupt not seen, the training
    would run on and the suite's timeout would fail this test."""
    import _thread
    timer = threading.Timer(0.5, _thread.interrupt_main)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            rtlplan.learn(circle_demo(), method="node", samples=100, iterations=1000000)
    finally:
        timer.cancel()


def write_authors_pair(folder, task, loops, durations, n=200):
    """trajectory_data_<task>_orig.npy (poses (D, 1, N, 7) in m, w-first quaternions whose
    sign flips from sample to sample) and its companion (normalised poses, velocities,
    times, 1/T per demo, the min-max box), float32 records back to back as the authors'."""
    poses = np.zeros((len(loops), 1, n, 7), np.float32)
    for k, loop in enumerate(loops):
        s = np.linspace(0, 1, n)
        poses[k, 0, :, :3] = loop(s)
        q = np.column_stack([0.05 * np.sin(2 * np.pi * s), np.ones(n), 0 * s, 0.01 + 0 * s])
        q /= np.linalg.norm(q, axis=1, keepdims=True)
        q[1::2] *= -1
        poses[k, 0, :, 3:] = q
    lo = poses[..., :3].reshape(-1, 3).min(0)
    hi = poses[..., :3].reshape(-1, 3).max(0)
    standard = poses.copy()
    span = np.where(hi > lo, hi - lo, 1.0)  # a flat axis normalises to 0
    standard[..., :3] = (poses[..., :3] - lo) / span
    vel = np.full_like(poses, 99.0)
    with open(folder / f"trajectory_data_{task}_orig.npy", "wb") as f:
        np.save(f, poses)
        np.save(f, vel)
    with open(folder / f"trajectory_data_{task}.npy", "wb") as f:
        for a in [standard, vel, np.linspace(0, 1, n).astype(np.float32),
                  (1.0 / np.array(durations, np.float32)).reshape(-1, 1, 1),
                  np.column_stack([lo, hi]).astype(np.float32)]:
            np.save(f, a)
    return folder / f"trajectory_data_{task}_orig.npy", folder / f"trajectory_data_{task}.npy"


def test_recordings_shaped_like_the_authors(tmp_path):
    """Two differing passes in one float32 pair, starting at different points of the
    loop: picked by index, both files of the pair recognised as one recording, and the
    two passes laid onto each other in phase."""
    def loop(radius, phase):
        def at(s):
            a = 2 * np.pi * s + phase
            return np.column_stack([0.45 + radius * np.cos(a), -0.25 + 0.12 * np.sin(a),
                                    0.02 + 0 * s])
        return at
    orig, companion = write_authors_pair(tmp_path, "wiping_right", [loop(0.10, 0.0),
                                                                    loop(0.104, 1.9)],
                                         [11.62, 10.84])
    both = rtlplan.learn([orig, companion])
    assert sum("is the same demonstration as" in w for w in both.warnings) == 2, both.warnings
    assert len(both.rmse_per_demo) == 2 and not both.bad_fit
    assert max(both.rmse_per_demo) < 0.005  # the passes, 1.9 rad apart, aligned in phase
    assert both.period == pytest.approx((11.62 + 10.84) / 2, rel=0.01)
    second = rtlplan.learn(orig, demo=[1])
    assert len(second.rmse_per_demo) == 1
    assert second.period == pytest.approx(10.84, rel=0.01)
    with pytest.raises(rtlplan.Error, match="holds 2 demonstration"):
        rtlplan.learn(orig, demo=[2])
