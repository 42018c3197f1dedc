#include "wire.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <mutex>
#include <string>

#include "rtlplan/bridge/bridge.h"

namespace rtlplan::bridge {

namespace {

// Cyclone DDS as ROS 2 configures it for ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST: the
// loopback interface only, no multicast, 127.0.0.1 the one peer (unicast discovery over
// the participant-index ports).
constexpr const char* kLocalhostConfig =
    "<CycloneDDS><Domain id=\"any\"><General><Interfaces>"
    "<NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
    "<AllowMulticast>false</AllowMulticast></General>"
    "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
    "<MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>"
    "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>"
    "<Tracing><Verbosity>severe</Verbosity><OutputFile>stderr</OutputFile></Tracing>"
    "</Domain></CycloneDDS>";

// Every sample, in or out, at most 256 KiB serialised (Cyclone drops a larger one with a
// warning): what a peer sends cannot take unbounded memory (a reader's history holds at
// most 64 samples).
constexpr const char* kBounds =
    "<CycloneDDS><Domain id=\"any\"><Internal><MaxSampleSize>262144B</MaxSampleSize>"
    "</Internal></Domain></CycloneDDS>";

// The domains this process made, by id, and how many Wires use each.
struct SharedDomain {
  dds_entity_t entity = 0;  // 0: made outside this registry (joined, not ours to delete)
  int users = 0;
  bool localhost = true;
};
std::mutex g_domains_mutex;
std::map<int, SharedDomain> g_domains;

}  // namespace

Diagnostic BridgeProblem(const runtime::Scenario& sc, std::string message) {
  Diagnostic d;
  d.source = sc.source;
  d.location = sc.bridge.where;
  d.severity = Severity::kError;
  d.message = std::move(message);
  return d;
}

Latency Summarise(LatencyRecorder& r) {
  Latency l;
  l.count = r.count;
  if (r.us.empty()) return l;
  std::sort(r.us.begin(), r.us.end());
  const auto at = [&](double q) {
    return static_cast<double>(
        r.us[static_cast<std::size_t>(q * static_cast<double>(r.us.size() - 1))]);
  };
  l.p50_us = at(0.5);
  l.p99_us = at(0.99);
  l.max_us = r.us.back();
  return l;
}

bool Available() noexcept { return true; }

std::string DdsTopic(const std::string& ros_name) { return "rt" + ros_name; }

std::string DdsTypeName(const std::string& ros_type) {
  // pkg/msg/Name → pkg::msg::dds_::Name_
  const std::size_t a = ros_type.find('/');
  const std::size_t b = ros_type.rfind('/');
  if (a == std::string::npos || a == b) return ros_type;
  return ros_type.substr(0, a) + "::" + ros_type.substr(a + 1, b - a - 1) +
         "::dds_::" + ros_type.substr(b + 1) + "_";
}

std::string ObservationTopic(const runtime::BridgeSettings& b, const std::string& observation) {
  return b.observations + "/" + observation;
}
std::string PointTopic(const runtime::BridgeSettings& b, const std::string& target) {
  return b.events + "/" + target;
}
std::string StatusTopic(const runtime::BridgeSettings& b, const char* what) {
  return b.status + "/" + what;
}
std::string MovedBy(const sim::Target& t) {
  if (t.kind == sim::Target::Kind::kHoldable) return t.of;
  if (t.kind == sim::Target::Kind::kPersonBody) return t.of + "/" + t.body;
  return "";
}

std::vector<Endpoint> Endpoints(const runtime::Scenario& sc,
                                const std::vector<std::string>& observations) {
  const runtime::BridgeSettings& b = sc.bridge;
  std::vector<Endpoint> out;
  const auto add = [&](const std::string& topic, const char* type, bool writes, bool reliable,
                       int depth, std::string what) {
    Endpoint e;
    e.ros_topic = topic;
    e.dds_topic = DdsTopic(topic);
    e.ros_type = type;
    e.dds_type = DdsTypeName(type);
    e.rtlplan_writes = writes;
    e.reliable = reliable;
    e.depth = depth;
    e.what = std::move(what);
    out.push_back(std::move(e));
  };
  add(b.pose_topic, "geometry_msgs/msg/PoseStamped", false, b.state_reliable, 1,
      "the tool's pose in the base frame: each one starts a tick");
  if (!b.joints_topic.empty())
    add(b.joints_topic, "sensor_msgs/msg/JointState", false, b.state_reliable, 1,
        "joints " + b.joint_prefix + "1.." + b.joint_prefix + "7 (position, velocity)");
  if (!b.wrench_topic.empty())
    add(b.wrench_topic, "geometry_msgs/msg/WrenchStamped", false, b.state_reliable, 1,
        "the external force on the tool, N (contact with the scene's surfaces)");
  if (b.command == runtime::BridgeSettings::Command::kTwist) {
    add(b.twist_topic, "geometry_msgs/msg/TwistStamped", true, b.command_reliable, 10,
        "the commanded velocity, m/s and rad/s, stamped with the state it answers");
  } else {
    add(b.target_pose_topic, "geometry_msgs/msg/PoseStamped", true, b.command_reliable, 10,
        "the target pose, stamped with the state it answers");
  }
  for (const std::string& o : observations)
    add(ObservationTopic(b, o), "std_msgs/msg/Bool", false, false, 1,
        "observation '" + o + "': overrides the world's from its first sample");
  add(b.events, "std_msgs/msg/String", false, true, 64,
      "an event as JSON in the scenario files' vocabulary, e.g. {\"drop\": \"eraser\"}");
  add(PointTopic(b, "stain"), "geometry_msgs/msg/PointStamped", false, true, 16,
      "a stain seen at (x, y)");
  for (const sim::Target& t : sc.scene.targets) {
    const std::string moved = MovedBy(t);
    if (!moved.empty())
      add(PointTopic(b, t.name), "geometry_msgs/msg/PointStamped", false, true, 16,
          "target '" + t.name + "' seen here: moves " + moved);
  }
  add(StatusTopic(b, "behaviour"), "std_msgs/msg/String", true, true, 10,
      "JSON at each switch: {t, behaviour, index}");
  add(StatusTopic(b, "decision"), "std_msgs/msg/String", true, true, 10,
      "JSON at each planner tick (200 Hz): {t, behaviour, state, next_state, distance, "
      "states_consistent, status, sigma_u}");
  add(StatusTopic(b, "verdicts"), "std_msgs/msg/String", true, true, 10,
      "JSON once, at the end: {scenario, duration, all_hold, verdicts: [{name, holds, detail, "
      "margin}]}");
  return out;
}

Result<int> DomainId(const runtime::BridgeSettings& s) {
  if (s.domain) return *s.domain;
  const char* env = std::getenv("ROS_DOMAIN_ID");
  if (env == nullptr || *env == '\0') return 0;
  char* end = nullptr;
  const long v = std::strtol(env, &end, 10);
  if (*end != '\0' || v < 0 || v > runtime::BridgeSettings::kMaxDomain) {
    Diagnostic d;
    d.source = "ROS_DOMAIN_ID";
    d.severity = Severity::kError;
    d.message = std::string("ROS_DOMAIN_ID must be a whole number in [0, ") +
                std::to_string(runtime::BridgeSettings::kMaxDomain) + "], got '" + env + "'";
    return Result<int>::Failure({d});
  }
  return static_cast<int>(v);
}

Result<std::unique_ptr<Wire>> Wire::Open(const runtime::Scenario& sc) {
  using R = Result<std::unique_ptr<Wire>>;
  const Result<int> domain = DomainId(sc.bridge);
  if (!domain.ok()) return R::Failure(domain.diagnostics());
  auto w = std::unique_ptr<Wire>(new Wire());
  w->domain_ = domain.value();
  const auto id = static_cast<dds_domainid_t>(w->domain_);
  // localhost: our configuration; network: Cyclone's own (CYCLONEDDS_URI), with the bound.
  std::string config = std::string(kBounds) + ",";
  if (sc.bridge.localhost) {
    config += kLocalhostConfig;
  } else if (const char* uri = std::getenv("CYCLONEDDS_URI"); uri != nullptr && *uri != '\0') {
    config += uri;
  }
  // One domain per id in a process (a robot and a bridge in one test, two Python calls),
  // shared by count: the last participant to go deletes it, with the same discovery.
  {
    std::lock_guard<std::mutex> lock(g_domains_mutex);
    auto it = g_domains.find(w->domain_);
    if (it != g_domains.end()) {
      if (it->second.localhost != sc.bridge.localhost)
        return R::Failure(
            {BridgeProblem(sc, "DDS domain " + std::to_string(w->domain_) +
                                   " is open in this process already, with discovery " +
                                   (it->second.localhost ? "localhost" : "network") +
                                   ": one process uses one discovery per domain")});
      ++it->second.users;
    } else {
      const dds_entity_t d = dds_create_domain(id, config.c_str());
      if (d < 0 && d != DDS_RETCODE_PRECONDITION_NOT_MET)
        return R::Failure(
            {BridgeProblem(sc, std::string("cannot make DDS domain ") + std::to_string(w->domain_) +
                                   (sc.bridge.localhost ? " on 127.0.0.1" : " (CYCLONEDDS_URI)") +
                                   ": " + dds_strretcode(d))});
      g_domains[w->domain_] = SharedDomain{d > 0 ? d : 0, 1, sc.bridge.localhost};
    }
    w->holds_domain_ = true;
  }
  const dds_entity_t p = dds_create_participant(id, nullptr, nullptr);
  if (p < 0)
    return R::Failure({BridgeProblem(
        sc, std::string("cannot join DDS domain ") + std::to_string(w->domain_) + ": " +
                dds_strretcode(p) +
                (sc.bridge.localhost ? "" : " (discovery: network reads CYCLONEDDS_URI)"))});
  w->participant_ = Entity(p);
  return R(std::move(w));
}

Wire::~Wire() {
  participant_.Reset();
  if (!holds_domain_) return;
  std::lock_guard<std::mutex> lock(g_domains_mutex);
  auto it = g_domains.find(domain_);
  if (it != g_domains.end() && --it->second.users == 0) {
    if (it->second.entity > 0) dds_delete(it->second.entity);
    g_domains.erase(it);
  }
}

dds_entity_t Wire::Topic(const std::string& name, const dds_topic_descriptor_t& desc,
                         std::string& error) {
  const std::string dds_name = DdsTopic(name);
  const dds_entity_t t = dds_create_topic(participant(), &desc, dds_name.c_str(), nullptr, nullptr);
  if (t < 0) error = "cannot make topic '" + dds_name + "': " + dds_strretcode(t);
  return t;
}

namespace {

dds_qos_t* Qos(bool reliable, int depth) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  return q;
}

}  // namespace

dds_entity_t Wire::Reader(const std::string& name, const dds_topic_descriptor_t& desc,
                          bool reliable, int depth, std::string& error) {
  const dds_entity_t t = Topic(name, desc, error);
  if (t < 0) return 0;
  dds_qos_t* q = Qos(reliable, depth);
  const dds_entity_t r = dds_create_reader(participant(), t, q, nullptr);
  dds_delete_qos(q);
  if (r < 0) {
    error = "cannot read '" + DdsTopic(name) + "': " + dds_strretcode(r);
    return 0;
  }
  return r;
}

dds_entity_t Wire::Writer(const std::string& name, const dds_topic_descriptor_t& desc,
                          bool reliable, int depth, std::string& error) {
  const dds_entity_t t = Topic(name, desc, error);
  if (t < 0) return 0;
  dds_qos_t* q = Qos(reliable, depth);
  const dds_entity_t w = dds_create_writer(participant(), t, q, nullptr);
  dds_delete_qos(q);
  if (w < 0) {
    error = "cannot write '" + DdsTopic(name) + "': " + dds_strretcode(w);
    return 0;
  }
  return w;
}

Stamp ToStamp(double seconds) noexcept {
  Stamp s{};
  if (!std::isfinite(seconds) || seconds < 0) return s;
  const double whole = std::floor(seconds);
  s.sec = static_cast<std::int32_t>(std::min(whole, 2147483647.0));
  s.nanosec =
      static_cast<std::uint32_t>(std::min(999999999.0, std::round((seconds - whole) * 1e9)));
  return s;
}

double FromStamp(const Stamp& s) noexcept {
  return static_cast<double>(s.sec) + 1e-9 * static_cast<double>(s.nanosec);
}

void ToQuaternion(const Mat3& r, geometry_msgs_msg_dds__Quaternion_& out) noexcept {
  const Quat q(r);
  out.x = q.x();
  out.y = q.y();
  out.z = q.z();
  out.w = q.w();
}

Mat3 FromQuaternion(const geometry_msgs_msg_dds__Quaternion_& in) noexcept {
  Quat q(in.w, in.x, in.y, in.z);
  const double n = q.norm();
  if (!std::isfinite(n) || n < 1e-9) return Mat3::Identity();
  q.coeffs() /= n;
  return q.toRotationMatrix();
}

}  // namespace rtlplan::bridge
