// The dashboard against hostile clients, on loopback only: another site's
// page in the operator's browser (cross-origin commands, DNS rebinding, text/plain
// bodies, no token), and clients that hold or starve the server (held event
// streams, slow and idle connections, oversized and malformed bodies, odd paths).
// Every count and every wait is bounded; the only time bound asserted is the
// issue's own: /api/info still answers within 1 s.
// First: Eigen (through the dashboard's header) before httplib.h, whose <resolv.h>
// defines a macro `_res` that Eigen uses as a name.
#include "test_server.h"
//
#include <gtest/gtest.h>
#include <httplib.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

namespace rtlplan::dashboard {
namespace {

using std::chrono::milliseconds;
using test::CommandRequest;
using test::Exchange;
using test::HostOf;
using test::RawReply;

// GET /api/info with 1 s to connect and 1 s to read: the server must answer at all.
bool InfoAnswersWithinOneSecond(int port) {
  httplib::Client client("127.0.0.1", port);
  client.set_connection_timeout(1, 0);
  client.set_read_timeout(1, 0);
  client.set_write_timeout(1, 0);
  const auto r = client.Get("/api/info");
  return r && r->status == 200 && r->body.find("\"automaton\"") != std::string::npos;
}

std::string Get(const std::string& target, const std::string& host, const std::string& extra = "") {
  return "GET " + target + " HTTP/1.1\r\nHost: " + host + "\r\n" + extra +
         "Connection: close\r\n\r\n";
}

// Opens an event stream and reads its head; the socket, or -1 with `reply` set.
int OpenStream(int port, const std::string& token, RawReply* reply = nullptr) {
  const int fd = test::Connect(port);
  test::SendAll(fd, "GET /api/stream?token=" + token + " HTTP/1.1\r\nHost: " + HostOf(port) +
                        "\r\nAccept: text/event-stream\r\n\r\n");
  const std::string got = test::Read(fd, milliseconds(3000), "data: ");
  const RawReply r = test::ParseReply(got);
  if (reply) *reply = r;
  if (r.status != 200 || got.find("data: ") == std::string::npos) {
    ::close(fd);
    return -1;
  }
  return fd;
}

TEST(DashboardHostileClient, RefusesCommandsFromAnotherSite) {
  auto d = test::Serve();
  const int port = d->port();
  const std::string token = test::PageToken(port);
  ASSERT_EQ(token.size(), 32u);
  const std::string pause = R"({"type": "pause"})";
  struct Case {
    std::string headers;
    std::string says;
  };
  const std::vector<Case> cases = {
      {"Origin: http://evil.example\r\n", "cross-origin"},
      {"Origin: http://localhost:3000\r\n", "cross-origin"},  // same site, other port
      {"Origin: null\r\n", "cross-origin"},
      {"Origin: http://" + HostOf(port) + "\r\nOrigin: http://evil.example\r\n", "cross-origin"},
      {"Sec-Fetch-Site: cross-site\r\n", "cross-site"},
      {"Sec-Fetch-Site: same-site\r\n", "cross-site"},
  };
  for (const Case& c : cases) {
    const RawReply r = Exchange(port, CommandRequest(port, pause, token, c.headers));
    EXPECT_EQ(r.status, 403) << c.headers;
    EXPECT_NE(r.Message().find(c.says), std::string::npos) << r.Message();
  }
  // None of them paused the loop.
  EXPECT_TRUE(test::LoopRuns(*d));
  // The page's own request (same origin) goes through.
  const RawReply own = Exchange(port, CommandRequest(port, pause, token,
                                                     "Origin: http://" + HostOf(port) +
                                                         "\r\nSec-Fetch-Site: same-origin\r\n"));
  EXPECT_EQ(own.status, 200) << own.body;
  EXPECT_TRUE(test::BecomesPaused(*d));
  d->Stop();
}

TEST(DashboardHostileClient, RefusesHostNamesItWasNotStartedFor) {
  ServeOptions o = test::TestOptions();
  o.allowed_hosts = {"robot.lab"};
  auto d = test::Serve(o);
  const int port = d->port();
  const std::string p = ":" + std::to_string(port);
  // A DNS-rebinding page: its own name, now resolving to 127.0.0.1.
  for (const std::string& host :
       std::vector<std::string>{"evil.example" + p, "evil.example", "127.0.0.1:1" + p,
                                "localhost.evil.example" + p, "0.0.0.0" + p, "127.0.0.1"}) {
    for (const char* target : {"/", "/api/info", "/app.js"}) {
      const RawReply r = Exchange(port, Get(target, host));
      EXPECT_EQ(r.status, 421) << host << target;
      EXPECT_NE(r.Message().find("does not answer to the host"), std::string::npos) << r.body;
      EXPECT_EQ(r.body.find("rtlplan dashboard"), std::string::npos);
    }
  }
  const std::string token = test::PageToken(port);
  std::string rebound = CommandRequest(port, R"({"type": "pause"})", token);
  rebound.replace(rebound.find(HostOf(port)), HostOf(port).size(), "evil.example" + p);
  EXPECT_EQ(Exchange(port, rebound).status, 421);
  EXPECT_EQ(Exchange(port, "GET /api/info HTTP/1.1\r\nConnection: close\r\n\r\n").status, 400);
  EXPECT_EQ(Exchange(port, Get("/api/info", HostOf(port), "Host: evil.example\r\n")).status, 400);
  // The names it was started for answer.
  for (const std::string& host : std::vector<std::string>{
           HostOf(port), "localhost" + p, "LocalHost" + p, "[::1]" + p, "robot.lab" + p})
    EXPECT_EQ(Exchange(port, Get("/api/info", host)).status, 200) << host;
  EXPECT_TRUE(test::LoopRuns(*d));
  d->Stop();
}

TEST(DashboardHostileClient, RefusesCommandsThatAreNotJson) {
  auto d = test::Serve();
  const int port = d->port();
  const std::string token = test::PageToken(port);
  const std::string pause = R"({"type": "pause"})";
  for (const char* type : {"text/plain", "application/x-www-form-urlencoded",
                           "multipart/form-data; boundary=x", "application/jsonx", ""}) {
    const RawReply r = Exchange(port, CommandRequest(port, pause, token, "", type));
    EXPECT_EQ(r.status, 415) << type;
    EXPECT_NE(r.Message().find("application/json"), std::string::npos) << r.body;
  }
  EXPECT_TRUE(test::LoopRuns(*d));
  EXPECT_EQ(
      Exchange(port, CommandRequest(port, pause, token, "", "Application/JSON; charset=utf-8"))
          .status,
      200);
  d->Stop();
}

TEST(DashboardHostileClient, RefusesCommandsAndStreamsWithoutThePageToken) {
  auto d = test::Serve();
  const int port = d->port();
  const std::string token = test::PageToken(port);
  ASSERT_EQ(token.size(), 32u);
  // Another server has another token.
  auto other = test::Serve();
  EXPECT_NE(test::PageToken(other->port()), token);
  other->Stop();
  const std::string pause = R"({"type": "pause"})";
  std::string wrong = token;
  wrong[0] = wrong[0] == 'a' ? 'b' : 'a';
  for (const std::string& t : {std::string(), wrong, token + "0", token.substr(1)}) {
    const RawReply r = Exchange(port, CommandRequest(port, pause, t));
    EXPECT_EQ(r.status, 403) << t;
    EXPECT_NE(r.Message().find("X-Rtlplan-Token"), std::string::npos) << r.body;
  }
  EXPECT_TRUE(test::LoopRuns(*d));
  // The stream too shows the loop only to the page.
  RawReply refused;
  EXPECT_LT(OpenStream(port, wrong, &refused), 0);
  EXPECT_EQ(refused.status, 403);
  const int fd = OpenStream(port, token);
  EXPECT_GE(fd, 0);
  ::close(fd);
  EXPECT_EQ(Exchange(port, CommandRequest(port, pause, token)).status, 200);
  EXPECT_TRUE(test::BecomesPaused(*d));
  d->Stop();
}

TEST(DashboardHostileClient, HeldEventStreamsLeaveTheServerFree) {
  ServeOptions o = test::TestOptions();
  o.max_streams = 24;
  auto d = test::Serve(o);
  const int port = d->port();
  const std::string token = test::PageToken(port);
  // 20 streams held open (the old server had 8 threads for everything).
  std::vector<int> streams;
  for (int i = 0; i < 20; ++i) {
    const int fd = OpenStream(port, token);
    ASSERT_GE(fd, 0) << "stream " << i;
    streams.push_back(fd);
  }
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(InfoAnswersWithinOneSecond(port)) << k;
  EXPECT_EQ(Exchange(port, CommandRequest(port, R"({"type": "speed", "value": 2})", token)).status,
            200);
  // Up to the limit, then a clear refusal.
  for (int i = 20; i < o.max_streams; ++i) {
    const int fd = OpenStream(port, token);
    ASSERT_GE(fd, 0) << "stream " << i;
    streams.push_back(fd);
  }
  RawReply refused;
  EXPECT_LT(OpenStream(port, token, &refused), 0);
  EXPECT_EQ(refused.status, 503);
  EXPECT_NE(refused.Message().find("at most 24 event streams"), std::string::npos) << refused.body;
  EXPECT_TRUE(InfoAnswersWithinOneSecond(port));
  // A closed stream gives its place back.
  ::close(streams.back());
  streams.pop_back();
  int again = -1;
  for (int i = 0; i < 40 && again < 0; ++i) {
    std::this_thread::sleep_for(milliseconds(50));
    again = OpenStream(port, token);
  }
  EXPECT_GE(again, 0);
  streams.push_back(again);
  // The streams still stream.
  for (const int fd : streams)
    EXPECT_NE(test::Read(fd, milliseconds(2000), "data: {").find("data: {"), std::string::npos);
  for (const int fd : streams) ::close(fd);
  d->Stop();
}

TEST(DashboardHostileClient, SlowClientsDoNotStallTheServerAndAreDropped) {
  ServeOptions o = test::TestOptions();
  o.request_timeout_ms = 1000;
  o.idle_timeout_ms = 1000;
  auto d = test::Serve(o);
  const int port = d->port();
  // Ten clients trickle a request, a byte per 50 ms each; ten more say nothing.
  const std::string request =
      Get("/api/info", HostOf(port), "X-Slow: " + std::string(200, 'z') + "\r\n");
  std::vector<int> slow, idle;
  for (int i = 0; i < 10; ++i) {
    slow.push_back(test::Connect(port));
    idle.push_back(test::Connect(port));
  }
  std::vector<bool> dropped(slow.size(), false);
  std::vector<std::string> heard(slow.size());
  bool info_checked = false;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t sent = 0; sent < request.size() && sent < 80; ++sent) {  // 80 x 50 ms = 4 s
    for (std::size_t i = 0; i < slow.size(); ++i) {
      if (dropped[i]) continue;
      if (::send(slow[i], &request[sent], 1, MSG_NOSIGNAL) != 1) dropped[i] = true;
      bool closed = false;
      heard[i] += test::Read(slow[i], milliseconds(0), "", &closed);
      dropped[i] = dropped[i] || closed;
    }
    // While they trickle, the server answers others.
    if (!info_checked && std::chrono::steady_clock::now() - start > milliseconds(300)) {
      for (int k = 0; k < 3; ++k) EXPECT_TRUE(InfoAnswersWithinOneSecond(port)) << k;
      info_checked = true;
    }
    if (std::all_of(dropped.begin(), dropped.end(), [](bool x) { return x; })) break;
    std::this_thread::sleep_for(milliseconds(50));
  }
  EXPECT_TRUE(info_checked);
  // Every slow client was dropped, well before it could finish, and told why.
  for (std::size_t i = 0; i < slow.size(); ++i) {
    bool closed = false;
    heard[i] += test::Read(slow[i], milliseconds(2000), "", &closed);
    EXPECT_TRUE(dropped[i] || closed) << "slow client " << i << " still connected";
    EXPECT_EQ(test::ParseReply(heard[i]).status, 408) << heard[i].substr(0, 200);
    ::close(slow[i]);
  }
  // The idle ones are dropped too, and the server still answers.
  for (const int fd : idle) {
    bool closed = false;
    test::Read(fd, milliseconds(3000), "", &closed);
    EXPECT_TRUE(closed);
    ::close(fd);
  }
  EXPECT_TRUE(InfoAnswersWithinOneSecond(port));
  d->Stop();
}

TEST(DashboardHostileClient, RefusesConnectionsBeyondTheLimitAndRecovers) {
  ServeOptions o = test::TestOptions();
  o.max_connections = 4;
  auto d = test::Serve(o);
  const int port = d->port();
  std::vector<int> held;
  for (int i = 0; i < 4; ++i) held.push_back(test::Connect(port));
  const RawReply refused = Exchange(port, Get("/api/info", HostOf(port)));
  EXPECT_EQ(refused.status, 503);
  EXPECT_NE(refused.Message().find("too many connections"), std::string::npos) << refused.body;
  EXPECT_EQ(refused.Header("X-Frame-Options"), "DENY");
  for (const int fd : held) ::close(fd);
  bool answered = false;
  for (int i = 0; i < 40 && !answered; ++i) {
    std::this_thread::sleep_for(milliseconds(50));
    answered = InfoAnswersWithinOneSecond(port);
  }
  EXPECT_TRUE(answered);
  d->Stop();
}

TEST(DashboardHostileClient, RefusesAnOversizedBodyHoweverSentWithoutReadingItAll) {
  auto d = test::Serve();
  const int port = d->port();
  const std::string token = test::PageToken(port);
  const std::string head = "POST /api/command HTTP/1.1\r\nHost: " + HostOf(port) +
                           "\r\nContent-Type: application/json\r\nX-Rtlplan-Token: " + token +
                           "\r\nConnection: close\r\n";
  // One chunk that declares 50 MiB, of which 20 KiB come: a server reading it whole
  // would wait for the rest until its deadline (408), not answer 413.
  {
    const RawReply r = Exchange(
        port, head + "Transfer-Encoding: chunked\r\n\r\n3200000\r\n" + std::string(20000, ' '));
    EXPECT_EQ(r.status, 413);
    EXPECT_NE(r.Message().find("at most 16384 bytes"), std::string::npos) << r.body;
  }
  // Twenty chunks of 1 KiB: the cap counts the body, not a chunk.
  {
    std::string chunks;
    for (int i = 0; i < 20; ++i) chunks += "400\r\n" + std::string(1024, ' ') + "\r\n";
    const RawReply r = Exchange(port, head + "Transfer-Encoding: chunked\r\n\r\n" + chunks);
    EXPECT_EQ(r.status, 413);
    EXPECT_NE(r.Message().find("at most 16384 bytes"), std::string::npos) << r.body;
  }
  // A declared length over the cap is refused before any of the body is read.
  {
    const RawReply r = Exchange(port, head + "Content-Length: 52428800\r\n\r\n");
    EXPECT_EQ(r.status, 413);
    EXPECT_NE(r.Message().find("declares 52428800"), std::string::npos) << r.body;
  }
  // Also behind "Expect: 100-continue" (no 100 for it).
  {
    const RawReply r =
        Exchange(port, head + "Expect: 100-continue\r\nContent-Length: 52428800\r\n\r\n");
    EXPECT_EQ(r.status, 413);
  }
  EXPECT_TRUE(test::LoopRuns(*d));
  // Just under the cap, chunked, it is a command like any other.
  {
    const std::string body = R"({"type": "pause"})" + std::string(16000, ' ');
    std::string chunks;
    for (std::size_t at = 0; at < body.size(); at += 1000) {
      const std::string part = body.substr(at, 1000);
      char size[16];
      std::snprintf(size, sizeof size, "%zx\r\n", part.size());
      chunks += size + part + "\r\n";
    }
    const RawReply r =
        Exchange(port, head + "Transfer-Encoding: chunked\r\n\r\n" + chunks + "0\r\n\r\n");
    EXPECT_EQ(r.status, 200) << r.body;
  }
  EXPECT_TRUE(test::BecomesPaused(*d));
  d->Stop();
}

TEST(DashboardHostileClient, RefusesAmbiguousFramingWith400) {
  auto d = test::Serve();
  const int port = d->port();
  const std::string token = test::PageToken(port);
  const std::string head = "POST /api/command HTTP/1.1\r\nHost: " + HostOf(port) +
                           "\r\nContent-Type: application/json\r\nX-Rtlplan-Token: " + token +
                           "\r\nConnection: close\r\n";
  const std::string pause = R"({"type": "pause"})";
  const std::string n = std::to_string(pause.size());
  struct Case {
    std::string request;
    int status;
    std::string says;
  };
  const std::vector<Case> cases = {
      {head + "Content-Length: abc\r\n\r\n" + pause, 400, "Content-Length"},
      {head + "Content-Length: -1\r\n\r\n" + pause, 400, "Content-Length"},
      {head + "Content-Length: +" + n + "\r\n\r\n" + pause, 400, "Content-Length"},
      {head + "Content-Length: " + n + ", " + n + "\r\n\r\n" + pause, 400, "Content-Length"},
      {head + "Content-Length: 1e3\r\n\r\n" + pause, 400, "Content-Length"},
      {head + "Content-Length: 99999999999999999999999\r\n\r\n" + pause, 400, "Content-Length"},
      {head + "Content-Length: " + n + "\r\nContent-Length: " + n + "\r\n\r\n" + pause, 400,
       "at most one Content-Length"},
      {head + "Content-Length: " + n + "\r\nTransfer-Encoding: chunked\r\n\r\n" + pause, 400,
       "not both"},
      {head + "Transfer-Encoding: gzip\r\n\r\n" + pause, 400, "Transfer-Encoding"},
      {head + "Transfer-Encoding: gzip, chunked\r\n\r\n" + pause, 400, "Transfer-Encoding"},
      {head + "Transfer-Encoding: chunked\r\nTransfer-Encoding: chunked\r\n\r\n" + pause, 400,
       "Transfer-Encoding"},
      {head + "Transfer-Encoding: chunked\r\n\r\nzz\r\n" + pause + "\r\n0\r\n\r\n", 400,
       "could not be read"},
      {head + "\r\n" + pause, 411, "Content-Length"},
      {head + "Content-Encoding: gzip\r\nContent-Length: " + n + "\r\n\r\n" + pause, 415,
       "compressed"},
      {"GET /api/info HTTP/1.1\r\nHost: " + HostOf(port) +
           "\r\nContent-Length: 5\r\nConnection: close\r\n\r\nhello",
       400, "no body"},
      {"PUT /api/command HTTP/1.1\r\nHost: " + HostOf(port) + "\r\nContent-Length: " + n +
           "\r\nConnection: close\r\n\r\n" + pause,
       405, "not served"},
      {"OPTIONS /api/command HTTP/1.1\r\nHost: " + HostOf(port) +
           "\r\nOrigin: http://evil.example\r\nConnection: close\r\n\r\n",
       403, "cross-origin"},
  };
  for (const Case& c : cases) {
    const RawReply r = Exchange(port, c.request);
    EXPECT_EQ(r.status, c.status) << c.request.substr(0, 400);
    EXPECT_NE(r.Message().find(c.says), std::string::npos) << r.body;
    EXPECT_EQ(r.Header("Content-Type"), "application/json");
  }
  EXPECT_TRUE(test::LoopRuns(*d));
  d->Stop();
}

TEST(DashboardHostileClient, ServesOnlyThePagesFilesWithTheirTypes) {
  auto d = test::Serve();
  const int port = d->port();
  const std::string host = HostOf(port);
  for (const std::string& path : std::vector<std::string>{"/index.html%00.js",
                                                          "/app.js%00",
                                                          "/%00",
                                                          "/index.html%00",
                                                          "/../CMakeLists.txt",
                                                          "/%2e%2e/%2e%2e/etc/passwd",
                                                          "/web/app.js",
                                                          "/app.js/",
                                                          "//app.js",
                                                          "/APP.JS",
                                                          "/node_modules/three/package.json",
                                                          "/e2e.test.mjs",
                                                          "/package.json",
                                                          "/api",
                                                          "/api/info/",
                                                          "/index.html/.js",
                                                          "/three.module.js",
                                                          "/src/main.js",
                                                          "/api/recording/0",
                                                          std::string("/index.html\0.js", 15)}) {
    const RawReply r = Exchange(port, Get(path, host));
    EXPECT_TRUE(r.status == 404 || r.status == 400) << path << " -> " << r.status;
    EXPECT_EQ(r.body.find("rtlplan dashboard"), std::string::npos) << path;
    EXPECT_EQ(r.Header("Content-Type"), "application/json") << path;
    EXPECT_EQ(r.Header("X-Content-Type-Options"), "nosniff") << path;
  }
  struct File {
    std::string path, type, has;
  };
  for (const File& f :
       std::vector<File>{{"/", "text/html; charset=utf-8", "rtlplan dashboard"},
                         {"/index.html", "text/html; charset=utf-8", "rtlplan dashboard"},
                         {"/app.js", "text/javascript; charset=utf-8", "EventSource"},
                         {"/style.css", "text/css; charset=utf-8", "body"},
                         {"/app.css", "text/css; charset=utf-8", "u-legend"},
                         {"/elk-worker.min.js", "text/javascript; charset=utf-8", "onmessage"}}) {
    const RawReply r = Exchange(port, Get(f.path, host));
    EXPECT_EQ(r.status, 200) << f.path;
    EXPECT_EQ(r.Header("Content-Type"), f.type) << f.path;
    EXPECT_NE(r.body.find(f.has), std::string::npos) << f.path;
  }
  // Every response, refusals included, may not be framed or sniffed, nor run others' scripts.
  for (const std::string& req :
       {Get("/", host), Get("/api/info", host), Get("/nothing", host), Get("/", "evil.example")}) {
    const RawReply r = Exchange(port, req);
    EXPECT_EQ(r.Header("X-Frame-Options"), "DENY") << req;
    EXPECT_EQ(r.Header("X-Content-Type-Options"), "nosniff") << req;
    EXPECT_EQ(r.Header("Referrer-Policy"), "no-referrer") << req;
    const std::string csp = r.Header("Content-Security-Policy");
    EXPECT_NE(csp.find("script-src 'self'"), std::string::npos) << csp;
    EXPECT_NE(csp.find("default-src 'none'"), std::string::npos) << csp;
    EXPECT_NE(csp.find("frame-ancestors 'none'"), std::string::npos) << csp;
  }
  // A cross-site link may open the page, and only the page.
  const std::string link = "Sec-Fetch-Site: cross-site\r\nSec-Fetch-Mode: navigate\r\n";
  EXPECT_EQ(Exchange(port, Get("/", host, link)).status, 200);
  EXPECT_EQ(Exchange(port, Get("/api/info", host, link)).status, 403);
  // No partial content: a list of ranges cannot multiply a file.
  std::string ranges = "Range: bytes=0-";
  for (int i = 0; i < 500; ++i) ranges += ",0-";
  const RawReply whole = Exchange(port, Get("/app.js", host, ranges + "\r\n"));
  EXPECT_EQ(whole.status, 200);
  EXPECT_EQ(whole.Header("Content-Length"), std::to_string(whole.body.size()));
  EXPECT_LT(whole.body.size(), 4u << 20);
  // Compressed with gzip when asked, never with brotli (httplib's brotli takes seconds).
  const RawReply br = Exchange(port, Get("/app.js", host, "Accept-Encoding: br, gzip\r\n"));
  EXPECT_EQ(br.status, 200);
  EXPECT_EQ(br.Header("Content-Encoding"), "gzip");
  EXPECT_LT(br.body.size(), whole.body.size() / 2);
  EXPECT_EQ(
      Exchange(port, Get("/app.js", host, "Accept-Encoding: br\r\n")).Header("Content-Encoding"),
      "");
  d->Stop();
}

}  // namespace
}  // namespace rtlplan::dashboard
