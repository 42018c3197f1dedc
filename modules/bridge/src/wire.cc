#include "wire.h"

#include <cmath>
#include <cstdlib>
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

Diagnostic Problem(const runtime::Scenario& sc, std::string message) {
  Diagnostic d;
  d.source = sc.source;
  d.location = sc.bridge.where;
  d.severity = Severity::kError;
  d.message = std::move(message);
  return d;
}

}  // namespace

bool Available() noexcept { return true; }

std::string DdsTopic(const std::string& ros_name) { return "rt" + ros_name; }

std::string DdsTypeName(const std::string& ros_type) {
  // pkg/msg/Name → pkg::msg::dds_::Name_
  const std::size_t a = ros_type.find('/');
  const std::size_t b = ros_type.rfind('/');
  if (a == std::string::npos || a == b) return ros_type;
  return ros_type.substr(0, a) + "::" + ros_type.substr(a + 1, b - a - 1) + "::dds_::" +
         ros_type.substr(b + 1) + "_";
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
  if (sc.bridge.localhost) {
    const dds_entity_t d = dds_create_domain(id, kLocalhostConfig);
    // Already made in this process (a robot and a bridge in one test): join it.
    if (d > 0) {
      w->domain_entity_ = Entity(d);
    } else if (d != DDS_RETCODE_PRECONDITION_NOT_MET) {
      return R::Failure({Problem(sc, std::string("cannot make DDS domain ") +
                                         std::to_string(w->domain_) + " on 127.0.0.1: " +
                                         dds_strretcode(d))});
    }
  }
  const dds_entity_t p = dds_create_participant(id, nullptr, nullptr);
  if (p < 0)
    return R::Failure({Problem(sc, std::string("cannot join DDS domain ") +
                                       std::to_string(w->domain_) + ": " + dds_strretcode(p) +
                                       (sc.bridge.localhost
                                            ? ""
                                            : " (discovery: network reads CYCLONEDDS_URI)"))});
  w->participant_ = Entity(p);
  return R(std::move(w));
}

Wire::~Wire() {
  participant_.Reset();
  domain_entity_.Reset();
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
  s.nanosec = static_cast<std::uint32_t>(std::min(999999999.0, std::round((seconds - whole) * 1e9)));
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
