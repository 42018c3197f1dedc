// `rtlplan sim-robot --dds`: the scenario's plant and its world behind the bridge's
// topics, as a robot and its state broadcasters would be.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <thread>

#include "rtlplan/bridge/bridge.h"
#include "rtlplan/runtime/recorder.h"
#include "rtlplan/sim/kinematic_sim.h"
#include "rtlplan/sim/mujoco_sim.h"
#include "rtlplan/sim/scene_world.h"
#include "wire.h"

namespace rtlplan::bridge {

namespace {

using Clock = std::chrono::steady_clock;

// Lockstep: the state is sent again when no command for it came within this.
constexpr auto kResend = std::chrono::milliseconds(20);
// A target pose is followed at most this fast (m/s, rad/s).
constexpr double kMaxFollowSpeed = 2.0, kMaxFollowTurn = 3.0;

class Robot {
 public:
  Robot(Wire& wire, const runtime::Scenario& sc, const SimRobotOptions& o)
      : wire_(wire), sc_(sc), s_(sc.bridge), o_(o), latency_(1 << 20) {}
  ~Robot() {
    pose_.value.header.frame_id = nullptr;
    joints_.value.header.frame_id = nullptr;
    wrench_.value.header.frame_id = nullptr;
    joints_.value.name._buffer = nullptr;
    joints_.value.name._length = 0;
    joints_.value.position._buffer = nullptr;
    joints_.value.velocity._buffer = nullptr;
    joints_.value.effort._buffer = nullptr;
  }

  bool Open(std::string& error) {
    world_ = sim::MakeSceneWorld(sc_.scene);
    if (sc_.plant == "mujoco") {
      if (!sim::MujocoAvailable()) {
        error = "plant 'mujoco' is not available in this build";
        return false;
      }
      plant_ = std::make_unique<sim::MujocoSim>(*world_);
    } else {
      plant_ = std::make_unique<sim::KinematicSim>();
    }
    plant_->Reset(sc_.start);
    plant_->SetSurfaces(world_->Surfaces());
    pose_writer_ = Entity(wire_.Writer(s_.pose_topic, geometry_msgs_msg_dds__PoseStamped__desc,
                                       s_.state_reliable, 1, error));
    if (!pose_writer_.ok()) return false;
    if (!s_.joints_topic.empty()) {
      joints_writer_ = Entity(wire_.Writer(s_.joints_topic, sensor_msgs_msg_dds__JointState__desc,
                                           s_.state_reliable, 1, error));
      if (!joints_writer_.ok()) return false;
    }
    if (!s_.wrench_topic.empty()) {
      wrench_writer_ =
          Entity(wire_.Writer(s_.wrench_topic, geometry_msgs_msg_dds__WrenchStamped__desc,
                              s_.state_reliable, 1, error));
      if (!wrench_writer_.ok()) return false;
    }
    twist_ = s_.command == runtime::BridgeSettings::Command::kTwist;
    command_reader_ =
        Entity(twist_ ? wire_.Reader(s_.twist_topic, geometry_msgs_msg_dds__TwistStamped__desc,
                                     s_.command_reliable, 10, error)
                      : wire_.Reader(s_.target_pose_topic, geometry_msgs_msg_dds__PoseStamped__desc,
                                     s_.command_reliable, 10, error));
    if (!command_reader_.ok()) return false;
    waitset_ = Entity(dds_create_waitset(wire_.participant()));
    const dds_entity_t cond = dds_create_readcondition(command_reader_.get(), DDS_ANY_STATE);
    if (!waitset_.ok() || cond < 0 || dds_waitset_attach(waitset_.get(), cond, 0) < 0) {
      error = "cannot wait for commands";
      return false;
    }
    // The joint state's names and arrays live here; Cyclone only reads them.
    for (int i = 0; i < 7; ++i) {
      std::snprintf(joint_names_[i], sizeof joint_names_[i], "%s%d", s_.joint_prefix.c_str(),
                    i + 1);
      joint_name_ptrs_[i] = joint_names_[i];
    }
    std::snprintf(frame_, sizeof frame_, "%s", s_.frame_id.c_str());
    pose_.value.header.frame_id = frame_;
    joints_.value.header.frame_id = frame_;
    wrench_.value.header.frame_id = frame_;
    JointState& j = joints_.value;
    j.name = {7, 7, joint_name_ptrs_, false};
    j.position = {7, 7, position_, false};
    j.velocity = {7, 7, velocity_, false};
    j.effort = {0, 0, nullptr, false};
    return true;
  }

  SimRobotStats Run() {
    const double duration =
        o_.duration > 0 ? o_.duration : 2.0 * sc_.duration + 2.0 * o_.idle + 1.0;
    const double dt = o_.lockstep ? runtime::kLoopPeriod : 1.0 / o_.rate;
    const long steps = std::lround(duration / dt);
    SimRobotStats st;
    const auto start = Clock::now();
    auto next = start;
    auto last_command = start;
    bool commanded = false;
    for (long k = 0; k < steps; ++k) {
      if (o_.stop != nullptr && o_.stop->load()) {
        st.ended = "stopped";
        break;
      }
      const double t = static_cast<double>(k) * dt;
      stamp_ = ToStamp(t);
      Publish();
      if (o_.lockstep) {
        // Wait for the command that answers this state; send the state again now and then.
        const auto limit = commanded ? std::chrono::duration<double>(o_.idle)
                                     : std::chrono::duration<double>(o_.wait_for_bridge);
        auto resend = Clock::now() + kResend;
        bool answered = false;
        while (!answered) {
          const auto now = Clock::now();
          if (now - last_command >= limit) break;
          if (o_.stop != nullptr && o_.stop->load()) break;
          if (now >= resend) {
            Publish();
            ++st.resent_states;
            resend = now + kResend;
          }
          const auto wait =
              std::min(resend, last_command + std::chrono::duration_cast<Clock::duration>(limit)) -
              now;
          dds_waitset_wait(
              waitset_.get(), nullptr, 0,
              std::max<std::int64_t>(
                  std::chrono::duration_cast<std::chrono::nanoseconds>(wait).count(), 0));
          answered = TakeCommands(st, true);
        }
        if (!answered) {
          st.ended = o_.stop != nullptr && o_.stop->load() ? "stopped"
                     : commanded ? "no command for " + Seconds(o_.idle) + ": the bridge stopped"
                                 : "no command within " + Seconds(o_.wait_for_bridge) +
                                       ": is the bridge running, in the same domain?";
          break;
        }
        commanded = true;
        last_command = Clock::now();
      } else {
        next += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(dt));
        std::this_thread::sleep_until(next);
        if (TakeCommands(st, false)) {
          commanded = true;
          last_command = Clock::now();
        }
        // Until the first command the robot stands where it is, its clock too: the
        // bridge may take seconds to start, and the run's time is the robot's.
        if (!commanded) {
          --k;
          if (Clock::now() - start >= std::chrono::duration<double>(o_.wait_for_bridge)) {
            st.ended = "no command within " + Seconds(o_.wait_for_bridge) +
                       ": is the bridge running, in the same domain?";
            break;
          }
          continue;
        }
        if (commanded && Clock::now() - last_command >= std::chrono::duration<double>(o_.idle)) {
          st.ended = "no command for " + Seconds(o_.idle) + ": the bridge stopped";
          break;
        }
        // A command older than command_timeout of robot time: hold still.
        if (FromStamp(command_stamp_) < t - o_.command_timeout) {
          v_.setZero();
          w_.setZero();
        }
      }
      Step(t, dt);
      ++st.steps;
      st.ended_at = t + dt;
    }
    if (st.ended.empty()) st.ended = "ran its " + Seconds(duration);
    st.round_trip = Summarise(latency_);
    return st;
  }

 private:
  static std::string Seconds(double s) {
    std::ostringstream o;
    o << s << " s";
    return o.str();
  }

  // Commands: the newest; in lockstep, true once the one for the state sent came.
  bool TakeCommands(SimRobotStats& st, bool lockstep) {
    bool got = false;
    void* samples[1] = {twist_ ? static_cast<void*>(&twist_in_.value)
                               : static_cast<void*>(&pose_in_.value)};
    dds_sample_info_t info[1];
    while (dds_take(command_reader_.get(), samples, info, 1, 1) > 0) {
      if (!info[0].valid_data) continue;
      const Stamp stamp = twist_ ? twist_in_.value.header.stamp : pose_in_.value.header.stamp;
      const double when = FromStamp(stamp);
      // A command answers a state the robot sent: one for an older state is stale.
      if (when + 1e-9 < FromStamp(command_stamp_) || (lockstep && !(stamp == stamp_))) {
        ++st.stale_commands;
        continue;
      }
      if (!Read()) {
        ++st.stale_commands;
        continue;
      }
      command_stamp_ = stamp;
      ++st.commands;
      if (stamp == stamp_) latency_.Add(static_cast<double>(NowNs() - sent_ns_) * 1e-3);
      got = true;
    }
    return got;
  }

  // The command as velocities: a twist as it is; a target pose followed at once (at most
  // kMaxFollowSpeed), as a stiff impedance controller would.
  bool Read() {
    if (twist_) {
      const auto& l = twist_in_.value.twist.linear;
      const auto& a = twist_in_.value.twist.angular;
      const Vec3 v(l.x, l.y, l.z), w(a.x, a.y, a.z);
      if (!v.allFinite() || !w.allFinite()) return false;
      v_ = v.norm() > 10.0 ? Vec3(v.normalized() * 10.0) : v;
      w_ = w.norm() > 10.0 ? Vec3(w.normalized() * 10.0) : w;
      return true;
    }
    const auto& p = pose_in_.value.pose;
    const Vec3 target(p.position.x, p.position.y, p.position.z);
    if (!target.allFinite()) return false;
    const sim::PlantState& s = plant_->state();
    Vec3 v = (target - s.x) / runtime::kLoopPeriod;
    if (v.norm() > kMaxFollowSpeed) v = v.normalized() * kMaxFollowSpeed;
    const Eigen::AngleAxisd turn(FromQuaternion(p.orientation) * s.rotation.transpose());
    Vec3 w = turn.axis() * turn.angle() / runtime::kLoopPeriod;
    if (!w.allFinite()) w.setZero();
    if (w.norm() > kMaxFollowTurn) w = w.normalized() * kMaxFollowTurn;
    v_ = v;
    w_ = w;
    return true;
  }

  void Step(double t, double dt) {
    while (next_event_ < sc_.events.size() && sc_.events[next_event_].t <= t + 1e-12)
      world_->Apply(sc_.events[next_event_++]);
    sim::PlantCommand c;
    c.x_ref_dot = v_;
    c.omega_ref = w_;
    c.push_force = world_->PushForce(t);
    plant_->Step(c, dt);
    world_->Update(plant_->state(), t + dt, dt);
  }

  void Publish() {
    const sim::PlantState& s = plant_->state();
    auto& p = pose_.value;
    p.header.stamp = stamp_;
    p.pose.position = {s.x.x(), s.x.y(), s.x.z()};
    ToQuaternion(s.rotation, p.pose.orientation);
    if (joints_writer_.ok()) {
      joints_.value.header.stamp = stamp_;
      for (int i = 0; i < 7; ++i) {
        position_[i] = s.q[i];
        velocity_[i] = s.dq[i];
      }
      dds_write(joints_writer_.get(), &joints_.value);
    }
    if (wrench_writer_.ok()) {
      wrench_.value.header.stamp = stamp_;
      wrench_.value.wrench.force = {s.contact_force.x(), s.contact_force.y(), s.contact_force.z()};
      wrench_.value.wrench.torque = {0, 0, 0};
      dds_write(wrench_writer_.get(), &wrench_.value);
    }
    // The pose last: the bridge ticks on it, with the joints and wrench already there.
    sent_ns_ = NowNs();
    dds_write(pose_writer_.get(), &pose_.value);
  }

  Wire& wire_;
  const runtime::Scenario& sc_;
  const runtime::BridgeSettings& s_;
  SimRobotOptions o_;
  std::unique_ptr<sim::World> world_;
  std::unique_ptr<sim::Plant> plant_;
  Entity pose_writer_, joints_writer_, wrench_writer_, command_reader_, waitset_;
  Sample<PoseStamped> pose_{geometry_msgs_msg_dds__PoseStamped__desc};
  Sample<JointState> joints_{sensor_msgs_msg_dds__JointState__desc};
  Sample<WrenchStamped> wrench_{geometry_msgs_msg_dds__WrenchStamped__desc};
  Sample<TwistStamped> twist_in_{geometry_msgs_msg_dds__TwistStamped__desc};
  Sample<PoseStamped> pose_in_{geometry_msgs_msg_dds__PoseStamped__desc};
  char joint_names_[7][72] = {};
  char* joint_name_ptrs_[7] = {};
  double position_[7] = {}, velocity_[7] = {};
  char frame_[72] = {};
  bool twist_ = true;
  Stamp stamp_{}, command_stamp_{};
  Vec3 v_ = Vec3::Zero(), w_ = Vec3::Zero();
  std::size_t next_event_ = 0;
  std::int64_t sent_ns_ = 0;
  LatencyRecorder latency_;
};

}  // namespace

Result<SimRobotStats> RunSimRobot(const runtime::Scenario& sc, const SimRobotOptions& o) {
  using R = Result<SimRobotStats>;
  const struct {
    const char* what;
    double value, lo, hi;
  } bounds[] = {{"rate (Hz)", o.rate, 10, 5000},
                {"idle (s)", o.idle, 0.01, 600},
                {"wait_for_bridge (s)", o.wait_for_bridge, 0.01, 3600},
                {"command_timeout (s)", o.command_timeout, 1e-3, 10},
                {"duration (s)", o.duration, 0, runtime::Scenario::kMaxDuration + 1200}};
  for (const auto& b : bounds) {
    if (!(b.value >= b.lo && b.value <= b.hi)) {
      std::ostringstream m;
      m << "sim-robot: " << b.what << " must lie in [" << b.lo << ", " << b.hi << "], got "
        << b.value;
      return R::Failure({BridgeProblem(sc, m.str())});
    }
  }
  Result<std::unique_ptr<Wire>> opened = Wire::Open(sc);
  if (!opened.ok()) return R::Failure(opened.diagnostics());
  Robot robot(*opened.value(), sc, o);
  std::string error;
  if (!robot.Open(error)) return R::Failure({BridgeProblem(sc, error)});
  return R(robot.Run());
}

std::string Describe(const SimRobotStats& s) {
  std::ostringstream o;
  o.precision(3);
  o << "sim-robot: " << s.steps << " steps to " << s.ended_at << " s, " << s.commands
    << " commands";
  if (s.stale_commands > 0) o << " (" << s.stale_commands << " stale, not obeyed)";
  if (s.resent_states > 0) o << ", " << s.resent_states << " states sent again";
  o << "; state -> its command p50 " << s.round_trip.p50_us << " us, p99 " << s.round_trip.p99_us
    << " us, max " << s.round_trip.max_us << " us; ended: " << s.ended << "\n";
  return o.str();
}

}  // namespace rtlplan::bridge
