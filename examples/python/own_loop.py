"""Bring your own loop: the planner and the motion planner driven from Python.

The shape a ROS 2 node takes: every planner period (5 ms, 200 Hz) the node reads the
robot's state, computes the observations from its own sensors, hands them to the
planner, and lets the motion planner and the plant run five 1 kHz steps. Here the
"sensors" are a thermometer model of the pan (heated by a burner that is switched
on and off) and a camera that reports a spill on the counter; the plant is the
built-in kinematic Panda.

    PYTHONPATH=build/release/python python3 examples/python/own_loop.py
"""
import pathlib
import sys


import rtlplan

HERE = pathlib.Path(__file__).resolve().parent
PERIOD_TICKS = 5  # 1 ms loop ticks per planner tick


class Thermometer:
    """The pan's temperature, °C: first order towards 200 °C with the burner on,
    towards 20 °C with it off (time constant 4 s)."""

    def __init__(self, burner):
        self.burner = burner  # t -> bool
        self.celsius = 20.0

    def read(self, t, dt):
        goal = 200.0 if self.burner(t) else 20.0
        self.celsius += (goal - self.celsius) * dt / 4.0
        return self.celsius


def burner(t):
    """On from 3 s to 18 s and from 28 s on."""
    return 3.0 <= t < 18.0 or t >= 28.0


class Camera:
    """Sees one spill at a known place, once, at `at` seconds."""

    def __init__(self, at, where):
        self.at, self.where, self.seen = at, where, False

    def spill(self, t):
        if not self.seen and t >= self.at:
            self.seen = True
            return {"stain": list(self.where), "radius": 0.025}
        return None


def perceive(thermometer, t, dt):
    """The observations this node owns: the pan is hot above 60 °C."""
    return {"hot": bool(thermometer.read(t, dt) > 60.0)}


def main(seconds=40.0, scenario=HERE / "kitchen_own_loop.yaml"):
    session = rtlplan.Scenario.load(str(scenario)).session(duration=seconds)
    thermometer = Thermometer(burner)
    camera = Camera(at=10.0, where=(0.40, 0.30))
    hot = []  # (t, what the node told the planner)
    dt = PERIOD_TICKS * 1e-3
    while not session.finished:
        state = session.state()
        t = state["t"]
        for name, value in perceive(thermometer, t, dt).items():
            session.observe(name, value)
            hot.append((t, value))
        event = camera.spill(t)
        if event is not None:
            session.event(event)
        session.tick(PERIOD_TICKS)
    return session.finish(), hot


if __name__ == "__main__":
    result, _ = main()
    for name, v in result.verdicts.items():
        print(f"  {'ok    ' if v['holds'] else 'FAILS '}{name}: {v['detail']}")
    print("behaviours:", " -> ".join(str(b) for _, b in result.switches))
    sys.exit(0 if result.all_hold else 3)
