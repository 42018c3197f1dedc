"""The log from Python says what the CSV and the recordings say, by the same names: the
behaviour's name, σu as one bool per observation, the plan status's name; and
RunResult.to_pandas() is the CSV's table (docs/formats.md §7)."""
import os
import pathlib
import subprocess

import numpy as np
import pytest

import rtlplan

ROOT = pathlib.Path(os.environ.get("RTLPLAN_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
KITCHEN = str(ROOT / "examples/kitchen.yaml")


@pytest.fixture(scope="module")
def kitchen():
    """A kitchen run with every kind of row: scoop, stir when hot, the spill reached."""
    return rtlplan.Scenario.load(KITCHEN).run(seed=7, duration=20.0)


def test_the_log_names_behaviours_statuses_and_observations(kitchen):
    log = kitchen.log
    names = ["hold", *kitchen.behaviours]
    assert list(log["behaviour_name"]) == [names[b + 1] for b in log["behaviour"]]
    assert {"scoop", "stir", "go_spill"} <= set(log["behaviour_name"])
    statuses = ["ok", "holding", "deadlock", "rejected"]
    assert list(log["status"]) == [statuses[s] for s in log["plan_status"]]
    assert "holding" in set(log["status"])  # the reach for the spill is durative
    # σu decoded: one bool per observation, by name, in the spec's order.
    assert log["sigma"].dtype.names == tuple(kitchen.observations)
    for i, name in enumerate(kitchen.observations):
        np.testing.assert_array_equal(log["sigma"][name], (log["sigma_u"] >> i) & 1 == 1)
        assert log["sigma"][name].dtype == np.bool_
    assert log["sigma"]["hot"].any() and not log["sigma"]["hot"].all()  # hot from 5 s
    # What the run's word says, row by row where the word has a letter.
    first_hot = log["t"][np.argmax(log["sigma"]["hot"])]
    hot_letters = [t for t, sigma, _ in kitchen.word if sigma["hot"]]
    assert first_hot == pytest.approx(hot_letters[0], abs=0.011)
    assert log["orientation_error"].dtype == np.float64
    # The numbers behind the names stay (the fields before this change, in their order).
    assert log.dtype.names[:17] == (
        "t", "q", "x", "x_ref_dot", "target", "behaviour", "state", "state_set", "sigma_u",
        "barrier", "stl_barrier", "lyapunov", "eta", "contact_force", "plan_status",
        "qp_status", "blending")


def test_a_sessions_log_has_the_names_too():
    session = rtlplan.Scenario.load(KITCHEN).session(duration=6.0)
    session.tick(6000)
    log = session.log
    assert log["behaviour_name"][0] == "scoop" and log["sigma"]["hot"][-1]
    assert not log["sigma"]["hot"][0]


def test_to_pandas_is_the_csv_table(kitchen, tmp_path):
    pd = pytest.importorskip("pandas")
    cli = os.environ.get("RTLPLAN_CLI")
    if not cli:
        pytest.skip("RTLPLAN_CLI is not set (the suite sets it)")
    log_csv = tmp_path / "log.csv"
    done = subprocess.run([cli, "run", KITCHEN, "--seed", "7", "--duration", "20",
                           "--log", str(log_csv), "--report", str(tmp_path / "report")],
                          capture_output=True, text=True, timeout=300, check=False)
    assert done.returncode in (0, 3), done.stderr
    csv = pd.read_csv(log_csv)
    frame = kitchen.to_pandas()
    # The CSV's columns, by its names and in its order, then the names decoded.
    assert list(frame.columns[:len(csv.columns)]) == list(csv.columns)
    assert list(frame.columns[len(csv.columns):]) == ["status"] + [
        f"sigma.{n}" for n in kitchen.observations]
    assert len(frame) == len(csv) == len(kitchen.log)
    for column in csv.columns:
        if column == "behaviour":
            assert list(frame[column].astype(str)) == list(csv[column])
        elif column == "barrier":
            b = frame[column].where(np.isfinite(frame[column]), 1e9)
            np.testing.assert_allclose(b, csv[column], rtol=2e-5, atol=2e-6)
        else:  # the CSV holds 6 significant digits
            np.testing.assert_allclose(frame[column].astype(float), csv[column],
                                       rtol=2e-5, atol=2e-6, err_msg=column)
    assert frame["behaviour"].dtype == "category" and frame["blending"].dtype == bool
    assert frame["sigma.hot"].dtype == bool
    np.testing.assert_array_equal(frame["sigma.hot"], kitchen.log["sigma"]["hot"])
    assert set(frame["status"]) <= {"ok", "holding", "deadlock", "rejected"}


def test_to_pandas_says_what_it_needs_without_pandas(kitchen, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "pandas", None)
    with pytest.raises(ImportError, match="python3-pandas"):
        kitchen.to_pandas()
