#pragma once
/// @file
/// A scenario: everything `rtlplan run` needs for one closed-loop episode.
///
///     name: whiteboard, Fig. 4
///     spec: whiteboard/whiteboard.yaml       # relative to this file
///     scene: whiteboard/scene.yaml           # the world around the robot (scene_file.h)
///     plant: kinematic                       # or mujoco
///     duration: 60                           # s
///     start: ready                           # or seven joint angles [q1, ..., q7]
///     motions:                               # the spec's motion names → model files
///       wipe_left: models/wipe_left.json
///       wipe_stain: {model: models/wipe_stain.json, at: stain}   # moved onto a target
///     press: 0.03                            # m/s into a surface while wiping on it
///     events:                                # the timeline, in the events' vocabulary
///       - {t: 0, choose: left}
///       - {t: 12, stain: [0.45, 0.25], radius: 0.03}
///       - {t: 30, drop: eraser}
///       - {t: 40, push: [0, 20, 0], duration: 0.3}
///     random: {seed: 1, stain: 2, drop: 1, push: 2, choose: 2, set: 1, enter: 1, dry: 1}
///     limits: {switch_rate: 6/s, dwell: 0.1 s, pushed_barriers: report, stuck: 1 s}
///
/// Events are decoded by runtime/events.h against the scene. Random events are drawn
/// from the seed at load time, of the kinds the scene's `random:` section
/// describes, at uniform times between 5 % and 75 % of the episode (so that each can
/// be dealt with before the end), so a scenario and a seed are one fixed schedule.
/// Every problem comes back as a Diagnostic with line and column.
/// Allocates: yes.  Throws: only std::bad_alloc.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rtlplan/control/panda.h"
#include "rtlplan/core/result.h"
#include "rtlplan/sim/world.h"
#include "rtlplan/yaml/yaml.h"

namespace rtlplan::runtime {

struct MotionBinding {
  std::string model;     ///< path of the model file (resolved against the scenario's folder)
  std::string anchor;    ///< named world target the motion is moved onto ("" = where learned)
  SourceLocation where;  ///< the binding in the scenario file
};

/// How many random events of each kind (the scene gives their parameters).
struct RandomEvents {
  static constexpr int kMaxCount = 1000;  ///< events of one kind, at most
  std::uint64_t seed = 1;
  int stain = 0, push = 0, choose = 0, drop = 0, set = 0, enter = 0, dry = 0, move = 0;
};

/// What a run's owner accepts beyond the spec: how the robot may switch behaviours
/// (the "switching" verdict) and whether the safety barriers are also judged while a
/// push drives the tool (`limits:` in a scenario; docs/scene-format.md §4).
struct RunLimits {
  /// At most this many behaviour switches in any 1 s window (chattering: a robot that
  /// switches back and forth many times a second).
  double switch_rate = 6.0;
  /// s: the shortest stay in a behaviour the robot then switched straight back from
  /// (A, B, A), where the stay in B did not end by B's own completion (a reach met or
  /// past its deadline) and no event the world took in it, or in the second before it,
  /// explains it.
  double dwell = 0.1;
  /// Barrier violations that began during a push or within kPushAftermath after it are
  /// the push's doing: reported apart, and they fail "safety barriers" only when this is
  /// set.
  bool judge_pushed = false;
  /// s: a reach that comes no closer (by 1 mm) for this long while farther than 2 ε from
  /// its target is reported stuck, with the barrier that holds it.
  double stuck_after = 1.0;
  static constexpr double kPushAftermath = 0.5;  ///< s
};

/// How `rtlplan bridge` and `rtlplan sim-robot --dds` meet a robot over DDS as ROS 2
/// does (`bridge:` in a scenario; docs/bridge.md). Topic names are ROS names (the DDS
/// topic is "rt" + the name); the defaults fit a Franka ROS 2 stack with MoveIt Servo.
struct BridgeSettings {
  enum class Command : std::uint8_t { kTwist, kPose };
  static constexpr int kMaxDomain = 232;         ///< DDS's highest domain id for UDP
  static constexpr std::size_t kMaxTopic = 200;  ///< bytes of a topic name
  std::optional<int> domain;                     ///< none: ROS_DOMAIN_ID, else 0
  bool localhost = true;                         ///< discovery: localhost (else network)
  double state_timeout = 0.05;                   ///< s without robot state: zero twist, stop
  double startup_timeout = 10.0;                 ///< s to wait for the robot's first state
  Command command = Command::kTwist;             ///< twist (MoveIt Servo) or a target pose
  std::string pose_topic = "/franka_robot_state_broadcaster/current_pose";
  std::string joints_topic = "/joint_states";  ///< "" : no joint states read
  std::string wrench_topic =                   ///< "" : no contact force read
      "/franka_robot_state_broadcaster/external_wrench_in_base_frame";
  std::string twist_topic = "/servo_node/delta_twist_cmds";
  std::string target_pose_topic = "/target_pose";
  std::string observations = "/rtlplan/observations";  ///< <ns>/<observation>: std_msgs/Bool
  std::string events = "/rtlplan/events";  ///< <ns>: String events; <ns>/<target>: a point
  std::string status = "/rtlplan";         ///< <ns>/behaviour, decision, verdicts: JSON
  bool state_reliable = false;             ///< Franka's broadcasters publish best effort
  bool command_reliable = true;
  /// franka_ros2 2.x (the FR3) names; a Panda on franka_ros2 0.1.x: panda_link0, panda_joint.
  std::string frame_id = "fr3_link0";      ///< the commands' frame (the robot's base)
  std::string joint_prefix = "fr3_joint";  ///< joint i is <prefix>i
  SourceLocation where;                    ///< the `bridge:` section
};

/// Bounds (each checked with a located error): duration in (0, 3600] s, at most
/// 10,000 scripted events and 1,000 random events of each kind, event times within
/// the episode, the start pose within the Panda's joint limits, `press` in [0, 0.2]
/// m/s; the events' own bounds are in events.h.
struct Scenario {
  static constexpr double kMaxDuration = 3600.0;
  static constexpr std::size_t kMaxEvents = 10000;
  std::string source;                                   ///< the scenario file
  SourceLocation spec_where, scene_where, plant_where;  ///< where the file says them
  std::string name;
  std::string spec;        ///< resolved path
  std::string scene_path;  ///< resolved path
  sim::Scene scene;        ///< loaded from scene_path
  std::string plant = "kinematic";
  double duration = 60.0;
  control::Joint7 start = control::PandaReadyPose();
  std::map<std::string, MotionBinding> motions;
  double press = 0.03;                    ///< m/s
  std::vector<sim::WorldEvent> scripted;  ///< the timeline as written
  RandomEvents random;
  std::vector<sim::WorldEvent> events;  ///< scripted and random, sorted by time
  RunLimits limits;
  BridgeSettings bridge;
  /// Values set from outside the files (`rtlplan run --set`, a sweep), for the scenario,
  /// its scene and its spec (the spec's are applied when the runner loads it).
  std::vector<yaml::YamlOverride> overrides;
};

/// A scenario from YAML text (or a file), with `overrides` applied to it, its scene and
/// (through Runner::Create) its spec; at most yaml::YamlOverride::kMaxCount of them.
Result<Scenario> LoadScenario(std::string_view yaml, const std::string& path,
                              const std::vector<yaml::YamlOverride>& overrides = {});
Result<Scenario> LoadScenarioFile(const std::string& path,
                                  const std::vector<yaml::YamlOverride>& overrides = {});

/// A scenario file with overrides given as text ("[scene:|spec:]KEY.PATH=VALUE", as
/// `rtlplan run --set` takes them): a malformed one is an error placed in its own text.
Result<Scenario> LoadScenarioSetting(const std::string& path, const std::vector<std::string>& set);

/// Rebuilds `events` from `scripted` and a fresh draw of `random` (after changing
/// the seed or the duration).
void DrawEvents(Scenario& scenario);

/// Draws the random events of `random` over `duration`, of the kinds and with the
/// parameters of `scene.random` (sorted by time).
std::vector<sim::WorldEvent> DrawRandomEvents(const RandomEvents& random, const sim::Scene& scene,
                                              double duration);

}  // namespace rtlplan::runtime
