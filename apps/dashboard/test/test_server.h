#pragma once
// For the dashboard's tests: the whiteboard served on a free loopback port, and a
// raw loopback client that sends exactly the bytes it is given and reads what comes
// back, each read bounded by a deadline.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "rtlplan/dashboard/dashboard.h"
#include "rtlplan/testing/testing.h"

namespace rtlplan::dashboard::test {

inline std::unique_ptr<runtime::Runner> ScenarioRunner(const std::string& file) {
  auto sc = runtime::LoadScenarioFile((testing::SourceDir() / file).string());
  EXPECT_TRUE(sc.ok());
  auto runner = runtime::Runner::Create(sc.value());
  EXPECT_TRUE(runner.ok());
  return std::move(runner).value();
}

inline std::unique_ptr<runtime::Runner> WhiteboardRunner() {
  return ScenarioRunner("examples/whiteboard.yaml");
}

/// Options for a test server: any free port, five times real time.
inline ServeOptions TestOptions() {
  ServeOptions o;
  o.port = 0;
  o.speed = 5.0;
  return o;
}

inline std::unique_ptr<Dashboard> Serve(const ServeOptions& o = TestOptions()) {
  auto d = std::make_unique<Dashboard>(WhiteboardRunner(), o);
  std::string error;
  EXPECT_TRUE(d->Start(&error)) << error;
  return d;
}

/// A connection to 127.0.0.1:port; -1 if refused.
inline int Connect(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

inline bool SendAll(int fd, const std::string& data) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::send(fd, data.data() + done, data.size() - done, MSG_NOSIGNAL);
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

/// Reads until the peer closes, `stop` appears in what was read, or the time is up.
inline std::string Read(int fd, std::chrono::milliseconds limit, const std::string& stop = "",
                        bool* closed = nullptr) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + limit;
  std::string got;
  char buf[4096];
  if (closed) *closed = false;
  while (stop.empty() || got.find(stop) == std::string::npos) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(std::max<long long>(left, 0))) <= 0) break;
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) {
      if (closed) *closed = true;
      break;
    }
    got.append(buf, static_cast<std::size_t>(n));
  }
  return got;
}

/// A response as the raw client saw it.
struct RawReply {
  int status = 0;  ///< 0: no response
  std::string head, body;
  std::string Header(const std::string& name) const {
    std::string lower_head = head, key = "\r\n" + name + ":";
    for (char& c : lower_head) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    for (char& c : key) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const std::size_t at = lower_head.find(key);
    if (at == std::string::npos) return "";
    const std::size_t b = head.find_first_not_of(' ', at + key.size());
    return head.substr(b, head.find("\r\n", b) - b);
  }
  std::string Message() const {
    const auto j = nlohmann::json::parse(body, nullptr, false);
    return j.is_object() && j.contains("message") && j["message"].is_string()
               ? j["message"].get<std::string>()
               : "(no JSON message: " + body.substr(0, 80) + ")";
  }
};

inline RawReply ParseReply(const std::string& text) {
  RawReply r;
  const std::size_t end = text.find("\r\n\r\n");
  if (text.rfind("HTTP/1.1 ", 0) != 0 || end == std::string::npos) return r;
  r.status = std::atoi(text.c_str() + 9);
  r.head = text.substr(0, end + 2);
  r.body = text.substr(end + 4);
  return r;
}

/// Sends one request on a new connection and reads the answer until the server closes
/// (requests here say "Connection: close", and every refusal closes).
inline RawReply Exchange(int port, const std::string& request,
                         std::chrono::milliseconds limit = std::chrono::milliseconds(5000)) {
  const int fd = Connect(port);
  if (fd < 0) return {};
  SendAll(fd, request);
  const RawReply r = ParseReply(Read(fd, limit));
  ::close(fd);
  return r;
}

inline std::string HostOf(int port) { return "127.0.0.1:" + std::to_string(port); }

/// The token the page carries, read from the page as a browser would.
inline std::string PageToken(int port) {
  const RawReply page =
      Exchange(port, "GET / HTTP/1.1\r\nHost: " + HostOf(port) + "\r\nConnection: close\r\n\r\n");
  const std::string slot = "<meta name=\"rtlplan-token\" content=\"";
  const std::size_t at = page.body.find(slot);
  if (at == std::string::npos) return "";
  const std::size_t b = at + slot.size();
  return page.body.substr(b, page.body.find('"', b) - b);
}

/// A POST /api/command as the page sends it, with `extra` header lines (each "\r\n"-ended).
inline std::string CommandRequest(int port, const std::string& body, const std::string& token,
                                  const std::string& extra = "",
                                  const std::string& content_type = "application/json") {
  std::string r = "POST /api/command HTTP/1.1\r\nHost: " + HostOf(port) + "\r\n";
  if (!content_type.empty()) r += "Content-Type: " + content_type + "\r\n";
  if (!token.empty()) r += "X-Rtlplan-Token: " + token + "\r\n";
  return r + extra + "Content-Length: " + std::to_string(body.size()) +
         "\r\nConnection: close\r\n\r\n" + body;
}

/// The simulated time of the latest state.
inline double StateTime(const Dashboard& d) {
  const auto j = nlohmann::json::parse(d.State(), nullptr, false);
  return j.is_object() && j.contains("t") ? j["t"].get<double>() : -1.0;
}

/// True once the latest state says the loop is paused (within a few seconds).
inline bool BecomesPaused(const Dashboard& d) {
  for (int i = 0; i < 300; ++i) {
    const auto j = nlohmann::json::parse(d.State(), nullptr, false);
    if (j.is_object() && j.value("paused", false)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

/// True if the loop runs on: simulated time advances within a few seconds.
inline bool LoopRuns(const Dashboard& d) {
  const double t0 = StateTime(d);
  for (int i = 0; i < 300; ++i) {
    if (StateTime(d) > t0 + 0.05) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

}  // namespace rtlplan::dashboard::test
