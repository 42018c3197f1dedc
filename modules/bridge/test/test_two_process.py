"""The bridge as two processes on loopback DDS, as a lab would run it: `rtlplan bridge` (the
planners) and `rtlplan sim-robot --dds` (the robot), each a participant with multicast off
and 127.0.0.1 its only peer, in a domain of the test's own.

- In lockstep the bridged whiteboard and kitchen runs give `rtlplan run`'s verdicts and
  its log: the same behaviours, states and observations row by row, the tool within
  0.5 mm (POSITION_TOLERANCE below).
- Free-running at 1 kHz of wall time, every verdict of both tasks holds.
- A target pose instead of a twist: every verdict holds.
- SIGKILL the robot: the bridge sends one zero twist and nothing after it, says why, and
  exits with status 3.
- The wire, read by a third participant and decoded by npm's @foxglove against ROS 2's
  message definitions, field by field; an observation, a String event and a stain as a
  PointStamped reach the loop, and a malformed event is refused with its reason.
Every wait is bounded; nothing here asserts a speed."""
import csv
import json
import os
import pathlib
import signal
import subprocess
import sys
import time

import pytest

ROOT = pathlib.Path(os.environ.get("RTLPLAN_SOURCE_DIR", pathlib.Path(__file__).parents[3]))
CLI = os.environ.get("RTLPLAN_CLI", "rtlplan")
PEER = os.environ.get("RTLPLAN_DDS_PEER", "rtlplan-dds-peer")
NODE = os.environ.get("RTLPLAN_NODE", "node")
WIRE = pathlib.Path(os.environ.get("RTLPLAN_WIRE_DIR", pathlib.Path(__file__).parent / "wire"))
OPTIMISED = os.environ.get("RTLPLAN_BUILD_TYPE", "") not in ("Debug", "")
WHITEBOARD = ROOT / "examples/whiteboard.yaml"
KITCHEN = ROOT / "examples/kitchen.yaml"
_next_domain = [0]


def domain():
    """A DDS domain of this test's own: two suites running at once do not meet."""
    _next_domain[0] += 1
    return 1 + (os.getpid() * 13 + _next_domain[0]) % 230


def settings(dom, **extra):
    """The test's domain, and a state timeout of 5 s unless given: the whole suite on two
    cores may pause a process for longer than a real robot's 50 ms (the kill test gives
    the default)."""
    extra.setdefault("state_timeout", 5)
    out = ["--set", f"bridge.domain={dom}"]
    for k, v in extra.items():
        out += ["--set", f"bridge.{k}={v}"]
    return out


def start(args, **kw):
    return subprocess.Popen([CLI, *map(str, args)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, **kw)


def finish(p, timeout=600):
    try:
        out, err = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        p.kill()
        out, err = p.communicate()
        pytest.fail(f"{p.args} did not end within {timeout} s:\n{out}\n{err}")
    return p.returncode, out, err


def verdict_lines(summary):
    return [line.strip() for line in summary.splitlines()
            if line.startswith("  ok") or line.startswith("  FAIL")]


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


# The tolerance of a bridged trajectory: the pose crosses the wire as a quaternion, a few
# ulps off the rotation matrix, and where the motion QP changes its active set (the kitchen
# at t = 16 s, pressing on the spill) that moves the command for some milliseconds: the
# tool within 0.1 mm there (measured), equal to the log's 6 digits elsewhere.
POSITION_TOLERANCE = 5e-4  # m
JOINT_TOLERANCE = 5e-3     # rad


def logs_equal(a, b):
    """The same behaviour, automaton state and observations at every row; the tool and the
    joints within the tolerances above."""
    assert len(a) == len(b), f"{len(a)} rows vs {len(b)}"
    for i, (ra, rb) in enumerate(zip(a, b)):
        for k in ("t", "behaviour", "state", "sigma_u"):
            assert ra[k] == rb[k], f"row {i} {k}: {ra[k]!r} vs {rb[k]!r}"
        for k in ("x", "y", "z"):
            assert abs(float(ra[k]) - float(rb[k])) <= POSITION_TOLERANCE, (i, k, ra[k], rb[k])
        for k in ("q1", "q2", "q3", "q4", "q5", "q6", "q7"):
            assert abs(float(ra[k]) - float(rb[k])) <= JOINT_TOLERANCE, (i, k, ra[k], rb[k])


def bridged(tmp_path, scenario, dom, robot_args=(), bridge_args=(), timeout=600):
    robot = start(["sim-robot", scenario, "--dds", *robot_args, *settings(dom)])
    bridge = start(["bridge", scenario, "--report", tmp_path / "bridge", "--log",
                    tmp_path / "bridge.csv", *settings(dom), *bridge_args])
    b = finish(bridge, timeout)
    r = finish(robot, 60)
    return b, r


@pytest.mark.parametrize("scenario", [WHITEBOARD, KITCHEN], ids=["whiteboard", "kitchen"])
def test_lockstep_gives_the_runs_verdicts_and_log(tmp_path, scenario):
    run = subprocess.run([CLI, "run", scenario, "--report", tmp_path / "run", "--log",
                          tmp_path / "run.csv"], capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stdout + run.stderr
    (brc, bout, berr), (rrc, rout, rerr) = bridged(tmp_path, scenario, domain(),
                                                   robot_args=["--lockstep"])
    assert brc == 0, bout + berr
    assert rrc == 0, rout + rerr
    assert "on the dds plant" in bout
    # The run's verdicts, and one more: the robot's state kept coming.
    bridged_lines = verdict_lines(bout)
    assert bridged_lines[:-1] == verdict_lines(run.stdout)
    assert bridged_lines[-1].startswith("ok    robot state: every state within 5000 ms"), bout
    assert "every verdict holds" in bout
    # One tick per state: 60 s of 1 ms ticks and the state after the last (a state the
    # robot sent again, on a loaded machine, is answered again and is no tick).
    assert "60001 robot states, " in bout, bout
    logs_equal(read_csv(tmp_path / "run.csv"), read_csv(tmp_path / "bridge.csv"))
    assert "the bridge stopped" in rout


# Free-running, the robot paces the loop by the wall clock: whether the bridge keeps up with
# 1 kHz is the machine's speed, which lives in the benchmark (benchmarks/bridge/bench_bridge.py
# --free runs both tasks so and fails on a failed verdict), not in the suite's assertions.
@pytest.mark.skipif(not os.environ.get("RTLPLAN_LONG_TESTS"),
                    reason="real time, a minute per task: RTLPLAN_LONG_TESTS=1 (and make bench)")
@pytest.mark.parametrize("scenario", [WHITEBOARD, KITCHEN], ids=["whiteboard", "kitchen"])
def test_free_running_at_1khz_every_verdict_holds(tmp_path, scenario):
    dom = domain()
    robot = start(["sim-robot", scenario, "--dds", "--rate", "1000", *settings(dom)])
    bridge = start(["bridge", scenario, "--report", tmp_path / "bridge",
                    *settings(dom)])
    brc, bout, berr = finish(bridge, 600)
    rrc, rout, rerr = finish(robot, 60)
    assert brc == 0, bout + berr + rout + rerr
    assert "every verdict holds" in bout
    assert rrc == 0 and "the bridge stopped" in rout, rout + rerr


def test_a_target_pose_instead_of_a_twist(tmp_path):
    (brc, bout, berr), (rrc, rout, rerr) = bridged(
        tmp_path, WHITEBOARD, domain(), robot_args=["--lockstep", "--set", "bridge.command=pose"],
        bridge_args=["--set", "bridge.command=pose"])
    assert brc == 0, bout + berr + rout + rerr
    assert "every verdict holds" in bout
    assert rrc == 0, rout + rerr


def test_network_discovery_reads_cyclonedds_uri(tmp_path):
    """discovery: network takes Cyclone DDS's own configuration: here a CYCLONEDDS_URI that
    keeps it on loopback with multicast off (the tests' rule), for both processes."""
    config = tmp_path / "cyclonedds.xml"
    config.write_text(
        '<CycloneDDS><Domain id="any"><General><Interfaces>'
        '<NetworkInterface address="127.0.0.1"/></Interfaces>'
        "<AllowMulticast>false</AllowMulticast></General><Discovery>"
        "<ParticipantIndex>auto</ParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers>"
        "</Discovery></Domain></CycloneDDS>")
    env = dict(os.environ, CYCLONEDDS_URI=config.as_uri())
    dom = domain()
    net = ["--set", "bridge.discovery=network", *settings(dom)]
    robot = start(["sim-robot", WHITEBOARD, "--dds", "--lockstep", "--duration", "3", *net],
                  env=env)
    bridge = start(["bridge", WHITEBOARD, "--duration", "3", "--report", tmp_path / "b", *net],
                   env=env)
    rc, out, err = finish(bridge, 300)
    finish(robot, 60)
    assert rc == 0, out + err
    assert "3001 robot states" in out


def test_a_sample_too_large_is_dropped_not_stored(tmp_path):
    """A 300 KiB event is over the bridge's 256 KiB bound on any sample: Cyclone drops it,
    the run goes on, and no event is taken."""
    dom = domain()
    big = tmp_path / "big.json"
    big.write_text('{"drop": "' + "x" * (300 * 1024) + '"}')
    inputs = subprocess.Popen(
        [PEER, "--domain", str(dom), "--after", "/rtlplan/decision", "--timeout", "120",
         "--publish", f"/rtlplan/events:String=@{big}"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    (brc, bout, berr), _ = bridged(tmp_path, WHITEBOARD, dom, robot_args=["--lockstep"],
                                   bridge_args=["--duration", "10"])
    assert inputs.wait(timeout=120) == 0, inputs.stderr.read()  # it was published
    assert brc == 0, bout + berr
    assert "events in" not in bout, bout


def test_a_pose_in_another_frame_is_refused(tmp_path):
    """The robot's pose in a frame the commands are not in would be read as the base's: the
    bridge stops before it moves anything, and says which frames."""
    dom = domain()
    robot = start(["sim-robot", WHITEBOARD, "--dds", "--lockstep", "--wait", "5",
                   "--set", "bridge.frame_id=world", *settings(dom)])
    bridge = start(["bridge", WHITEBOARD, "--report", tmp_path / "b", *settings(dom)])
    rc, out, err = finish(bridge, 120)
    finish(robot, 60)
    assert rc == 2, out + err
    assert "is in frame 'world', the bridge's commands in 'fr3_link0'" in err, err


def test_a_robot_at_another_rate_fails_robot_state(tmp_path):
    """A robot at 500 Hz: each state is 2 ms of its time and 1 ms of the loop's, so the
    run's deadlines would be judged on a clock not the robot's. The verdict says so."""
    dom = domain()
    robot = start(["sim-robot", WHITEBOARD, "--dds", "--rate", "500", *settings(dom)])
    bridge = start(["bridge", WHITEBOARD, "--duration", "3", "--report", tmp_path / "b",
                    *settings(dom, state_timeout=1)])
    rc, out, err = finish(bridge, 300)
    finish(robot, 60)
    assert rc == 3, out + err
    assert "FAILS robot state: the loop's clock" in out, out
    assert "the robot runs slower than 1 kHz" in out


def test_killing_the_robot_stops_the_commands(tmp_path):
    dom = domain()
    capture = tmp_path / "twist.jsonl"
    peer = subprocess.Popen([PEER, "--domain", str(dom), "--capture",
                             "/servo_node/delta_twist_cmds:TwistStamped", "--count", "1000000",
                             "--idle", "3", "--timeout", "300", "--out", capture],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # A lockstep robot (it cannot run ahead of a loaded bridge) and a 0.2 s timeout.
    robot = start(["sim-robot", WHITEBOARD, "--dds", "--lockstep", *settings(dom)])
    bridge = start(["bridge", WHITEBOARD, "--report", tmp_path / "bridge",
                    *settings(dom, state_timeout=0.2)])
    # Wait on a state: the bridge has answered 200 states (bounded: 300 s).
    for _ in range(3000):
        if capture.exists() and sum(1 for _ in open(capture)) >= 200:
            break
        if bridge.poll() is not None:
            break
        time.sleep(0.1)
    robot.send_signal(signal.SIGKILL)
    robot.wait(timeout=30)
    rc, out, err = finish(bridge, 120)
    peer_rc = peer.wait(timeout=60)
    assert rc == 3, out + err
    assert "FAILS robot state: lost: nothing on 'rt/franka_robot_state_broadcaster/current_pose' " \
        "for 200 ms" in out, out
    assert "some verdicts FAIL" in out
    assert "the robot's state stopped" in err, err
    assert "sent a zero twist and no command after it" in err
    assert "state_lost" not in out  # said on stderr, not in the summary
    samples = [json.loads(line) for line in open(capture)]
    assert peer_rc == 0 and len(samples) >= 200
    last = samples[-1]["cyclone"]["twist"]
    assert all(v == 0.0 for part in last.values() for v in part.values()), last
    # The zero twist answers the last state the robot sent: the same stamp as the command
    # before it (a command is never older than its state).
    assert samples[-1]["cyclone"]["header"]["stamp"] == samples[-2]["cyclone"]["header"]["stamp"]


def test_the_wire_decodes_as_ros2_and_inputs_reach_the_loop(tmp_path):
    dom = domain()
    capture = tmp_path / "wire.jsonl"
    ros_types = {"/servo_node/delta_twist_cmds": "TwistStamped",
                 "/franka_robot_state_broadcaster/current_pose": "PoseStamped",
                 "/joint_states": "JointState",
                 "/franka_robot_state_broadcaster/external_wrench_in_base_frame": "WrenchStamped",
                 "/rtlplan/decision": "String"}
    args = [PEER, "--domain", str(dom), "--count", "3", "--timeout", "120", "--out", capture]
    for topic, t in ros_types.items():
        args += ["--capture", f"{topic}:{t}"]
    peer = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # Inputs, once the loop runs: a stain as a point, an event as text, a malformed one,
    # and an observation.
    inputs = subprocess.Popen(
        [PEER, "--domain", str(dom), "--after", "/rtlplan/decision", "--timeout", "120",
         "--publish", "/rtlplan/events/stain:PointStamped=0.45,0.25,0.0",
         "--publish", '/rtlplan/events:String={"choose": "right"}',
         "--publish", '/rtlplan/events:String={"drop": "nothing_here"}',
         "--publish", "/rtlplan/observations/left:Bool=false"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    (brc, bout, berr), (rrc, rout, rerr) = bridged(
        tmp_path, WHITEBOARD, dom, robot_args=["--lockstep"],
        bridge_args=["--duration", "20"])
    assert peer.wait(timeout=120) == 0, peer.stderr.read()
    assert inputs.wait(timeout=120) == 0, inputs.stderr.read()
    assert brc == 0, bout + berr
    assert "1 observations, 2 events in, 1 refused" in bout, bout
    assert "nothing_here" in bout, bout
    # The scenario's own stain comes at 25 s: this one came over the wire.
    assert "stains removed on board: 1 of 1" in bout, bout
    check = subprocess.run(
        [NODE, WIRE / "decode.mjs", capture, "--expect", "TwistStamped=3", "--expect",
         "PoseStamped=3", "--expect", "JointState=3", "--expect", "WrenchStamped=3",
         "--expect", "String=3"], capture_output=True, text=True, timeout=120)
    assert check.returncode == 0, check.stdout + check.stderr
    assert "every field equal" in check.stdout


def test_the_dashboard_watches_a_bridged_run(tmp_path):
    """`bridge --serve 0`: the page's API answers while the robot paces the run; an event
    reaches the loop; pause and reset are refused (the robot's clock runs it)."""
    import re
    import threading
    import urllib.request

    dom = domain()
    robot = start(["sim-robot", WHITEBOARD, "--dds", "--rate", "1000", "--duration", "20",
                   *settings(dom)])
    bridge = start(["bridge", WHITEBOARD, "--duration", "20", "--serve", "0", "--report",
                    tmp_path / "bridge", *settings(dom)])
    lines, found = [], threading.Event()

    def read():
        for line in bridge.stdout:
            lines.append(line)
            if line.startswith("dashboard: "):
                found.set()

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    assert found.wait(120), "".join(lines) + bridge.stderr.read()
    url = re.search(r"http://127\.0\.0\.1:\d+/", "".join(lines)).group(0)
    info = json.loads(urllib.request.urlopen(url + "api/info", timeout=30).read())
    assert info["mode"] == "live" and info["watching"] is True
    page = urllib.request.urlopen(url, timeout=30).read().decode()
    token = re.search(r'name="rtlplan-token" content="([^"]+)"', page).group(1)

    def command(body):
        req = urllib.request.Request(url + "api/command", data=json.dumps(body).encode(),
                                     headers={"Content-Type": "application/json",
                                              "X-Rtlplan-Token": token}, method="POST")
        try:
            return urllib.request.urlopen(req, timeout=30).status
        except urllib.error.HTTPError as e:
            return e.code

    assert command({"type": "pause"}) == 409
    assert command({"type": "reset"}) == 409
    assert command({"type": "event", "event": {"stain": [0.45, 0.25]}}) == 200
    # A frame of the watched run (bounded wait on a state, not on the clock).
    for _ in range(300):
        history = json.loads(urllib.request.urlopen(url + "api/history", timeout=30).read())
        if len(history["samples"]) >= 3:
            break
        time.sleep(0.1)
    assert len(history["samples"]) >= 3
    rc, out, err = finish(bridge, 300)
    reader.join(timeout=30)
    finish(robot, 60)
    out = "".join(lines) + out
    # Paced by a free-running robot: on a loaded machine the loop may fall behind its clock,
    # which "robot state" says; every other verdict must hold.
    assert rc in (0, 3), out + err
    failing = [v for v in verdict_lines(out) if v.startswith("FAILS")]
    assert all(v.startswith("FAILS robot state: the loop's clock") for v in failing), out
    # The event reached the loop (whether the stain was wiped by the end depends on when).
    report = (tmp_path / "bridge" / "report.md").read_text()
    assert re.search(r"\| stain on board at \(0\.45, 0\.25\)[^|]*\| applied \|", report), report
