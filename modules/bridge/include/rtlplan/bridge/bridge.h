#pragma once
/// @file
/// rtlplan on a robot over DDS, as a ROS 2 peer (docs/bridge.md): ROS 2's middleware
/// names, types and QoS on Cyclone DDS, without ROS 2 installed.
///
/// `RunBridge` runs the task planner, the motion planner and the output stage of a
/// scenario against a robot that is another DDS participant: each tick waits for the
/// robot's next pose (geometry_msgs/PoseStamped; joint states and the external wrench
/// when named), runs the loop on it and answers with a command stamped with that
/// state's stamp (geometry_msgs/TwistStamped, or a target PoseStamped), so a command is
/// never older than its state. Observations (std_msgs/Bool under the scenario's
/// namespace) override the world's from their first sample; events arrive as
/// std_msgs/String (the scenario files' vocabulary, as JSON) or, for a stain or a
/// target, as geometry_msgs/PointStamped. The behaviour, each decision and the verdicts
/// go out as std_msgs/String JSON. No state for `state_timeout`: one zero twist (or the
/// measured pose), no command after it, and the run ends with the cause.
///
/// `RunSimRobot` is the other side, for tests and demos: the scenario's plant
/// (kinematic or MuJoCo) and its world's pushes behind the same topics.
///
/// Every participant is made from BridgeSettings: the domain (ROS_DOMAIN_ID's rule) and
/// localhost discovery (multicast off, 127.0.0.1 the only peer) or the network's.
/// Allocates: at setup; in the loop, only inside Cyclone DDS (one serialised sample per
/// write, as every DDS program).  Throws: no (problems are diagnostics or the result).
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "rtlplan/core/result.h"
#include "rtlplan/runtime/runner.h"
#include "rtlplan/runtime/scenario.h"

namespace rtlplan::bridge {

/// Whether this build has the bridge (Cyclone DDS was found at configure time).
bool Available() noexcept;

/// The DDS topic of a ROS topic name: "rt" + the name ("/joint_states" → "rt/joint_states").
std::string DdsTopic(const std::string& ros_name);

/// The DDS type name of a ROS message type: "geometry_msgs/msg/TwistStamped" →
/// "geometry_msgs::msg::dds_::TwistStamped_".
std::string DdsTypeName(const std::string& ros_type);

/// The domain id a participant of these settings joins: the scenario's, else
/// ROS_DOMAIN_ID (0..232), else 0; an unusable ROS_DOMAIN_ID is an error.
Result<int> DomainId(const runtime::BridgeSettings& settings);

/// One topic of a bridged run, as a ROS 2 node sees it (`rtlplan bridge --topics`).
struct Endpoint {
  std::string ros_topic, dds_topic;  ///< "/joint_states", "rt/joint_states"
  std::string ros_type,
      dds_type;  ///< "sensor_msgs/msg/JointState", "sensor_msgs::msg::dds_::JointState_"
  bool rtlplan_writes = false;  ///< else rtlplan reads it
  bool reliable = false;
  int depth = 1;  ///< KEEP_LAST
  std::string what;
};

/// Every topic the bridge reads or writes for `scenario` whose spec observes
/// `observations`, in one order: the robot's state, the commands, the observations, the
/// events, the status. The bridge makes its readers and writers from the same rules.
std::vector<Endpoint> Endpoints(const runtime::Scenario& scenario,
                                const std::vector<std::string>& observations);

/// Percentiles of a latency, µs.
struct Latency {
  double p50_us = 0, p99_us = 0, max_us = 0;
  long count = 0;
};

struct BridgeOptions {
  double duration = 0;  ///< s; 0: the scenario's
  double log_every = 0.01;
  /// Set from another thread to end the run early (it ends as a run cut short).
  const std::atomic<bool>* stop = nullptr;
  /// Called once the robot answered, before the first tick, with the loaded task.
  std::function<void(const runtime::Runner&)> on_start;
  /// Called from the ticking thread after each tick (the dashboard watches through it).
  std::function<void(runtime::Session&)> on_tick;
  /// Called after the last tick, before the session goes.
  std::function<void()> on_end;
};

/// What crossed the wire in a bridged run.
struct BridgeStats {
  int domain = 0;
  long states = 0;    ///< robot states that started a tick
  long repeats = 0;   ///< a state the robot sent again (its command answered again)
  long commands = 0;  ///< commands written
  long observations = 0, events = 0, events_refused = 0;
  /// From the state's source timestamp (its writer's clock) to the command's write.
  Latency state_to_command;
  bool state_lost = false;   ///< the state stopped, or nothing read the commands any more
  bool interrupted = false;  ///< BridgeOptions::stop ended the run
  std::string lost_why;      ///< why, in a sentence ("nothing on 'rt/…' for 50 ms after …")
  double lost_at = 0;        ///< s of the run, when the last state came
  std::string lost;          ///< the located message when the state was lost
  std::vector<std::string> refused;  ///< why events were refused (the first 16)
};

struct BridgeRun {
  runtime::RunResult result;
  BridgeStats stats;
  /// Every verdict holds, "robot state" among them (the robot's state never went missing).
  bool ok() const { return result.all_hold(); }
};

/// Runs `scenario` against the robot on the wire (bridge: settings in the scenario).
/// Failure: setup problems (DDS, no robot state within startup_timeout), as diagnostics.
Result<BridgeRun> RunBridge(const runtime::Scenario& scenario, const BridgeOptions& options = {});

struct SimRobotOptions {
  /// Step only when the command for the last state came (bounded by `idle`): the loop is
  /// deterministic whatever the machine's load. Off: free-running at `rate`.
  bool lockstep = false;
  double rate = 1000.0;           ///< Hz of the free-running plant, in [10, 5000]
  double wait_for_bridge = 30.0;  ///< s for the first command, then give up
  double idle = 2.0;              ///< s without a command after the first: stop
  /// s of robot time, counted from the first command; 0: twice the scenario's + 2 idle +
  /// 1 s (a bridge that falls behind is judged by its "robot state" verdict, not cut off).
  double duration = 0;
  /// A command older than this (robot time since the state it answers) is not obeyed:
  /// the robot holds still (free-running only), s.
  double command_timeout = 0.05;
  const std::atomic<bool>* stop = nullptr;
};

struct SimRobotStats {
  long steps = 0, commands = 0, stale_commands = 0, resent_states = 0;
  /// From the state's write to the command for it (free-running: the command that came
  /// next), µs: the whole loop as the robot sees it.
  Latency round_trip;
  double ended_at = 0;  ///< s of robot time
  std::string ended;    ///< why it stopped
};

/// The scenario's plant and world behind the bridge's topics.
Result<SimRobotStats> RunSimRobot(const runtime::Scenario& scenario,
                                  const SimRobotOptions& options = {});

/// One line for people: "state→command p50 84 µs, p99 212 µs over 60000 ticks".
std::string Describe(const BridgeStats& stats);
std::string Describe(const SimRobotStats& stats);

}  // namespace rtlplan::bridge
