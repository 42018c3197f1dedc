// The bridge in one process: names as ROS 2 makes them, the scenario's bridge: section
// (defaults and located mistakes), and a robot and a bridge on loopback DDS in lockstep,
// which must give Runner::Run's verdicts and log.
#include "rtlplan/bridge/bridge.h"

#include <gtest/gtest.h>

#include <unistd.h>
#include <thread>

#include "rtlplan/runtime/runner.h"
#include "rtlplan/runtime/scenario.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::bridge {
namespace {

TEST(Bridge, NamesTopicsAndTypesAsRos2Does) {
  EXPECT_EQ(DdsTopic("/joint_states"), "rt/joint_states");
  EXPECT_EQ(DdsTopic("/servo_node/delta_twist_cmds"), "rt/servo_node/delta_twist_cmds");
  EXPECT_EQ(DdsTypeName("geometry_msgs/msg/TwistStamped"),
            "geometry_msgs::msg::dds_::TwistStamped_");
  EXPECT_EQ(DdsTypeName("std_msgs/msg/Bool"), "std_msgs::msg::dds_::Bool_");
}

runtime::Scenario Load(const std::string& extra, std::vector<Diagnostic>* problems = nullptr) {
  const std::string path = (testing::SourceDir() / "examples/whiteboard.yaml").string();
  auto r = runtime::LoadScenarioSetting(path, {});
  EXPECT_TRUE(r.ok());
  runtime::Scenario sc = r.value();
  if (!extra.empty()) {
    auto again = runtime::LoadScenarioSetting(path, {extra});
    if (problems) *problems = again.diagnostics();
    if (again.ok()) sc = again.value();
  }
  return sc;
}

TEST(Bridge, DefaultsFitAFrankaStackWithMoveItServo) {
  const runtime::BridgeSettings b = Load("").bridge;
  EXPECT_TRUE(b.localhost);
  EXPECT_FALSE(b.domain.has_value());
  EXPECT_DOUBLE_EQ(b.state_timeout, 0.05);
  EXPECT_EQ(b.pose_topic, "/franka_robot_state_broadcaster/current_pose");
  EXPECT_EQ(b.twist_topic, "/servo_node/delta_twist_cmds");
  EXPECT_FALSE(b.state_reliable);  // the broadcasters publish best effort
  EXPECT_EQ(b.command, runtime::BridgeSettings::Command::kTwist);
}

TEST(Bridge, SectionMistakesAreLocated) {
  const struct {
    const char* set;
    const char* says;
  } cases[] = {
      {"bridge.domain=233", "'domain'"},
      {"bridge.discovery=multicast", "'discovery' is localhost"},
      {"bridge.state_timeout=0", "'state_timeout'"},
      {"bridge.command=joints", "'command' is twist"},
      {"bridge.topics.twist=servo/cmd", "absolute ROS name"},
      {"bridge.topics.twist=/a//b", "empty token"},
      {"bridge.topics.pose=~/current_pose", "absolute ROS name"},
      {"bridge.topics.pose=/robot/~pose", "holds '~'"},
      {"bridge.topics.pose=/robot/1pose", "starts with a digit"},
      {"bridge.qos.state=fast", "reliable or best_effort"},
      {"bridge.topic.pose=/x", "topics"},  // a misspelt key: did you mean
  };
  for (const auto& c : cases) {
    std::vector<Diagnostic> problems;
    Load(c.set, &problems);
    std::string all;
    for (const Diagnostic& d : problems) all += d.message + "\n";
    EXPECT_NE(all.find(c.says), std::string::npos) << c.set << ":\n" << all;
    ASSERT_FALSE(problems.empty()) << c.set;
    EXPECT_GT(problems[0].location.line, 0) << c.set;
  }
}

TEST(Bridge, AnUnusableRosDomainIdIsAnError) {
  runtime::BridgeSettings b;
  ::setenv("ROS_DOMAIN_ID", "abc", 1);
  EXPECT_FALSE(DomainId(b).ok());
  ::setenv("ROS_DOMAIN_ID", "7", 1);
  EXPECT_EQ(DomainId(b).value(), 7);
  b.domain = 3;
  EXPECT_EQ(DomainId(b).value(), 3);  // the scenario's wins
  ::unsetenv("ROS_DOMAIN_ID");
}

// A robot thread and the bridge, one process, one domain: lockstep reproduces the run.
TEST(Bridge, InLockstepABridgedRunIsTheRun) {
  const int domain = 1 + static_cast<int>((::getpid() * 17) % 230);
  runtime::Scenario sc = Load("bridge.domain=" + std::to_string(domain));
  sc.duration = 8;
  sc.bridge.state_timeout = 5;  // a loaded machine may pause a thread longer than 50 ms
  runtime::DrawEvents(sc);
  auto runner = runtime::Runner::Create(sc);
  ASSERT_TRUE(runner.ok());
  const runtime::RunResult direct = runner.value()->Run();
  SimRobotOptions ro;
  ro.lockstep = true;
  ro.idle = 1.0;
  Result<SimRobotStats> robot = Result<SimRobotStats>::Failure({});
  std::thread t([&] { robot = RunSimRobot(sc, ro); });
  Result<BridgeRun> bridged = RunBridge(sc);
  t.join();
  ASSERT_TRUE(bridged.ok());
  ASSERT_TRUE(robot.ok());
  const runtime::RunResult& r = bridged.value().result;
  EXPECT_EQ(r.plant, "dds");
  EXPECT_FALSE(bridged.value().stats.state_lost);
  EXPECT_EQ(bridged.value().stats.states, 8001);
  ASSERT_EQ(r.log.size(), direct.log.size());
  double worst = 0;
  for (std::size_t i = 0; i < r.log.size(); ++i) {
    worst = std::max(worst, (r.log[i].x - direct.log[i].x).norm());
    EXPECT_EQ(r.log[i].behaviour, direct.log[i].behaviour) << i;
  }
  // The pose crosses the wire as a quaternion: a few ulps of the rotation, no more.
  EXPECT_LT(worst, 1e-9);
  const auto a = r.Verdicts(), b = direct.Verdicts();
  // The run's verdicts, and "robot state" last.
  ASSERT_EQ(a.size(), b.size() + 1);
  EXPECT_EQ(a.back().name, "robot state");
  EXPECT_TRUE(a.back().holds) << a.back().detail;
  EXPECT_GT(*a.back().margin, 0.0);
  for (std::size_t i = 0; i < b.size(); ++i) {
    EXPECT_EQ(a[i].name, b[i].name);
    EXPECT_EQ(a[i].holds, b[i].holds) << a[i].name;
  }
}

TEST(Bridge, NoRobotIsALocatedErrorAfterTheStartupTimeout) {
  const int domain = 1 + static_cast<int>((::getpid() * 17 + 5) % 230);
  runtime::Scenario sc = Load("bridge.domain=" + std::to_string(domain));
  sc.bridge.startup_timeout = 0.2;
  Result<BridgeRun> bridged = RunBridge(sc);
  ASSERT_FALSE(bridged.ok());
  std::string all;
  for (const Diagnostic& d : bridged.diagnostics()) all += d.message;
  EXPECT_NE(all.find("no robot state on 'rt/franka_robot_state_broadcaster/current_pose'"),
            std::string::npos)
      << all;
}

// The robot stops answering: the bridge ends the run, says so, and sent a zero twist.
TEST(Bridge, ARobotThatStopsEndsTheRunWithTheCause) {
  const int domain = 1 + static_cast<int>((::getpid() * 17 + 9) % 230);
  runtime::Scenario sc = Load("bridge.domain=" + std::to_string(domain));
  std::atomic<bool> stop{false};
  SimRobotOptions ro;
  ro.lockstep = true;
  ro.stop = &stop;
  Result<SimRobotStats> robot = Result<SimRobotStats>::Failure({});
  std::thread t([&] { robot = RunSimRobot(sc, ro); });
  BridgeOptions bo;
  long ticks = 0;
  bo.on_tick = [&](runtime::Session&) {
    if (++ticks == 300) stop = true;  // the robot goes after 300 ticks
  };
  Result<BridgeRun> bridged = RunBridge(sc, bo);
  t.join();
  ASSERT_TRUE(bridged.ok());
  const BridgeStats& st = bridged.value().stats;
  EXPECT_TRUE(st.state_lost);
  EXPECT_FALSE(bridged.value().ok());
  const runtime::Verdict last = bridged.value().result.Verdicts().back();
  EXPECT_EQ(last.name, "robot state");
  EXPECT_FALSE(last.holds);
  EXPECT_LT(*last.margin, 0.0);
  EXPECT_FALSE(bridged.value().result.all_hold());
  EXPECT_LT(st.lost_at, 1.0);
  EXPECT_NE(st.lost.find("sent a zero twist and no command after it"), std::string::npos)
      << st.lost;
}

}  // namespace
}  // namespace rtlplan::bridge
