// rtlplan-dds-peer: a third DDS participant for the bridge's tests, as a ROS 2 tool
// would be (`ros2 topic echo` / `ros2 topic pub`), on loopback in one domain.
//
//   rtlplan-dds-peer --domain N [--capture ROS_TOPIC:TYPE]... [--publish ROS_TOPIC:TYPE=VALUE]...
//                    [--count N] [--idle S] [--timeout S] [--out FILE] [--after ROS_TOPIC]
//
// --capture writes, per sample, one JSON line: the DDS topic, the type name the remote
// writer announced in discovery, the sample's serialised bytes as they came (hex,
// encapsulation header included), Cyclone's own decoding of them, and the source
// timestamp; an independent decoder (test/wire/decode.mjs, npm's @foxglove) reads
// the bytes against ROS 2's message definitions and must agree.
// --publish sends VALUE (Bool: true|false; String: the text; PointStamped: x,y,z) once
// a reader matches, after the first sample on --after when given; VALUE @FILE is the
// file's text. TYPE is Bool, String,
// PointStamped, PoseStamped, TwistStamped, WrenchStamped or JointState.
// Stops after --count samples on every captured topic, after --idle s without a sample
// once one came (exit status 0 for both), or after --timeout s (exit status 1).
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "ros2_msgs.h"

namespace {

using Json = nlohmann::json;

const dds_topic_descriptor_t* Descriptor(const std::string& type) {
  if (type == "Bool") return &std_msgs_msg_dds__Bool__desc;
  if (type == "String") return &std_msgs_msg_dds__String__desc;
  if (type == "PointStamped") return &geometry_msgs_msg_dds__PointStamped__desc;
  if (type == "PoseStamped") return &geometry_msgs_msg_dds__PoseStamped__desc;
  if (type == "TwistStamped") return &geometry_msgs_msg_dds__TwistStamped__desc;
  if (type == "WrenchStamped") return &geometry_msgs_msg_dds__WrenchStamped__desc;
  if (type == "JointState") return &sensor_msgs_msg_dds__JointState__desc;
  return nullptr;
}

Json Vec(double x, double y, double z) { return Json{{"x", x}, {"y", y}, {"z", z}}; }
Json Header(const std_msgs_msg_dds__Header_& h) {
  return Json{{"stamp", {{"sec", h.stamp.sec}, {"nanosec", h.stamp.nanosec}}},
              {"frame_id", h.frame_id ? h.frame_id : ""}};
}

// Cyclone's decoding of a sample, as ROS's field names.
Json Fields(const std::string& type, const void* p) {
  if (type == "Bool") return {{"data", static_cast<const std_msgs_msg_dds__Bool_*>(p)->data}};
  if (type == "String") {
    const char* d = static_cast<const std_msgs_msg_dds__String_*>(p)->data;
    return {{"data", d ? d : ""}};
  }
  if (type == "PointStamped") {
    const auto* m = static_cast<const geometry_msgs_msg_dds__PointStamped_*>(p);
    return {{"header", Header(m->header)}, {"point", Vec(m->point.x, m->point.y, m->point.z)}};
  }
  if (type == "PoseStamped") {
    const auto* m = static_cast<const geometry_msgs_msg_dds__PoseStamped_*>(p);
    const auto& o = m->pose.orientation;
    return {{"header", Header(m->header)},
            {"pose",
             {{"position", Vec(m->pose.position.x, m->pose.position.y, m->pose.position.z)},
              {"orientation", {{"x", o.x}, {"y", o.y}, {"z", o.z}, {"w", o.w}}}}}};
  }
  if (type == "TwistStamped") {
    const auto* m = static_cast<const geometry_msgs_msg_dds__TwistStamped_*>(p);
    const auto& l = m->twist.linear;
    const auto& a = m->twist.angular;
    return {{"header", Header(m->header)},
            {"twist", {{"linear", Vec(l.x, l.y, l.z)}, {"angular", Vec(a.x, a.y, a.z)}}}};
  }
  if (type == "WrenchStamped") {
    const auto* m = static_cast<const geometry_msgs_msg_dds__WrenchStamped_*>(p);
    const auto& f = m->wrench.force;
    const auto& t = m->wrench.torque;
    return {{"header", Header(m->header)},
            {"wrench", {{"force", Vec(f.x, f.y, f.z)}, {"torque", Vec(t.x, t.y, t.z)}}}};
  }
  const auto* m = static_cast<const sensor_msgs_msg_dds__JointState_*>(p);
  Json names = Json::array(), pos = Json::array(), vel = Json::array(), eff = Json::array();
  for (std::uint32_t i = 0; i < m->name._length; ++i) names.push_back(m->name._buffer[i]);
  for (std::uint32_t i = 0; i < m->position._length; ++i) pos.push_back(m->position._buffer[i]);
  for (std::uint32_t i = 0; i < m->velocity._length; ++i) vel.push_back(m->velocity._buffer[i]);
  for (std::uint32_t i = 0; i < m->effort._length; ++i) eff.push_back(m->effort._buffer[i]);
  return {{"header", Header(m->header)},
          {"name", names},
          {"position", pos},
          {"velocity", vel},
          {"effort", eff}};
}

struct Endpoint {
  std::string ros_topic, type, value;
  const dds_topic_descriptor_t* desc = nullptr;
  dds_entity_t entity = 0;
  long count = 0;
  bool sent = false;
};

bool Split(const std::string& arg, Endpoint& e, bool with_value) {
  const std::size_t colon = arg.rfind(':', with_value ? arg.find('=') : std::string::npos);
  if (colon == std::string::npos) return false;
  e.ros_topic = arg.substr(0, colon);
  std::string rest = arg.substr(colon + 1);
  if (with_value) {
    const std::size_t eq = rest.find('=');
    if (eq == std::string::npos) return false;
    e.value = rest.substr(eq + 1);
    rest = rest.substr(0, eq);
  }
  e.type = rest;
  e.desc = Descriptor(e.type);
  if (with_value && !e.value.empty() && e.value[0] == '@') {
    std::ifstream f(e.value.substr(1), std::ios::binary);
    e.value.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  return e.desc != nullptr && !e.ros_topic.empty() && e.ros_topic[0] == '/';
}

// As the bridge's localhost discovery: loopback only, no multicast, 127.0.0.1 the peer.
constexpr const char* kConfig =
    "<CycloneDDS><Domain id=\"any\"><General><Interfaces>"
    "<NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
    "<AllowMulticast>false</AllowMulticast></General>"
    "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
    "<MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>"
    "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>";

std::string Hex(const unsigned char* p, std::size_t n) {
  static const char* d = "0123456789abcdef";
  std::string s(2 * n, '0');
  for (std::size_t i = 0; i < n; ++i) {
    s[2 * i] = d[p[i] >> 4];
    s[2 * i + 1] = d[p[i] & 15];
  }
  return s;
}

bool Publish(Endpoint& e) {
  if (e.type == "Bool") {
    std_msgs_msg_dds__Bool_ m{};
    m.data = e.value == "true";
    return dds_write(e.entity, &m) >= 0;
  }
  if (e.type == "String") {
    std_msgs_msg_dds__String_ m{};
    m.data = e.value.data();
    return dds_write(e.entity, &m) >= 0;
  }
  if (e.type == "PointStamped") {
    geometry_msgs_msg_dds__PointStamped_ m{};
    char frame[] = "fr3_link0";
    m.header.frame_id = frame;
    if (std::sscanf(e.value.c_str(), "%lf,%lf,%lf", &m.point.x, &m.point.y, &m.point.z) != 3)
      return false;
    return dds_write(e.entity, &m) >= 0;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  int domain = -1;
  long want = 5;
  double timeout = 30, idle = 0;
  std::string out_path, after;
  std::vector<Endpoint> captures, publishes;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool more = i + 1 < argc;
    Endpoint e;
    if (a == "--domain" && more) {
      domain = std::atoi(argv[++i]);
    } else if (a == "--count" && more) {
      want = std::atol(argv[++i]);
    } else if (a == "--idle" && more) {
      idle = std::atof(argv[++i]);
    } else if (a == "--timeout" && more) {
      timeout = std::atof(argv[++i]);
    } else if (a == "--out" && more) {
      out_path = argv[++i];
    } else if (a == "--after" && more) {
      after = argv[++i];
    } else if (a == "--capture" && more && Split(argv[i + 1], e, false)) {
      captures.push_back(e);
      ++i;
    } else if (a == "--publish" && more && Split(argv[i + 1], e, true)) {
      publishes.push_back(e);
      ++i;
    } else {
      std::cerr << "rtlplan-dds-peer: bad argument '" << a << "' (see the file's comment)\n";
      return 2;
    }
  }
  if (domain < 0 || domain > 232 || want < 1 || !(timeout > 0 && timeout <= 600)) {
    std::cerr << "rtlplan-dds-peer: --domain in [0, 232], --count >= 1, --timeout in (0, 600]\n";
    return 2;
  }
  const dds_entity_t dom = dds_create_domain(static_cast<dds_domainid_t>(domain), kConfig);
  const dds_entity_t pp =
      dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  if (pp < 0) {
    std::cerr << "rtlplan-dds-peer: " << dds_strretcode(pp) << "\n";
    return 2;
  }
  // Readers best effort (they match any writer), history enough for --count.
  dds_qos_t* rq = dds_create_qos();
  dds_qset_reliability(rq, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(rq, DDS_HISTORY_KEEP_LAST, 64);
  dds_qos_t* wq = dds_create_qos();
  dds_qset_reliability(wq, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(wq, DDS_HISTORY_KEEP_LAST, 10);
  for (Endpoint& e : captures) {
    const std::string name = "rt" + e.ros_topic;
    const dds_entity_t t = dds_create_topic(pp, e.desc, name.c_str(), nullptr, nullptr);
    e.entity = dds_create_reader(pp, t, rq, nullptr);
  }
  for (Endpoint& e : publishes) {
    const std::string name = "rt" + e.ros_topic;
    const dds_entity_t t = dds_create_topic(pp, e.desc, name.c_str(), nullptr, nullptr);
    e.entity = dds_create_writer(pp, t, wq, nullptr);
  }
  dds_entity_t after_reader = 0;
  if (!after.empty()) {
    const std::string name = "rt" + after;
    const dds_entity_t t =
        dds_create_topic(pp, &std_msgs_msg_dds__String__desc, name.c_str(), nullptr, nullptr);
    after_reader = dds_create_reader(pp, t, rq, nullptr);
  }
  std::ofstream file;
  if (!out_path.empty()) file.open(out_path);
  std::ostream& out = out_path.empty() ? std::cout : file;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  bool after_seen = after.empty();
  auto last_sample = std::chrono::steady_clock::now();
  bool any_sample = false;
  int status = 1;
  while (std::chrono::steady_clock::now() < deadline) {
    if (!after_seen) {
      std_msgs_msg_dds__String_ s{};
      void* samples[1] = {&s};
      dds_sample_info_t info[1];
      while (dds_take(after_reader, samples, info, 1, 1) > 0)
        after_seen = after_seen || info[0].valid_data;
      dds_sample_free(&s, &std_msgs_msg_dds__String__desc, DDS_FREE_CONTENTS);
    }
    for (Endpoint& e : publishes) {
      dds_publication_matched_status_t m;
      if (!e.sent && after_seen && dds_get_publication_matched_status(e.entity, &m) == 0 &&
          m.current_count > 0) {
        e.sent = Publish(e);
        std::cerr << "rtlplan-dds-peer: published " << e.type << " on rt" << e.ros_topic << "\n";
      }
    }
    for (Endpoint& e : captures) {
      if (e.count >= want) continue;
      ddsi_serdata* sd[1] = {nullptr};
      dds_sample_info_t info[1];
      while (e.count < want && dds_takecdr(e.entity, sd, 1, info, DDS_ANY_STATE) > 0) {
        if (info[0].valid_data) {
          const std::uint32_t size = ddsi_serdata_size(sd[0]);
          std::vector<unsigned char> bytes(size);
          ddsi_serdata_to_ser(sd[0], 0, size, bytes.data());
          std::vector<unsigned char> sample(e.desc->m_size, 0);
          ddsi_serdata_to_sample(sd[0], sample.data(), nullptr, nullptr);
          // The type name the writer announced in discovery.
          std::string type_name;
          dds_builtintopic_endpoint_t* ep =
              dds_get_matched_publication_data(e.entity, info[0].publication_handle);
          if (ep != nullptr) {
            type_name = ep->type_name;
            dds_builtintopic_free_endpoint(ep);
          }
          Json line{{"topic", "rt" + e.ros_topic},
                    {"type", e.type},
                    {"writer_type_name", type_name},
                    {"cdr", Hex(bytes.data(), bytes.size())},
                    {"cyclone", Fields(e.type, sample.data())},
                    {"source_timestamp_ns", info[0].source_timestamp}};
          dds_sample_free(sample.data(), e.desc, DDS_FREE_CONTENTS);
          out << line.dump() << "\n";
          ++e.count;
          any_sample = true;
          last_sample = std::chrono::steady_clock::now();
        }
        ddsi_serdata_unref(sd[0]);
      }
    }
    bool done = true;
    for (const Endpoint& e : captures) done = done && e.count >= want;
    for (const Endpoint& e : publishes) done = done && e.sent;
    if (idle > 0 && any_sample &&
        std::chrono::steady_clock::now() - last_sample > std::chrono::duration<double>(idle))
      done = true;
    if (done) {
      status = 0;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  out.flush();
  if (status != 0) {
    for (const Endpoint& e : captures)
      if (e.count < want)
        std::cerr << "rtlplan-dds-peer: " << e.count << " of " << want << " samples on rt"
                  << e.ros_topic << " within " << timeout << " s\n";
    for (const Endpoint& e : publishes)
      if (!e.sent) std::cerr << "rtlplan-dds-peer: nothing matched rt" << e.ros_topic << "\n";
  }
  // Let reliable samples out before the participant goes.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  dds_delete_qos(rq);
  dds_delete_qos(wq);
  dds_delete(pp);
  if (dom > 0) dds_delete(dom);
  return status;
}
