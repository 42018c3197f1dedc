"""What a careless or hostile caller passes: each case here once crashed the
interpreter, deadlocked, took minutes, or raised the wrong exception (a red-team pass
over the package); now each is rtlplan.Error (or TypeError for a wrong Python type)."""
import os
import pathlib
import threading

import numpy as np
import pytest

import rtlplan

ROOT = pathlib.Path(os.environ.get("RTLPLAN_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
KITCHEN = str(ROOT / "examples/kitchen.yaml")
HOT_PAN = str(ROOT / "examples/hot_pan/hot_pan.yaml")


def test_event_sequences_that_make_their_items_or_change_their_length():
    session = rtlplan.Scenario.load(KITCHEN).session(duration=1.0)

    class Pair:  # items made on demand (once read through a dead reference: SIGSEGV)
        def __len__(self):
            return 2

        def __getitem__(self, i):
            if i > 1:
                raise IndexError(i)
            return 0.40 - 0.10 * i

    session.event({"stain": Pair()})

    class Growing(Pair):  # says 2, then a billion
        calls = 0

        def __len__(self):
            Growing.calls += 1
            return 2 if Growing.calls == 1 else 10 ** 9

    session.event({"stain": Growing()})
    with pytest.raises(rtlplan.Error):
        session.event({"stain": [0.4, 0.3 + 0j]})
    with pytest.raises(rtlplan.Error):
        session.event({"\udcff": 1})
    with pytest.raises(rtlplan.Error):
        session.event({"set": "\udcff"})
    session.event({"stain": np.array([0.40, 0.30])})  # numpy numbers are numbers
    assert session.tick(10) == 10


def test_an_event_whose_values_call_the_session_back():
    session = rtlplan.Scenario.load(KITCHEN).session(duration=1.0)

    class Sneaky:
        def __len__(self):
            return 2

        def __getitem__(self, i):
            session.state()  # re-enters the session while the event is read
            if i > 1:
                raise IndexError(i)
            return 0.40 - 0.10 * i

    session.event({"stain": Sneaky()})
    assert session.tick(5) == 5


def test_a_long_tick_in_one_thread_and_calls_from_another():
    """tick(n > 200) runs without the GIL; another thread's state(), tick() and finish()
    wait for it instead of deadlocking."""
    session = rtlplan.Scenario.load(KITCHEN).session(duration=10.0)
    ticker = threading.Thread(target=session.tick, args=(5000,))
    ticker.start()
    seen = [session.state()["t"] for _ in range(20)]
    session.tick(1)
    ticker.join(timeout=120)
    assert not ticker.is_alive()
    assert seen == sorted(seen) and session.state()["t"] == pytest.approx(5.001)
    second = threading.Thread(target=session.tick, args=(3000,))
    second.start()
    result = session.finish()  # waits for the tick, then judges
    second.join(timeout=120)
    assert not second.is_alive() and result.duration >= 5.0
    with pytest.raises(rtlplan.Error, match="finished"):
        session.tick(500)


def test_text_that_is_not_utf8_or_not_text(tmp_path):
    a = rtlplan.translate("G a")
    with pytest.raises(rtlplan.Error):
        a.accepts("cycle{é}")
    # Files whose excerpts quote bytes that are not UTF-8.
    for name, load in [("spec.yaml", rtlplan.Spec.load), ("scenario.yaml", rtlplan.Scenario.load),
                       ("model.json", rtlplan.load_model)]:
        path = tmp_path / name
        path.write_bytes(b"task: \xff\xfe[\n\x00\x01{\"\xc3\n")
        with pytest.raises(rtlplan.Error):
            load(path)
    planner = rtlplan.Spec.load(HOT_PAN).planner()
    with pytest.raises(rtlplan.Error, match="text"):
        planner.tick({"\udcff": True})
    with pytest.raises(TypeError):
        planner.tick({"hot": True}, complete=None)


def test_paths_with_nul_bytes_and_names_that_are_not_files(tmp_path):
    for load in (rtlplan.Spec.load, rtlplan.Scenario.load, rtlplan.load_model):
        with pytest.raises(rtlplan.Error, match="NUL"):
            load(HOT_PAN + "\x00garbage")
        with pytest.raises(rtlplan.Error, match="empty"):
            load("")
    model = rtlplan.learn(np.column_stack([np.linspace(0, 2, 100),
                                           0.45 + 0.05 * np.cos(np.linspace(0, 2 * np.pi, 100)),
                                           0.05 * np.sin(np.linspace(0, 2 * np.pi, 100)),
                                           np.full(100, 0.1)]))
    for bad in [tmp_path, str(tmp_path) + "/", "", str(tmp_path / "x\x00y.json")]:
        with pytest.raises(rtlplan.Error):
            model.save(bad)
    model.save(os.fsencode(str(tmp_path / "bytes")))
    assert (tmp_path / "bytes.json").exists()


def test_an_observation_named_twice_by_a_str_subclass():
    class S(str):
        def __hash__(self):
            return 7

        def __eq__(self, other):
            return False

    spec = rtlplan.Spec.from_yaml(
        "task: t\nuncontrollable: {hot: h, cold: c}\ncontrollable: {a: {motion: m}}\n"
        "formula: G(hot -> a)\n")
    with pytest.raises(rtlplan.Error, match="twice"):
        spec.planner().tick({"hot": True, S("hot"): False})


def test_quadratic_inputs_are_linear_now():
    with pytest.raises(rtlplan.Error, match="nested too deeply"):
        rtlplan.Formula("G" * 300000 + " a")
    names = rtlplan.Formula(" | ".join(f"p{i}" for i in range(60000))).aps
    assert len(names) == 60000
    with pytest.raises(rtlplan.Error) as e:
        rtlplan.Spec.from_yaml("".join(f"k{i}: v\n" for i in range(40000)))
    assert "more diagnostics, not shown" in str(e.value) and len(str(e.value)) < 100000
    with pytest.raises(rtlplan.Error, match="the translation needs more than"):
        rtlplan.translate(" & ".join(f"(F p{i} | G q{i})" for i in range(10)))
    with pytest.raises(rtlplan.Error, match="at most 1000"):
        rtlplan.learn(str(ROOT / "examples/demos/wipe_right_1.csv"), demo=[0] * 100000)
    with pytest.raises(rtlplan.Error, match="samples"):
        rtlplan.learn(str(ROOT / "examples/demos/wipe_right_1.csv"), samples=100000)


def test_values_that_make_no_model():
    t = np.linspace(0, 2, 100)
    huge = np.column_stack([t, 1e300 * np.cos(t), 1e300 * np.sin(t), 0 * t])
    with pytest.raises(rtlplan.Error):
        rtlplan.learn(huge)


def test_formulas_compare_with_anything_and_spec_formulas_know_their_propositions():
    f = rtlplan.Formula("G(hot -> F stir)")
    assert f != 3 and not (f == "G(hot -> F stir)") and f in [3, f]
    spec = rtlplan.Spec.load(HOT_PAN)
    assert "hot" in spec.formula.aps
    letters = " & ".join(spec.formula.aps)
    assert isinstance(spec.formula.evaluate(f"cycle{{{letters}}}"), bool)


# Each of these crashed the interpreter, blocked, took minutes,
# or was accepted though wrong.
DATA = ROOT / "tests/cli/data/hostile"


def test_deep_formulas_in_a_thread_with_a_small_stack():
    """C2: a 999-deep formula in a thread with a 512 KB stack was a SIGSEGV."""
    seen = []

    def work():
        for make in (lambda: rtlplan.Formula("(" * 999 + "a" + ")" * 999),
                     lambda: rtlplan.translate("X " * 999 + "a")):
            try:
                make()
                seen.append("ok")
            except rtlplan.Error as e:
                seen.append(str(e))

    threading.stack_size(512 * 1024)
    try:
        t = threading.Thread(target=work)
        t.start()
        t.join()
    finally:
        threading.stack_size(0)
    assert len(seen) == 2
    for message in seen:
        assert "nested too deeply" in message and "stack left to this thread" in message


def test_a_word_with_a_mistake_per_letter_gives_a_short_message():
    """H13: 100,000 mistakes each repeating the 300 KB line made a 30 MB message."""
    with pytest.raises(rtlplan.Error) as e:
        rtlplan.Formula("G F a").evaluate("b; " * 100000 + "cycle{a}")
    assert len(str(e.value)) < 100000
    assert len(e.value.diagnostics) == 101
    assert e.value.diagnostics[-1] == "(and 99900 more diagnostics, not shown)"


def test_budgets_stop_translation_simplification_and_learning():
    """H1, H4, H11: bounded in steps; the message names the keyword that raises it."""
    responses = " & ".join("G(p%d -> F q%d)" % (i, i) for i in range(8))
    with pytest.raises(rtlplan.Error, match=r"needs more than 1,000,000 steps .*max_work raises it"):
        rtlplan.translate(responses, max_work=1000000)
    assert rtlplan.translate("G(p0 -> F q0)", max_work=1000000).num_states == 2
    with pytest.raises(rtlplan.Error, match="longer than 64 MiB"):
        str(rtlplan.simplify(" xor ".join("p%d" % i for i in range(40))))
    with pytest.raises(rtlplan.Error, match="max_work raises it"):
        rtlplan.simplify(" xor ".join("p%d" % i for i in range(40)), max_work=10)
    demo = str(ROOT / "examples/demos/wipe_left_1.csv")
    spec = rtlplan.Spec.load(str(DATA / "spec_response8.yaml"), max_work=2000000)  # H1
    with pytest.raises(rtlplan.Error, match="spec_response8.yaml.*2,000,000 steps.*max_work raises"):
        spec.check()
    with pytest.raises(rtlplan.Error, match="2,640,000 steps of work"):
        rtlplan.learn(demo, samples=10000, harmonics=200)
    with pytest.raises(rtlplan.Error, match="look_ahead 10000 must be smaller"):
        rtlplan.learn(demo, look_ahead=10000)  # S12: refused before training
    circle = np.column_stack([np.linspace(0, 2, 50),
                              0.45 + 0.05 * np.cos(np.linspace(0, 2 * np.pi, 50)),
                              0.05 * np.sin(np.linspace(0, 2 * np.pi, 50)), np.full(50, 0.1)])
    with pytest.raises(rtlplan.Error, match="at most 1000 demonstrations"):
        rtlplan.learn([circle] * 1001)  # H10


def test_files_that_are_not_files_or_not_what_they_say(tmp_path):
    """H9, S13, S16: a FIFO blocked read_recording for ever; damaged files got in."""
    fifo = tmp_path / "r.jsonl"
    os.mkfifo(fifo)
    with pytest.raises(rtlplan.Error, match="FIFO"):
        rtlplan.read_recording(str(fifo))
    with pytest.raises(rtlplan.Error, match="an edge's label 'G \\(' is not a formula"):
        rtlplan.read_recording(str(DATA / "rec_label_unparsable.jsonl"))
    with pytest.raises(rtlplan.Error, match="the key 't' is given twice") as e:
        rtlplan.read_recording(str(DATA / "rec_dup_t.jsonl"))
    assert e.value.line == 4
    with pytest.raises(rtlplan.Error, match="the header gives 'descr' twice"):
        rtlplan.learn(str(DATA / "npy_dup_descr.npy"))
    with pytest.raises(rtlplan.Error, match="'harmonics' must lie in"):
        rtlplan.load_model(str(DATA / "model_fourier_harmonics1001.json"))
