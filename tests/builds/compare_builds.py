#!/usr/bin/env python3
"""One build, one behaviour: every scenario under examples/ and seeded random schedules of
every task, run by two builds of `rtlplan` (the dev build and the release build users run)
with the same seed, must reach the same verdicts, hold every one of them, and write logs
equal within the tolerance below.

    compare_builds.py --reference BUILD_A/apps/cli/rtlplan --candidate BUILD_B/apps/cli/rtlplan
                      --source SOURCE_DIR --work DIR [--seeds N] [--mujoco]

Tolerance: the columns that are names or integers (behaviour, automaton state, state set,
observations, plan and QP status, blending) must be equal; every other value must agree
within 1e-9 + 1e-6·|value| (the log prints six significant digits, so this allows the last
printed digit to round the other way and nothing more: two builds that compute the same
trajectory print the same file).

Exit status: 0 when every run agrees and holds, 1 otherwise, 77 (ctest's skip) when the
reference build is missing and RTLPLAN_REQUIRE_COMPARE is not set (`make test` sets it,
so there a missing build fails).
"""
import argparse
import csv
import glob
import os
import subprocess
import sys

EXACT = {"behaviour", "state", "state_set", "sigma_u", "plan_status", "qp_status", "blending"}
REL, ABS = 1e-6, 1e-9


def verdict_lines(stdout):
    """The summary's verdict lines and its last line: what is judged, without timings
    (the first line's wall time and the controller's tick times differ from run to run)
    or the paths written."""
    keep = []
    for line in stdout.splitlines():
        if line.startswith(("  ok ", "  FAILS ")) or line in ("every verdict holds",
                                                               "some verdicts FAIL"):
            keep.append(line)
    return keep


def compare_logs(a, b):
    """The first difference between two CSV logs beyond the tolerance, or None."""
    with open(a, newline="") as fa, open(b, newline="") as fb:
        ra, rb = list(csv.reader(fa)), list(csv.reader(fb))
    if not ra or not rb:
        return "a log is empty"
    if ra[0] != rb[0]:
        return "the logs' columns differ: %s vs %s" % (ra[0], rb[0])
    if len(ra) != len(rb):
        return "the logs have %d and %d rows" % (len(ra), len(rb))
    header = ra[0]
    for row, (x, y) in enumerate(zip(ra[1:], rb[1:]), start=2):
        for col, (u, v) in enumerate(zip(x, y)):
            if u == v:
                continue
            name = header[col]
            if name in EXACT:
                return "row %d (t = %s), column %s: %s vs %s" % (row, x[0], name, u, v)
            try:
                fu, fv = float(u), float(v)
            except ValueError:
                return "row %d (t = %s), column %s: %r vs %r" % (row, x[0], name, u, v)
            if abs(fu - fv) > ABS + REL * max(abs(fu), abs(fv)):
                return "row %d (t = %s), column %s: %s vs %s (beyond %g + %g|x|)" % (
                    row, x[0], name, u, v, ABS, REL)
    return None


def run(binary, scenario, args, log, report):
    cmd = [binary, "run", scenario, "--log", log, "--report", report] + args
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    return p.returncode, p.stdout, p.stderr


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--reference", required=True, help="rtlplan of the first build")
    ap.add_argument("--candidate", required=True, help="rtlplan of the second build")
    ap.add_argument("--source", required=True, help="the source tree")
    ap.add_argument("--work", required=True, help="scratch folder for logs and reports")
    ap.add_argument("--seeds", type=int, default=3, help="seeds per random schedule")
    ap.add_argument("--mujoco", action="store_true", help="also run the examples on MuJoCo")
    o = ap.parse_args()
    for b in (o.reference, o.candidate):
        if not os.access(b, os.X_OK):
            print("compare_builds: %s is not built" % b)
            return 1 if os.environ.get("RTLPLAN_REQUIRE_COMPARE") else 77
    cases = []  # (label, scenario, extra args)
    for s in sorted(glob.glob(os.path.join(o.source, "examples", "*.yaml"))):
        cases.append((os.path.basename(s), s, []))
        if o.mujoco:
            cases.append((os.path.basename(s) + " on MuJoCo", s, ["--plant", "mujoco"]))
    schedules = sorted(glob.glob(os.path.join(o.source, "tests", "builds", "*_random.yaml")))
    for s in schedules:
        first = 9001 if os.path.basename(s).startswith("whiteboard") else 1
        for seed in range(first, first + o.seeds):
            cases.append(("%s seed %d" % (os.path.basename(s), seed), s, ["--seed", str(seed)]))
    failures = 0
    for i, (label, scenario, extra) in enumerate(cases):
        outs = []
        for side, binary in (("a", o.reference), ("b", o.candidate)):
            d = os.path.join(o.work, "%03d%s" % (i, side))
            os.makedirs(d, exist_ok=True)
            log = os.path.join(d, "log.csv")
            outs.append(run(binary, scenario, extra, log, d) + (log,))
        (rc_a, out_a, err_a, log_a), (rc_b, out_b, err_b, log_b) = outs
        problem = None
        if rc_a != rc_b:
            problem = "exit status %d vs %d" % (rc_a, rc_b)
        elif verdict_lines(out_a) != verdict_lines(out_b):
            diff = [(x, y) for x, y in zip(verdict_lines(out_a), verdict_lines(out_b)) if x != y]
            problem = "verdicts differ: %s" % (diff[:3] or "different counts")
        elif rc_a != 0:
            problem = "exit status %d on both builds:\n%s%s" % (rc_a, out_a, err_a)
        else:
            problem = compare_logs(log_a, log_b)
        status = "ok  " if problem is None else "FAIL"
        print("%s %s" % (status, label), flush=True)
        if problem is not None:
            failures += 1
            print("     " + problem.replace("\n", "\n     "), flush=True)
    print("%d of %d runs agree on both builds and hold every verdict" %
          (len(cases) - failures, len(cases)))
    return 0 if failures == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
