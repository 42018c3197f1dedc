"""A fuzz target for the Python package's entry points: seeded, mutation-based
(atheris is not packaged by Debian), so a run is reproduced by its seed.

Each input is a seed from fuzz/corpus/python_api (or the other targets' corpora) mutated
(bytes flipped, inserted, deleted, chunks repeated, two seeds spliced), then handed to one
entry point: Formula(), Formula.evaluate(), simplify(), translate(), read_hoa(),
Spec.from_yaml() and its check and planner, read_recording(), load_model(), learn() on
an array. What an entry point may do with hostile text is raise rtlplan.Error (or
TypeError / ValueError for a wrong Python type): anything else, a message over 200 KB, or
the interpreter dying (a crash ends the process) is a failure, printed with the seed and
the input.

    python3 fuzz/python_api_fuzz.py --seconds 600 --seed 1   # a long run
    python3 fuzz/python_api_fuzz.py --runs 300 --seed 7      # what the suite runs

The suite runs a bounded number of inputs (python/tests/test_fuzz_api.py); budgets are
small (max_work) so that no input takes long.
"""
import argparse
import os
import pathlib
import random
import sys
import tempfile
import time

import numpy as np

import rtlplan

ROOT = pathlib.Path(__file__).resolve().parents[1]
CORPORA = ["python_api", "ltl_parse", "hoa_read", "spec_load", "recording_read", "model_sidecar"]
MAX_MESSAGE = 200_000


def seeds():
    out = []
    for name in CORPORA:
        d = ROOT / "fuzz/corpus" / name
        if d.is_dir():
            for f in sorted(d.iterdir()):
                if f.is_file() and f.stat().st_size <= 1 << 16:
                    out.append(f.read_bytes())
    return out or [b"G(a -> F b)"]


def mutate(rng, data, pool):
    data = bytearray(data)
    for _ in range(rng.randint(1, 8)):
        op = rng.randrange(6)
        if op == 0 and data:  # flip a byte
            data[rng.randrange(len(data))] = rng.randrange(256)
        elif op == 1:  # insert a byte the grammars care about
            data.insert(rng.randrange(len(data) + 1), rng.choice(b"()[]{}\"',;:!&|-<>XFGUR0 \n\r\t@\\"))
        elif op == 2 and data:  # delete a run
            i = rng.randrange(len(data))
            del data[i:i + rng.randint(1, 16)]
        elif op == 3 and data:  # repeat a chunk (deep nesting, long lines)
            i = rng.randrange(len(data))
            chunk = data[i:i + rng.randint(1, 8)]
            data[i:i] = chunk * rng.choice([2, 10, 100, 1000])
        elif op == 4:  # splice another seed in
            other = rng.choice(pool)
            i = rng.randrange(len(data) + 1)
            data[i:i] = other[: rng.randint(0, len(other))]
        elif op == 5 and data:  # truncate
            del data[rng.randrange(len(data)):]
    return bytes(data[: 1 << 17])


def text(data):
    return data.decode("utf-8", "surrogateescape")


def entry_points(tmp):
    def formula(t):
        f = rtlplan.Formula(t)
        str(f), f.to_spin(), f.to_unicode(), f.aps, hash(f)

    def evaluate(t):
        head, _, word = t.partition(";")
        rtlplan.Formula(head or "a").evaluate(word or "cycle{a}")

    def simplify(t):
        str(rtlplan.simplify(t, max_work=200_000))

    def translate(t):
        a = rtlplan.translate(t, max_work=200_000, max_states=2000)
        a.to_hoa(), a.accepts("cycle{{}}")

    def hoa(t):
        a = rtlplan.read_hoa(t)
        a.to_hoa(), a.to_dot()

    def spec(t):
        s = rtlplan.Spec.from_yaml(t)
        s.check()
        s.planner().tick({o: True for o in s.observations})

    def recording(t):
        p = tmp / "r.jsonl"
        p.write_text(t, errors="surrogateescape")
        rtlplan.read_recording(str(p))

    def model(t):
        p = tmp / "m.json"
        p.write_text(t, errors="surrogateescape")
        rtlplan.load_model(str(p))

    def learn(t):
        values = np.frombuffer(t.encode("utf-8", "surrogateescape")[: 8 * 4 * 40], dtype=np.uint8)
        n = len(values) // 4
        if n < 2:
            raise rtlplan.Error("too short")
        arr = values[: 4 * n].reshape(n, 4).astype(float) / 255.0
        arr[:, 0] = np.cumsum(arr[:, 0] + 1e-3)
        rtlplan.learn(arr, samples=50, harmonics=4)

    return [formula, evaluate, simplify, translate, hoa, spec, recording, model, learn]


def run(runs=None, seconds=None, seed=1, quiet=False):
    rng = random.Random(seed)
    pool = seeds()
    done = 0
    start = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="rtlplan_pyfuzz_") as d:
        points = entry_points(pathlib.Path(d))
        while (runs is None or done < runs) and (seconds is None or time.monotonic() - start < seconds):
            data = mutate(rng, rng.choice(pool), pool)
            point = rng.choice(points)
            try:
                point(text(data))
            except rtlplan.Error as e:
                if len(str(e)) > MAX_MESSAGE:
                    fail(seed, done, point, data, "a message of %d bytes" % len(str(e)))
            except (TypeError, ValueError):
                pass
            except Exception as e:  # noqa: BLE001 - anything else is the finding
                fail(seed, done, point, data, "%s: %s" % (type(e).__name__, str(e)[:300]))
            done += 1
    if not quiet:
        print("python_api_fuzz: %d inputs in %.0f s (seed %d), no failure" %
              (done, time.monotonic() - start, seed))
    return done


def fail(seed, n, point, data, what):
    raise AssertionError("python_api_fuzz seed %d input %d (%s): %s\ninput: %r" %
                         (seed, n, point.__name__, what, data[:400]))


if __name__ == "__main__":
    a = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    a.add_argument("--runs", type=int)
    a.add_argument("--seconds", type=float)
    a.add_argument("--seed", type=int, default=int(os.environ.get("RTLPLAN_SEED", "1")))
    args = a.parse_args()
    if args.runs is None and args.seconds is None:
        args.runs = 300
    run(args.runs, args.seconds, args.seed)
    sys.exit(0)
