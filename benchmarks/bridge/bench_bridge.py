"""The bridge's costs over loopback DDS (docs/bridge.md §6), two processes as a lab runs them:
`rtlplan bridge` and `rtlplan sim-robot --dds`.

- state → command: from the pose's source timestamp (the robot's write) to the bridge's write
  of the command that answers it (p50, p99, max), as the bridge measures it;
- the robot's round trip: from its write of a state to its read of the command for it
  (lockstep, where the robot waits for it);
- the controller's time per 1 ms tick in the bridged run next to `rtlplan run`'s (the
  "controller per 1 ms tick" line both print: the planners and the output stage, not DDS);
- the wall time of a 60 s episode in lockstep (as fast as the loop goes) and free-running
  (paced by the robot at 1 kHz).

    python3 benchmarks/bridge/bench_bridge.py --cli build/release/apps/cli/rtlplan [--repeat 3]

Nothing here is asserted; the README's figures come from its output."""
import argparse
import os
import re
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def run(cli, args, timeout=900):
    p = subprocess.run([cli, *args], capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def tick_median(summary):
    m = re.search(r"controller per 1 ms tick: ([0-9.]+) µs median, ([0-9.]+) µs p99", summary)
    return (float(m.group(1)), float(m.group(2))) if m else (float("nan"), float("nan"))


def bridged(cli, scenario, domain, robot_args):
    robot = subprocess.Popen([cli, "sim-robot", scenario, "--dds", *robot_args, "--set",
                              f"bridge.domain={domain}"], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    t0 = time.perf_counter()
    rc, out, err = run(cli, ["bridge", scenario, "--report", f"/tmp/rtlplan-bench-bridge-{domain}",
                             "--set", f"bridge.domain={domain}", "--set",
                             "bridge.state_timeout=0.5"])
    wall = time.perf_counter() - t0
    rout, rerr = robot.communicate(timeout=120)
    if rc != 0:
        sys.exit(f"bridge failed ({rc}):\n{out}\n{err}\n{rout}\n{rerr}")
    lat = re.search(r"state -> command p50 ([0-9.e+]+) us, p99 ([0-9.e+]+) us, max ([0-9.e+]+) us",
                    out)
    trip = re.search(r"state -> its command p50 ([0-9.e+]+) us, p99 ([0-9.e+]+) us", rout)
    return {"wall": wall, "tick": tick_median(out),
            "latency": tuple(float(g) for g in lat.groups()),
            "round_trip": tuple(float(g) for g in trip.groups()) if trip else None}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cli", default="build/release/apps/cli/rtlplan")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--free", action="store_true", help="also the free-running runs (60 s each)")
    a = ap.parse_args()
    domain = 100 + os.getpid() % 100
    for name in ("whiteboard", "kitchen"):
        scenario = os.path.join(ROOT, "examples", name + ".yaml")
        runs = []
        for _ in range(a.repeat):
            rc, out, _ = run(a.cli, ["run", scenario, "--report", "/tmp/rtlplan-bench-run"])
            runs.append(tick_median(out))
        lock = [bridged(a.cli, scenario, domain, ["--lockstep"]) for _ in range(a.repeat)]
        med = lambda xs: statistics.median(xs)
        print(f"{name}: rtlplan run tick {med([r[0] for r in runs]):.2f} µs median "
              f"(p99 {med([r[1] for r in runs]):.2f}); bridged tick "
              f"{med([r['tick'][0] for r in lock]):.2f} µs (p99 {med([r['tick'][1] for r in lock]):.2f})")
        print(f"  lockstep: state -> command p50 {med([r['latency'][0] for r in lock]):.0f} µs, "
              f"p99 {med([r['latency'][1] for r in lock]):.0f} µs, max "
              f"{med([r['latency'][2] for r in lock]):.0f} µs; robot's round trip p50 "
              f"{med([r['round_trip'][0] for r in lock]):.0f} µs, p99 "
              f"{med([r['round_trip'][1] for r in lock]):.0f} µs; 60 s episode in "
              f"{med([r['wall'] for r in lock]):.1f} s of wall time")
        if a.free:
            free = bridged(a.cli, scenario, domain, ["--rate", "1000"])
            print(f"  free-running at 1 kHz: state -> command p50 {free['latency'][0]:.0f} µs, "
                  f"p99 {free['latency'][1]:.0f} µs, max {free['latency'][2]:.0f} µs; "
                  f"60 s episode in {free['wall']:.1f} s of wall time")


if __name__ == "__main__":
    main()
