// The dashboard's server: the page and its data are served, commands are checked
// (malformed, oversized, unknown, out of range: 4xx with a message, and the loop
// goes on), a good command reaches the world, and the stream streams.
#include "rtlplan/dashboard/dashboard.h"

#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "rtlplan/testing/testing.h"

namespace rtlplan::dashboard {
namespace {

std::unique_ptr<Dashboard> Serve() {
  auto sc = runtime::LoadScenarioFile((testing::SourceDir() / "examples/whiteboard.yaml").string());
  EXPECT_TRUE(sc.ok());
  auto runner = runtime::Runner::Create(sc.value());
  EXPECT_TRUE(runner.ok());
  ServeOptions o;
  o.port = 0;
  o.speed = 5.0;
  auto d = std::make_unique<Dashboard>(std::move(runner).value(), o);
  std::string error;
  EXPECT_TRUE(d->Start(&error)) << error;
  return d;
}

TEST(Dashboard, ChecksEveryCommand) {
  auto d = Serve();
  struct Case {
    std::string body;
    int status;
    std::string says;
  };
  const std::vector<Case> cases = {
      {"{not json", 400, "invalid JSON"},
      {"[1, 2]", 400, "'type'"},
      {R"({"type": "teleport"})", 400, "unknown command type 'teleport'"},
      {std::string(5000, ' ') + "{}", 413, "at most 4096 bytes"},
      {R"({"type": "stain", "at": [3.0, 0.0]})", 422, "on the board"},
      {R"({"type": "stain", "at": [0.4]})", 422, "list of 2 numbers"},
      {R"({"type": "stain", "at": [0.4, 0.1], "radius": 7})", 422, "'radius' must lie in"},
      {R"({"type": "push", "force": [1e9, 0, 0]})", 422, "within"},
      {R"({"type": "set", "name": "weather", "value": true})", 422, "not an observation"},
      {R"({"type": "set", "name": "left", "value": "yes"})", 422, "true, false or null"},
      {R"({"type": "speed", "value": 1000})", 422, "must lie in"},
      {R"({"type": "choose", "value": "sideways"})", 422, "left or right"},
  };
  for (const Case& c : cases) {
    const CommandReply r = d->Command(c.body);
    EXPECT_EQ(r.status, c.status) << c.body.substr(0, 60) << " -> " << r.message;
    EXPECT_NE(r.message.find(c.says), std::string::npos) << r.message;
  }
  // Still alive and well: a good command goes through and reaches the world.
  EXPECT_EQ(d->Command(R"({"type": "stain", "at": [0.45, -0.2], "radius": 0.03})").status, 200);
  bool seen = false;
  for (int i = 0; i < 200 && !seen; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    seen = d->State().find("\"stain\"") != std::string::npos;
  }
  EXPECT_TRUE(seen);
  EXPECT_EQ(d->Command(R"({"type": "set", "name": "left", "value": false})").status, 200);
  EXPECT_EQ(d->Command(R"({"type": "pause"})").status, 200);
  EXPECT_EQ(d->Command(R"({"type": "step", "seconds": 0.5})").status, 200);
  EXPECT_EQ(d->Command(R"({"type": "reset"})").status, 200);
  d->Stop();
}

TEST(Dashboard, ServesThePageTheInfoAndTheStreamOverHttp) {
  auto d = Serve();
  httplib::Client client("127.0.0.1", d->port());
  client.set_read_timeout(5, 0);
  const auto page = client.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("rtlplan dashboard"), std::string::npos);
  const auto three = client.Get("/three.module.js");
  ASSERT_TRUE(three);
  EXPECT_EQ(three->status, 200);
  const auto info = client.Get("/api/info");
  ASSERT_TRUE(info);
  const auto j = nlohmann::json::parse(info->body);
  EXPECT_EQ(j["observations"].size(), 4u);
  EXPECT_GT(j["automaton"]["states"].get<int>(), 0);
  // Over HTTP, a bad command is a 4xx, a good one 200.
  const auto bad = client.Post("/api/command", "{\"type\": 3}", "application/json");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
  const auto good =
      client.Post("/api/command", R"({"type": "push", "force": [0, 10, 0]})", "application/json");
  ASSERT_TRUE(good);
  EXPECT_EQ(good->status, 200);
  // The stream: read until two messages came.
  int messages = 0;
  std::string buffer;
  client.Get("/api/stream", [&](const char* data, std::size_t n) {
    buffer.append(data, n);
    std::size_t at;
    while ((at = buffer.find("\n\n")) != std::string::npos) {
      const std::string msg = buffer.substr(0, at);
      buffer.erase(0, at + 2);
      if (msg.rfind("data: ", 0) == 0) {
        const auto s = nlohmann::json::parse(msg.substr(6));
        EXPECT_TRUE(s.contains("behaviour"));
        EXPECT_EQ(s["joints"].size(), 10u);
        ++messages;
      }
    }
    return messages < 2;
  });
  EXPECT_GE(messages, 2);
  d->Stop();
}

}  // namespace
}  // namespace rtlplan::dashboard
