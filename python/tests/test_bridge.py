"""rtlplan.bridge and rtlplan.sim_robot from Python (docs/bridge.md): a robot thread and the
bridge in one process, on loopback DDS in a domain of the test's own, in lockstep: the run
is rtlplan.run's; and the topics a ROS 2 node meets."""
import os
import pathlib
import threading

import pytest

import rtlplan

ROOT = pathlib.Path(os.environ.get("RTLPLAN_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
WHITEBOARD = ROOT / "examples/whiteboard.yaml"
DOMAIN = 1 + (os.getpid() * 11) % 230

pytestmark = pytest.mark.skipif(not hasattr(rtlplan, "bridge"), reason="built without DDS")


def test_a_bridged_run_from_python_is_the_run():
    overrides = {"bridge.domain": DOMAIN}
    robot = {}
    t = threading.Thread(target=lambda: robot.update(rtlplan.sim_robot(
        WHITEBOARD, lockstep=True, idle=1.0, overrides=overrides, duration=12)))
    t.start()
    result, stats = rtlplan.bridge(WHITEBOARD, duration=10, overrides=overrides)
    t.join(timeout=120)
    direct = rtlplan.run(WHITEBOARD, duration=10)
    assert stats["states"] == 10001 and not stats["state_lost"] and stats["lost"] is None
    assert stats["state_to_command"]["count"] == stats["commands"]
    judged = {k: v["holds"] for k, v in result.verdicts.items()}
    assert judged.pop("robot state") is True  # one verdict more: the state kept coming
    assert judged == {k: v["holds"] for k, v in direct.verdicts.items()}
    assert abs(result.log["x"] - direct.log["x"]).max() < 1e-9
    assert robot["commands"] >= 10001 and "bridge stopped" in robot["ended"]


def test_the_topics_a_ros2_node_meets():
    topics = {t["ros_topic"]: t for t in rtlplan.bridge_topics(WHITEBOARD)}
    twist = topics["/servo_node/delta_twist_cmds"]
    assert twist["direction"] == "out" and twist["ros_type"] == "geometry_msgs/msg/TwistStamped"
    assert twist["dds_topic"] == "rt/servo_node/delta_twist_cmds"
    assert twist["dds_type"] == "geometry_msgs::msg::dds_::TwistStamped_"
    pose = topics["/franka_robot_state_broadcaster/current_pose"]
    assert pose["direction"] == "in" and pose["reliability"] == "best_effort"
    assert topics["/rtlplan/observations/left"]["ros_type"] == "std_msgs/msg/Bool"
    moved = rtlplan.bridge_topics(WHITEBOARD, overrides={"bridge.topics.twist": "/cmd_vel"})
    assert any(t["ros_topic"] == "/cmd_vel" for t in moved)


def test_no_robot_is_an_error_that_says_where_to_look():
    with pytest.raises(rtlplan.Error, match="no robot state on 'rt/franka_robot_state"):
        rtlplan.bridge(WHITEBOARD, overrides={"bridge.domain": (DOMAIN + 1) % 230,
                                              "bridge.startup_timeout": 0.2})
