#include "rtlplan/bridge/bridge.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "rtlplan/runtime/events.h"
#include "rtlplan/runtime/recorder.h"
#include "rtlplan/sim/plant.h"
#include "rtlplan/sim/scene_world.h"
#include "rtlplan/task/planner.h"
#include "wire.h"

namespace rtlplan::bridge {

namespace {

using Clock = std::chrono::steady_clock;

// A pose sample is used only when every number is finite and the position within this
// of the base, m (a robot's tool is within 2 m; anything else is a broken sample).
constexpr double kMaxReach = 10.0;
// The surface the tool touches: the nearest one within this, m, while a force is felt.
constexpr double kContactDistance = 0.005;
// Samples taken from one reader per wake-up: a flood cannot hold a thread.
constexpr int kMaxTakes = 64;
// States after which a wrench that stopped coming counts as none (50 ms at 1 kHz).
constexpr long kStaleTicks = 50;

bool Finite(const geometry_msgs_msg_dds__Pose_& p) noexcept {
  const double v[] = {p.position.x,    p.position.y,    p.position.z,   p.orientation.x,
                      p.orientation.y, p.orientation.z, p.orientation.w};
  for (const double x : v)
    if (!std::isfinite(x)) return false;
  const double n = std::sqrt(p.orientation.x * p.orientation.x + p.orientation.y * p.orientation.y +
                             p.orientation.z * p.orientation.z + p.orientation.w * p.orientation.w);
  return n > 0.5 && n < 1.5 && std::abs(p.position.x) < kMaxReach &&
         std::abs(p.position.y) < kMaxReach && std::abs(p.position.z) < kMaxReach;
}

void SetString(StringMsg& m, char* buffer) noexcept { m.data = buffer; }

// The robot on the wire, as a plant: Step answers the state it has with the command and
// waits for the next state (a newer stamp); a repeat of the state it has is answered again.
class RemotePlant final : public sim::Plant {
 public:
  RemotePlant(Wire& wire, const runtime::BridgeSettings& s)
      : wire_(wire), s_(s), latency_(1 << 20) {}
  ~RemotePlant() override {
    // The strings the bridge points into must not be freed by Cyclone.
    twist_.value.header.frame_id = nullptr;
    target_.value.header.frame_id = nullptr;
  }

  bool Open(std::string& error) {
    pose_reader_ = Entity(wire_.Reader(s_.pose_topic, geometry_msgs_msg_dds__PoseStamped__desc,
                                       s_.state_reliable, 1, error));
    if (!pose_reader_.ok()) return false;
    if (!s_.joints_topic.empty()) {
      joints_reader_ = Entity(wire_.Reader(s_.joints_topic, sensor_msgs_msg_dds__JointState__desc,
                                           s_.state_reliable, 1, error));
      if (!joints_reader_.ok()) return false;
    }
    if (!s_.wrench_topic.empty()) {
      wrench_reader_ =
          Entity(wire_.Reader(s_.wrench_topic, geometry_msgs_msg_dds__WrenchStamped__desc,
                              s_.state_reliable, 1, error));
      if (!wrench_reader_.ok()) return false;
    }
    const bool twist = s_.command == runtime::BridgeSettings::Command::kTwist;
    command_writer_ =
        Entity(twist ? wire_.Writer(s_.twist_topic, geometry_msgs_msg_dds__TwistStamped__desc,
                                    s_.command_reliable, 10, error)
                     : wire_.Writer(s_.target_pose_topic, geometry_msgs_msg_dds__PoseStamped__desc,
                                    s_.command_reliable, 10, error));
    if (!command_writer_.ok()) return false;
    waitset_ = Entity(dds_create_waitset(wire_.participant()));
    const dds_entity_t cond = dds_create_readcondition(pose_reader_.get(), DDS_ANY_STATE);
    if (!waitset_.ok() || cond < 0 || dds_waitset_attach(waitset_.get(), cond, 0) < 0) {
      error = "cannot wait on '" + DdsTopic(s_.pose_topic) + "'";
      return false;
    }
    std::snprintf(frame_, sizeof frame_, "%s", s_.frame_id.c_str());
    twist_.value.header.frame_id = frame_;
    target_.value.header.frame_id = frame_;
    return true;
  }

  // Waits for the robot's first state (before the session starts).
  bool WaitFirst(double timeout, const std::atomic<bool>* stop, std::string& why) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(timeout);
    while (Clock::now() < deadline) {
      if (stop != nullptr && stop->load()) {
        why = "stopped before the robot's first state came";
        return false;
      }
      const auto left = std::min<std::int64_t>(
          std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - Clock::now()).count(),
          DDS_MSECS(100));
      dds_waitset_wait(waitset_.get(), nullptr, 0, std::max<std::int64_t>(left, 0));
      if (TakePose()) {
        // A pose in another frame than the commands' would be read as the base's.
        const char* frame = fresh_.value.header.frame_id;
        if (frame != nullptr && *frame != '\0' && s_.frame_id != frame) {
          why = "the robot's pose on '" + DdsTopic(s_.pose_topic) + "' is in frame '" +
                std::string(frame).substr(0, 64) + "', the bridge's commands in '" + s_.frame_id +
                "': set bridge.frame_id to the robot's base frame (or publish the pose in it)";
          return false;
        }
        Accept();
        // The joints and the wrench of the first state, when they come with it.
        for (int i = 0; i < 50 && !have_joints_ && joints_reader_.ok(); ++i) {
          TakeJoints();
          if (!have_joints_) std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
        TakeWrench();
        reference_x_ = state_.x;
        reference_r_ = state_.rotation;
        // Someone must read the commands (MoveIt Servo, the controller): wait for it.
        while (Clock::now() < deadline && !(stop != nullptr && stop->load())) {
          if (CommandReaders() > 0) return true;
          std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        why = "nothing reads the commands on '" + DdsTopic(CommandTopic()) + "' (" +
              (s_.command_reliable ? "reliable" : "best effort") + ") within " +
              std::to_string(timeout).substr(0, 6) +
              " s: is the controller (MoveIt Servo) running, in the same domain, with a "
              "matching QoS?";
        return false;
      }
    }
    std::ostringstream m;
    m << "no robot state on '" << DdsTopic(s_.pose_topic) << "' (geometry_msgs/PoseStamped, "
      << (s_.state_reliable ? "reliable" : "best effort") << ") within " << timeout
      << " s in DDS domain " << wire_.domain() << " (discovery "
      << (s_.localhost ? "localhost" : "network")
      << "): is the robot publishing, with the same ROS_DOMAIN_ID and discovery range?";
    why = m.str();
    return false;
  }

  void Reset(const control::Joint7&) override {}  // the robot is where it is
  void SetSurfaces(std::vector<sim::Surface> s) override { surfaces_ = std::move(s); }
  const sim::PlantState& state() const noexcept override { return state_; }
  const char* name() const noexcept override { return "dds"; }

  void Step(const sim::PlantCommand& c, double dt) noexcept override {
    if (lost_) return;
    Command(c.x_ref_dot, c.omega_ref, dt);
    Write();
    const auto waiting_from = Clock::now();
    bool repeated = false;
    const auto deadline = waiting_from + std::chrono::duration<double>(s_.state_timeout);
    for (;;) {
      const auto now = Clock::now();
      if (now >= deadline) {
        lost_ = true;
        stuck_stamp_ = repeated;
        SendStop();
        return;
      }
      const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - now);
      dds_waitset_wait(waitset_.get(), nullptr, 0, left.count());
      if (!TakePose()) continue;
      if (fresh_.value.header.stamp == stamp_) {  // the robot sent it again: answer again
        ++repeats_;
        repeated = true;
        Write();
        continue;
      }
      break;
    }
    const double t_old = FromStamp(stamp_);
    const Vec3 x_old = state_.x;
    // The wait the timeout bounds: from the command to the next state.
    const double gap = std::chrono::duration<double>(Clock::now() - waiting_from).count();
    if (gap > longest_gap_) {
      longest_gap_ = gap;
      longest_at_ = static_cast<double>(states_) * runtime::kLoopPeriod;
    }
    Accept();
    const double between = FromStamp(stamp_) - t_old;
    // The loop counts 1 ms a state: the robot's clock against it (states skipped, or a
    // robot at another rate).
    robot_time_ += between;
    state_.x_dot = between > 0 ? Vec3((state_.x - x_old) / between) : Vec3::Zero();
    TakeJoints();
    TakeWrench();
  }

  // One zero twist (or the pose it is at) and no command after it.
  void SendStop() noexcept {
    Command(Vec3::Zero(), Vec3::Zero(), 0.0);
    reference_x_ = state_.x;
    reference_r_ = state_.rotation;
    Command(Vec3::Zero(), Vec3::Zero(), 0.0);
    Write();
    stopped_ = true;
  }

  bool lost() const noexcept { return lost_; }
  // Readers matched to the command writer now.
  int CommandReaders() const noexcept {
    dds_publication_matched_status_t m{};
    if (dds_get_publication_matched_status(command_writer_.get(), &m) < 0) return 0;
    return static_cast<int>(m.current_count);
  }
  const std::string& CommandTopic() const noexcept {
    return s_.command == runtime::BridgeSettings::Command::kTwist ? s_.twist_topic
                                                                  : s_.target_pose_topic;
  }
  // The robot's state came, but with the stamp it had (a repeat) all through the wait.
  bool stuck_stamp() const noexcept { return stuck_stamp_; }
  // Lets the last commands reach reliable readers (bounded).
  void Flush() noexcept { dds_wait_for_acks(command_writer_.get(), DDS_MSECS(200)); }
  bool stopped() const noexcept { return stopped_; }
  long states() const noexcept { return states_; }
  long repeats() const noexcept { return repeats_; }
  long commands() const noexcept { return commands_; }
  double last_state_time() const noexcept { return FromStamp(stamp_); }
  Latency latency() { return Summarise(latency_); }
  double longest_gap() const noexcept { return longest_gap_; }
  // s of robot time from the first state to the last, by their stamps.
  double robot_time() const noexcept { return robot_time_; }
  double longest_at() const noexcept { return longest_at_; }

 private:
  // The newest valid pose sample into fresh_; false when none came.
  // The newest valid pose into fresh_: each sample is taken into scratch_ and kept only
  // when it is finite, from the robot's writer (the first one heard: a second publisher or
  // a restarted robot is not spliced in) and not older than the state the bridge has.
  bool TakePose() noexcept {
    void* samples[1] = {&scratch_.value};
    dds_sample_info_t info[1];
    bool got = false;
    for (int n = 0; n < kMaxTakes && dds_take(pose_reader_.get(), samples, info, 1, 1) > 0; ++n) {
      if (!info[0].valid_data) continue;
      if (writer_ == 0) writer_ = info[0].publication_handle;
      const Stamp& st = scratch_.value.header.stamp;
      if (info[0].publication_handle != writer_) {
        ++foreign_;
        continue;
      }
      if (!Finite(scratch_.value.pose) ||
          (states_ > 0 && FromStamp(st) < FromStamp(stamp_) - 1e-9)) {
        ++invalid_;
        continue;
      }
      std::swap(scratch_.value, fresh_.value);  // each owns its strings: a swap moves them
      got = true;
      source_ns_ = info[0].source_timestamp;
    }
    return got;
  }

  void Accept() noexcept {
    const auto& p = fresh_.value.pose;
    stamp_ = fresh_.value.header.stamp;
    state_.t = FromStamp(stamp_);
    state_.x = Vec3(p.position.x, p.position.y, p.position.z);
    state_.rotation = FromQuaternion(p.orientation);
    state_.rotation_desired = state_.rotation;
    received_ns_ = source_ns_;
    ++states_;
  }

  void TakeJoints() noexcept {
    if (!joints_reader_.ok()) return;
    void* samples[1] = {&joints_.value};
    dds_sample_info_t info[1];
    for (int taken = 0;
         taken < kMaxTakes && dds_take(joints_reader_.get(), samples, info, 1, 1) > 0; ++taken) {
      if (!info[0].valid_data) continue;
      const JointState& j = joints_.value;
      const std::size_t n = j.name._length;
      bool all = true;
      for (int i = 0; i < 7; ++i) {
        int found = -1;
        char want[72];
        std::snprintf(want, sizeof want, "%s%d", s_.joint_prefix.c_str(), i + 1);
        for (std::size_t k = 0; k < n && k < 64; ++k)
          if (j.name._buffer[k] != nullptr && std::strcmp(j.name._buffer[k], want) == 0)
            found = static_cast<int>(k);
        if (found < 0 || static_cast<std::uint32_t>(found) >= j.position._length ||
            !std::isfinite(j.position._buffer[found])) {
          all = false;
          continue;
        }
        q_[i] = j.position._buffer[found];
        dq_[i] = static_cast<std::uint32_t>(found) < j.velocity._length &&
                         std::isfinite(j.velocity._buffer[found])
                     ? j.velocity._buffer[found]
                     : 0.0;
      }
      if (all) {
        state_.q = q_;
        state_.dq = dq_;
        have_joints_ = true;
      }
    }
  }

  void TakeWrench() noexcept {
    if (!wrench_reader_.ok()) return;
    void* samples[1] = {&wrench_.value};
    dds_sample_info_t info[1];
    for (int n = 0; n < kMaxTakes && dds_take(wrench_reader_.get(), samples, info, 1, 1) > 0; ++n) {
      if (!info[0].valid_data) continue;
      const auto& f = wrench_.value.wrench.force;
      if (!std::isfinite(f.x) || !std::isfinite(f.y) || !std::isfinite(f.z)) continue;
      state_.contact_force = Vec3(f.x, f.y, f.z).cwiseMax(-1e4).cwiseMin(1e4);
      wrench_at_ = states_;
    }
    // A wrench that stopped coming is no contact (a dead publisher must not wipe).
    if (states_ - wrench_at_ > kStaleTicks) state_.contact_force.setZero();
    // The surface touched: the nearest within kContactDistance while a force is felt.
    state_.contact_surface = -1;
    if (state_.contact_force.norm() <= 0.0) return;
    double best = kContactDistance;
    for (std::size_t i = 0; i < surfaces_.size(); ++i) {
      const double d = surfaces_[i].distance(state_.x);
      if (d <= best) {
        best = d;
        state_.contact_surface = static_cast<int>(i);
      }
    }
  }

  void Command(const Vec3& v, const Vec3& w, double dt) noexcept {
    auto& tw = twist_.value;
    tw.header.stamp = stamp_;
    tw.twist.linear = {v.x(), v.y(), v.z()};
    tw.twist.angular = {w.x(), w.y(), w.z()};
    // A target pose: the reference moved by the command (it does not jump to the state).
    reference_x_ += v * dt;
    const double angle = w.norm() * dt;
    if (angle > 0)
      reference_r_ = Eigen::AngleAxisd(angle, w.normalized()).toRotationMatrix() * reference_r_;
    auto& tp = target_.value;
    tp.header.stamp = stamp_;
    tp.pose.position = {reference_x_.x(), reference_x_.y(), reference_x_.z()};
    ToQuaternion(reference_r_, tp.pose.orientation);
  }

  void Write() noexcept {
    if (stopped_) return;
    const bool twist = s_.command == runtime::BridgeSettings::Command::kTwist;
    if (twist) {
      dds_write(command_writer_.get(), &twist_.value);
    } else {
      dds_write(command_writer_.get(), &target_.value);
    }
    ++commands_;
    latency_.Add(static_cast<double>(NowNs() - received_ns_) * 1e-3);
  }

  Wire& wire_;
  const runtime::BridgeSettings& s_;
  Entity pose_reader_, joints_reader_, wrench_reader_, command_writer_, waitset_;
  Sample<PoseStamped> fresh_{geometry_msgs_msg_dds__PoseStamped__desc};
  Sample<PoseStamped> scratch_{geometry_msgs_msg_dds__PoseStamped__desc};
  dds_instance_handle_t writer_ = 0;  // the robot's pose writer
  long foreign_ = 0;
  Sample<JointState> joints_{sensor_msgs_msg_dds__JointState__desc};
  Sample<WrenchStamped> wrench_{geometry_msgs_msg_dds__WrenchStamped__desc};
  Sample<TwistStamped> twist_{geometry_msgs_msg_dds__TwistStamped__desc};
  Sample<PoseStamped> target_{geometry_msgs_msg_dds__PoseStamped__desc};
  char frame_[72] = {};
  Stamp stamp_{};
  sim::PlantState state_;
  control::Joint7 q_ = control::Joint7::Zero(), dq_ = control::Joint7::Zero();
  std::vector<sim::Surface> surfaces_;
  Vec3 reference_x_ = Vec3::Zero();
  Mat3 reference_r_ = Mat3::Identity();
  std::int64_t source_ns_ = 0, received_ns_ = 0;
  LatencyRecorder latency_;
  double longest_gap_ = 0, longest_at_ = 0, robot_time_ = 0;
  long states_ = 0, repeats_ = 0, commands_ = 0, invalid_ = 0;
  long wrench_at_ = 0;  // states_ when the last wrench came
  bool have_joints_ = false, lost_ = false, stopped_ = false, stuck_stamp_ = false;
};

// Observations and events from the wire, read on a thread of their own and queued into
// the session (Session::Push is thread safe): the loop's ticks never decode text.
class Inputs {
 public:
  Inputs(Wire& wire, const runtime::Scenario& sc, const spec::Spec& spec)
      : wire_(wire), sc_(sc), checker_(sim::MakeSceneWorld(sc.scene)) {
    for (std::size_t i = 0; i < spec.observations.size(); ++i)
      observation_names_.push_back(spec.observations[i].name);
  }
  ~Inputs() { Stop(); }

  bool Open(std::string& error) {
    waitset_ = Entity(dds_create_waitset(wire_.participant()));
    for (const std::string& o : observation_names_) {
      // Best effort: it matches a sensor's reliable writer and a best-effort one alike.
      const dds_entity_t r = wire_.Reader(ObservationTopic(sc_.bridge, o),
                                          std_msgs_msg_dds__Bool__desc, false, 1, error);
      if (r <= 0) return false;
      observations_.push_back(r);
      Attach(r);
    }
    events_ = wire_.Reader(sc_.bridge.events, std_msgs_msg_dds__String__desc, true, 64, error);
    if (events_ <= 0) return false;
    Attach(events_);
    // Points: a stain, and each holdable or person's body the scene's targets follow.
    points_.push_back({wire_.Reader(PointTopic(sc_.bridge, "stain"),
                                    geometry_msgs_msg_dds__PointStamped__desc, true, 16, error),
                       ""});
    for (const sim::Target& t : sc_.scene.targets) {
      const std::string moved = MovedBy(t);
      if (moved.empty()) continue;
      std::string ignored;
      const dds_entity_t r = wire_.Reader(PointTopic(sc_.bridge, t.name),
                                          geometry_msgs_msg_dds__PointStamped__desc, true, 16,
                                          ignored);  // a name no topic can have is skipped
      if (r > 0) points_.push_back({r, moved});
    }
    for (const auto& p : points_) {
      if (p.first <= 0) return false;
      Attach(p.first);
    }
    return true;
  }

  void Start(runtime::Session& session) {
    session_ = &session;
    thread_ = std::thread([this] { Loop(); });
  }
  void Stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  long observations() const noexcept { return n_observations_; }
  long events() const noexcept { return n_events_; }
  long refused() const noexcept { return n_refused_; }
  std::vector<std::string> refusals() const { return refusals_; }

 private:
  void Attach(dds_entity_t reader) {
    const dds_entity_t cond = dds_create_readcondition(reader, DDS_ANY_STATE);
    if (cond > 0) dds_waitset_attach(waitset_.get(), cond, 0);
  }

  void Loop() {
    while (!stop_) {
      dds_waitset_wait(waitset_.get(), nullptr, 0, DDS_MSECS(20));
      for (std::size_t i = 0; i < observations_.size(); ++i) {
        BoolMsg b{};
        void* samples[1] = {&b};
        dds_sample_info_t info[1];
        for (int n = 0;
             n < kMaxTakes && !stop_ && dds_take(observations_[i], samples, info, 1, 1) > 0; ++n) {
          if (!info[0].valid_data) continue;
          runtime::LiveCommand c;
          c.kind = runtime::LiveCommand::Kind::kOverride;
          c.observation = static_cast<int>(i);
          c.value = b.data ? 1 : 0;
          if (Queue(c)) ++n_observations_;
        }
      }
      {
        Sample<StringMsg> s(std_msgs_msg_dds__String__desc);
        void* samples[1] = {&s.value};
        dds_sample_info_t info[1];
        for (int n = 0; n < kMaxTakes && !stop_ && dds_take(events_, samples, info, 1, 1) > 0;
             ++n) {
          if (!info[0].valid_data || s.value.data == nullptr) continue;
          Decode(s.value.data);
        }
      }
      for (const auto& [reader, moved] : points_) {
        Sample<PointStamped> sample(geometry_msgs_msg_dds__PointStamped__desc);
        const PointStamped& p = sample.value;
        void* samples[1] = {&sample.value};
        dds_sample_info_t info[1];
        for (int n = 0; n < kMaxTakes && !stop_ && dds_take(reader, samples, info, 1, 1) > 0; ++n) {
          if (!info[0].valid_data) continue;
          nlohmann::json j;
          if (moved.empty()) {
            j["stain"] = {p.point.x, p.point.y};
          } else {
            j["move"] = moved;
            j["to"] = {p.point.x, p.point.y, p.point.z};
          }
          // Non-finite coordinates become null in the JSON and are refused there.
          Decode(j.dump());
        }
      }
    }
  }

  void Decode(const std::string& text) {
    runtime::LiveCommand c;
    c.kind = runtime::LiveCommand::Kind::kEvent;
    std::string why;
    if (!runtime::DecodeEventJson(text, *checker_, c.event, why)) {
      ++n_refused_;
      if (refusals_.size() < 16)
        refusals_.push_back("event on '" + DdsTopic(sc_.bridge.events) + "' refused: " + why);
      return;
    }
    if (Queue(c)) ++n_events_;
  }

  bool Queue(const runtime::LiveCommand& c) {
    // The queue holds 256; a full one is retried for a little while (a flood of events),
    // then the input is dropped and counted as refused.
    for (int i = 0; i < 100 && !stop_; ++i) {
      if (session_->Push(c)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ++n_refused_;
    if (refusals_.size() < 16)
      refusals_.push_back("an input dropped: the loop's queue stayed full for 100 ms (a flood)");
    return false;
  }

  Wire& wire_;
  const runtime::Scenario& sc_;
  std::unique_ptr<sim::World> checker_;  // validates events without touching the loop's world
  std::vector<std::string> observation_names_;
  Entity waitset_;
  std::vector<dds_entity_t> observations_;
  dds_entity_t events_ = 0;
  std::vector<std::pair<dds_entity_t, std::string>> points_;
  runtime::Session* session_ = nullptr;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<long> n_observations_{0}, n_events_{0}, n_refused_{0};
  std::vector<std::string> refusals_;
};

// The behaviour, each decision and the verdicts, as std_msgs/String JSON (reliable).
class Status {
 public:
  Status(Wire& wire, const runtime::Scenario& sc, const spec::Spec& spec)
      : wire_(wire), sc_(sc), spec_(spec) {}
  ~Status() {
    message_.value.data = nullptr;  // points into buffer_
  }
  bool Open(std::string& error) {
    behaviour_ = Entity(wire_.Writer(StatusTopic(sc_.bridge, "behaviour"),
                                     std_msgs_msg_dds__String__desc, true, 10, error));
    decision_ = Entity(wire_.Writer(StatusTopic(sc_.bridge, "decision"),
                                    std_msgs_msg_dds__String__desc, true, 10, error));
    verdicts_ = Entity(wire_.Writer(StatusTopic(sc_.bridge, "verdicts"),
                                    std_msgs_msg_dds__String__desc, true, 10, error));
    return behaviour_.ok() && decision_.ok() && verdicts_.ok();
  }

  // After each tick: a switch of behaviour, and the planner's decision every planner tick.
  void After(const runtime::Session& session, long tick) noexcept {
    const runtime::RunResult& r = session.result();
    const double t = session.time();
    if (r.switch_count != switches_) {
      switches_ = r.switch_count;
      const int b = session.planner().last_decision().behaviour;
      std::snprintf(buffer_, sizeof buffer_, "{\"t\": %.3f, \"behaviour\": \"%s\", \"index\": %d}",
                    t - runtime::kLoopPeriod, Name(b), b);
      Write(behaviour_);
    }
    if (tick % runtime::kPlannerTicks == 0) {
      const task::Decision& d = session.planner().last_decision();
      std::snprintf(buffer_, sizeof buffer_,
                    "{\"t\": %.3f, \"behaviour\": \"%s\", \"state\": %u, \"next_state\": %u, "
                    "\"distance\": %u, \"states_consistent\": %u, \"status\": \"%s\", "
                    "\"sigma_u\": %llu}",
                    t - runtime::kLoopPeriod, Name(BehaviourOf(d)), d.state, d.next_state,
                    d.distance, d.num_states_in_set, task::PlanStatusName(d.status),
                    static_cast<unsigned long long>(session.Observations()));
      Write(decision_);
    }
  }

  void Verdicts(const runtime::RunResult& r, const BridgeStats& stats) {
    nlohmann::json j;
    j["scenario"] = r.scenario_name;
    j["duration"] = r.duration;
    j["all_hold"] = r.all_hold() && !stats.state_lost;
    if (stats.state_lost) j["state_lost"] = stats.lost;
    for (const runtime::Verdict& v : r.Verdicts()) {
      nlohmann::json e{{"name", v.name}, {"holds", v.holds}, {"detail", v.detail}};
      if (v.margin) e["margin"] = *v.margin;
      j["verdicts"].push_back(e);
    }
    const std::string text = j.dump();
    StringMsg m{};
    m.data = const_cast<char*>(text.c_str());
    dds_write(verdicts_.get(), &m);
    dds_wait_for_acks(verdicts_.get(), DDS_MSECS(500));
  }

 private:
  const char* Name(int b) const noexcept {
    return b >= 0 && static_cast<std::size_t>(b) < spec_.behaviours.size()
               ? spec_.behaviours[static_cast<std::size_t>(b)].name.c_str()
               : "hold";
  }
  int BehaviourOf(const task::Decision& d) const noexcept { return d.behaviour; }
  void Write(const Entity& w) noexcept {
    SetString(message_.value, buffer_);
    dds_write(w.get(), &message_.value);
  }

  Wire& wire_;
  const runtime::Scenario& sc_;
  const spec::Spec& spec_;
  Entity behaviour_, decision_, verdicts_;
  Sample<StringMsg> message_{std_msgs_msg_dds__String__desc};
  char buffer_[1024] = {};
  int switches_ = 0;
};

}  // namespace

Result<BridgeRun> RunBridge(const runtime::Scenario& sc, const BridgeOptions& options) {
  using R = Result<BridgeRun>;
  Result<std::unique_ptr<Wire>> opened = Wire::Open(sc);
  if (!opened.ok()) return R::Failure(opened.diagnostics());
  Wire& wire = *opened.value();
  RemotePlant* plant = nullptr;
  auto runner = runtime::Runner::Create(sc, [&](const sim::World&) {
    auto p = std::make_unique<RemotePlant>(wire, sc.bridge);
    plant = p.get();
    return p;
  });
  std::vector<Diagnostic> problems = runner.diagnostics();
  if (!runner.ok()) return R::Failure(std::move(problems));
  std::string error;
  Inputs inputs(wire, sc, runner.value()->spec());
  Status status(wire, sc, runner.value()->spec());
  if (!plant->Open(error) || !inputs.Open(error) || !status.Open(error)) {
    problems.push_back(BridgeProblem(sc, error));
    return R::Failure(std::move(problems));
  }
  if (!plant->WaitFirst(sc.bridge.startup_timeout, options.stop, error)) {
    problems.push_back(BridgeProblem(sc, error));
    return R::Failure(std::move(problems));
  }
  runtime::RunOptions run;
  run.duration = options.duration;
  run.log_every = options.log_every;
  if (options.on_start) options.on_start(*runner.value());
  std::unique_ptr<runtime::Session> session = runner.value()->Start(run);
  inputs.Start(*session);
  long tick = 0;
  bool unread = false;  // nothing read the commands any more
  while (!session->finished()) {
    if (options.stop != nullptr && options.stop->load()) break;
    session->Tick();
    status.After(*session, tick++);
    if (options.on_tick) options.on_tick(*session);
    if (plant->lost()) break;
    // The controller went (its reader unmatched): commands into the void are no control.
    if (tick % 100 == 0 && plant->CommandReaders() == 0) {
      unread = true;
      plant->SendStop();
      break;
    }
  }
  // The robot holds still first; then the inputs and the watchers stop.
  if (!plant->lost() && !unread) plant->SendStop();
  plant->Flush();
  inputs.Stop();
  if (options.on_end) options.on_end();
  BridgeRun out;
  BridgeStats& st = out.stats;
  st.domain = wire.domain();
  st.interrupted = options.stop != nullptr && options.stop->load();
  if (plant->lost() || unread) {
    st.state_lost = true;
    st.lost_at = session->time();
    std::ostringstream why, m;
    if (unread) {
      why << "nothing read the commands on '" << DdsTopic(plant->CommandTopic()) << "' after "
          << st.lost_at << " s of the run (the controller went)";
    } else if (plant->stuck_stamp()) {
      why << "states came on '" << DdsTopic(sc.bridge.pose_topic) << "' but their stamp stayed at "
          << plant->last_state_time() << " s for " << sc.bridge.state_timeout * 1e3 << " ms after "
          << st.lost_at << " s of the run (the robot must stamp each state anew)";
    } else {
      why << "nothing on '" << DdsTopic(sc.bridge.pose_topic) << "' for "
          << sc.bridge.state_timeout * 1e3 << " ms after " << st.lost_at
          << " s of the run (robot time " << plant->last_state_time() << " s)";
    }
    st.lost_why = why.str();
    m << sc.source << ": error: the robot's state stopped: " << st.lost_why << "; sent a zero "
      << (sc.bridge.command == runtime::BridgeSettings::Command::kTwist
              ? "twist"
              : "motion (the pose it was at)")
      << " and no command after it";
    st.lost = m.str();
  }
  out.result = session->Finish();
  runtime::RobotLink link;
  link.topic = DdsTopic(sc.bridge.pose_topic);
  link.timeout = sc.bridge.state_timeout;
  link.longest_gap = plant->longest_gap();
  link.longest_at = plant->longest_at();
  link.lost = st.state_lost;
  link.lost_at = st.lost_at;
  link.lost_why = st.lost_why;
  link.robot_time = plant->robot_time();
  link.loop_time = static_cast<double>(std::max(0L, plant->states() - 1)) * runtime::kLoopPeriod;
  if (link.lost) link.longest_gap = std::max(link.longest_gap, link.timeout);
  out.result.robot = link;
  st.states = plant->states();
  st.repeats = plant->repeats();
  st.commands = plant->commands();
  st.observations = inputs.observations();
  st.events = inputs.events();
  st.events_refused = inputs.refused();
  st.refused = inputs.refusals();
  st.state_to_command = plant->latency();
  status.Verdicts(out.result, st);  // and waits (bounded) for reliable readers to have them
  session.reset();
  return R(std::move(out), std::move(problems));
}

std::string Describe(const BridgeStats& s) {
  std::ostringstream o;
  o.precision(3);
  o << "bridge: DDS domain " << s.domain << ", " << s.states << " robot states, " << s.commands
    << " commands";
  if (s.repeats > 0) o << " (" << s.repeats << " answered again)";
  o << "; state -> command p50 " << s.state_to_command.p50_us << " us, p99 "
    << s.state_to_command.p99_us << " us, max " << s.state_to_command.max_us << " us";
  if (s.observations + s.events + s.events_refused > 0)
    o << "; " << s.observations << " observations, " << s.events << " events in, "
      << s.events_refused << " refused";
  o << "\n";
  for (const std::string& r : s.refused) o << r << "\n";
  if (s.state_lost) o << s.lost << "\n";
  return o.str();
}

}  // namespace rtlplan::bridge
