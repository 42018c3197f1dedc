"""The Python package over the C++ core: formulas, automata, specs, check, the
planner, runs, and errors that carry the place of the mistake."""
import os
import pathlib

import numpy as np
import pytest

import rtlplan

ROOT = pathlib.Path(os.environ.get("RTLPLAN_SOURCE_DIR", pathlib.Path(__file__).parents[2]))


def test_formula_prints_in_spot_spin_and_unicode():
    f = rtlplan.Formula("G(hot -> F stir)")
    assert str(f) == "G(hot -> Fstir)"  # Spot's own spacing
    assert f.to_spin() == "[](hot -> <>stir)"
    assert "□" in f.to_unicode()
    assert f.aps == ["hot", "stir"]
    assert rtlplan.Formula(str(f)) == f
    assert str(rtlplan.simplify("a U (a U b)")) == "a U b"
    assert f.evaluate("hot; cycle{stir}")
    assert not f.evaluate("cycle{hot & !stir}")


def test_parse_error_is_located():
    with pytest.raises(rtlplan.Error) as e:
        rtlplan.Formula("G (hot -> F stir")
    assert e.value.line == 1
    assert e.value.column == 17
    assert "expected ')'" in str(e.value)
    assert isinstance(e.value, ValueError)


def random_word(aps, rng):
    """A lasso word u; cycle{v} over exactly `aps`, each letter a full valuation."""
    def letter():
        return " & ".join(ap if rng.random() < 0.5 else "!" + ap for ap in aps)
    u = "; ".join(letter() for _ in range(rng.integers(0, 3)))
    v = "; ".join(letter() for _ in range(rng.integers(1, 4)))
    return (u + "; " if u else "") + "cycle{" + v + "}"


def test_translate_and_accept_words_like_the_evaluator():
    rng = np.random.default_rng(7)
    compared = 0
    for text in ["G(hot -> F stir)", "F G a | G F b", "a U (b R c)", "X X !a W b"]:
        f = rtlplan.Formula(text)
        a = rtlplan.translate(f)
        t = rtlplan.translate(text, tgba=True)
        assert a.is_state_based and not t.is_state_based
        assert a.num_states >= 1 and a.num_edges >= 1
        for _ in range(40):
            word = random_word(f.aps, rng)
            expected = f.evaluate(word)
            assert a.accepts(word) == expected, (text, word)
            assert t.accepts(word) == expected, (text, word)
            compared += 1
    assert compared == 160
    a = rtlplan.translate("G F a")
    assert rtlplan.read_hoa(a.to_hoa()).num_states == a.num_states
    assert "digraph" in a.to_dot()
    assert rtlplan.translate("G a").is_deterministic


def test_word_with_unknown_proposition_is_an_error():
    with pytest.raises(rtlplan.Error):
        rtlplan.translate("G a").accepts("cycle{b}")


def test_bad_hoa_is_located():
    with pytest.raises(rtlplan.Error) as e:
        rtlplan.read_hoa("HOA: v1\nStates: x\n")
    assert e.value.line == 2


def test_spec_check_and_planner():
    spec = rtlplan.Spec.load(str(ROOT / "examples/hot_pan/hot_pan.yaml"))
    assert spec.observations == ["hot"]
    assert spec.behaviours == ["stir", "press"]
    report = spec.check()
    assert report.holds and report.verdict == "holds" and bool(report)
    assert all(c["in_fragment"] for c in report.grammar)
    planner = spec.planner()
    d = planner.tick({"hot": True})
    assert d.behaviour == "stir" and d.status == "ok"
    assert d.state in d.state_set
    d = planner.tick({"hot": False})
    assert d.behaviour == "press"
    assert "reason" in planner.explain()
    with pytest.raises(rtlplan.Error):
        planner.tick({"hot": 1})
    with pytest.raises(rtlplan.Error):
        planner.tick({})
    with pytest.raises(rtlplan.Error):
        planner.tick({"hot": True, "cold": True})


def test_check_finds_a_deadlock_whose_witness_replays():
    spec = rtlplan.Spec.load(str(ROOT / "examples/deadlock/deadlock.yaml"))
    report = spec.check()
    assert not report.holds and report.verdict == "deadlock"
    planner = spec.planner()
    statuses = [planner.tick(step).status for step in report.witness]
    assert statuses[-1] == "deadlock"


def test_spec_errors_name_the_place():
    text = "task: t\nuncontrollable: {a: x}\ncontrollable: {b: {motion: m}}\nformula: G(a -> b\n"
    with pytest.raises(rtlplan.Error) as e:
        rtlplan.Spec.from_yaml(text, "mine.yaml")
    assert e.value.source == "mine.yaml"
    assert e.value.line == 4
    with pytest.raises(rtlplan.Error) as e:
        rtlplan.Spec.load(str(ROOT / "examples/no/such.yaml"))
    assert "cannot open the file" in str(e.value)


def test_run_a_scenario_and_read_its_log():
    r = rtlplan.run(str(ROOT / "examples/kitchen.yaml"), duration=15.0)
    assert r.duration == pytest.approx(15.0)
    assert "spec" in r.verdicts and "safety barriers" in r.verdicts
    assert r.all_hold == all(v["holds"] for v in r.verdicts.values())
    log = r.log
    assert log.dtype.names[:3] == ("t", "q", "x")
    assert log["x"].shape == (len(log), 3)
    assert log["q"].shape[1] == 7
    assert np.all(np.diff(log["t"]) > 0)
    assert np.min(log["barrier"]) >= -1e-6
    assert [b for _, b in r.switches][:2] == ["scoop", "stir"]  # hot from 5 s
    with pytest.raises(rtlplan.Error):
        rtlplan.run(str(ROOT / "examples/kitchen.yaml"), duration=-1.0)
    with pytest.raises(rtlplan.Error):
        rtlplan.run(str(ROOT / "examples/no_such.yaml"))


def test_a_recorded_run_reads_back_as_the_dashboard_replays_it(tmp_path):
    path = tmp_path / "sub" / "kitchen.jsonl"
    r = rtlplan.Scenario.load(str(ROOT / "examples/kitchen.yaml")).run(duration=8.0, record=path)
    rec = rtlplan.read_recording(path)
    assert rec["path"] == str(path)
    assert len(rec["frames"]) == 801  # t = 0, then every 10 ms
    assert rec["frames"][-1]["t"] == pytest.approx(8.0)
    # The same run: its switches, with the planner's reasons, and its verdicts.
    switches = [s for f in rec["frames"] for s in f.get("switches", [])]
    assert [(round(s["t"], 6), s["to"]) for s in switches] == [(round(t, 6), b) for t, b in r.switches]
    assert all("takes edge" in s["reason"] for s in switches)
    assert {v["name"]: v["holds"] for v in rec["end"]["verdicts"]} == {k: v["holds"] for k, v in r.verdicts.items()}
    assert "scoop" in [b["name"] for b in rec["info"]["behaviours"]]
    # A damaged recording is an Error with its place.
    lines = path.read_text().splitlines()
    lines[3] = lines[3].replace('"state":', '"state":-', 1)
    bad = tmp_path / "bad.jsonl"
    bad.write_text("\n".join(lines) + "\n")
    with pytest.raises(rtlplan.Error) as e:
        rtlplan.read_recording(bad)
    assert e.value.line == 4 and "'state'" in str(e.value)


def test_hostile_input_raises_and_never_crashes():
    with pytest.raises(rtlplan.Error) as e:
        rtlplan.Formula("a U " * 20000 + "b")
    assert "nested too deeply" in str(e.value)
    with pytest.raises(rtlplan.Error) as e:
        rtlplan.translate(" & ".join(f"F p{i}" for i in range(14)), max_states=500)
    assert "cannot translate" in str(e.value)
    with pytest.raises(TypeError):
        rtlplan.Formula(None)
    with pytest.raises(rtlplan.Error):
        rtlplan.translate(42)
    with pytest.raises(rtlplan.Error):
        rtlplan.Spec.from_yaml("a: [unclosed\n")
    with pytest.raises(rtlplan.Error):
        rtlplan.Spec.from_yaml("\0" * 100)
    with pytest.raises(rtlplan.Error):
        rtlplan.run(str(ROOT / "examples/kitchen.yaml"), plant="imaginary")
