// The dashboard's server: the page and its data are served, commands are checked
// (malformed, oversized, unknown, out of range: 4xx with a message, and the loop
// goes on), a good command reaches the world, the stream streams, and bad serve
// options are refused before anything runs. The hostile clients are in
// hostile_client_test.cc.
#include "rtlplan/dashboard/dashboard.h"

#include <gtest/gtest.h>
#include <httplib.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

#include "test_server.h"

namespace rtlplan::dashboard {
namespace {

using test::Serve;

// Stains drawn within 1 cm of (x, y) in the latest state.
int StainsAt(const Dashboard& d, double x, double y) {
  const auto s = nlohmann::json::parse(d.State(), nullptr, false);
  int n = 0;
  if (!s.is_object() || !s.contains("visuals")) return 0;
  for (const auto& v : s["visuals"])
    if (v["role"] == "stain" &&
        std::hypot(v["p"][0].get<double>() - x, v["p"][1].get<double>() - y) < 0.01)
      ++n;
  return n;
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
      {std::string(17000, ' ') + "{}", 413, "at most 16384 bytes"},
      {std::string(16000, '['), 400, "invalid JSON"},     // deep, within the cap
      {"{\"type\": \"\xff\xfe\"}", 400, "invalid JSON"},  // not UTF-8, and quoted back
      {R"({"type": "event", "event": {"stain": [3.0, 0.0]}})", 422, "on the board"},
      {R"({"type": "event", "event": {"stain": [0.4]}})", 422, "list of 2 numbers"},
      {R"({"type": "event", "event": {"stain": [0.4, 0.1], "radius": 7}})", 422,
       "'radius' must lie in"},
      {R"({"type": "event", "event": {"push": [1e9, 0, 0]}})", 422,
       "must hold numbers in [-200, 200]"},
      {R"({"type": "event", "event": {"push": [1, 0, 0], "stain": [0.4, 0.1]}})", 422,
       "an event does one thing"},
      {R"({"type": "event", "event": {"jump": 1}})", 422, "unknown event key 'jump'"},
      {R"({"type": "event", "event": {"enter": "person"}})", 422, "no person 'person'"},
      {R"({"type": "event", "event": {"choose": "sideways"}})", 422, "no choice of the scene"},
      {R"({"type": "event", "event": {"choose": "left", "t": 3}})", 422, "'choose' takes no 't'"},
      {R"({"type": "event", "event": [1]})", 422, "an event command carries"},
      {R"({"type": "observe", "name": "weather", "value": true})", 422, "not an observation"},
      {R"({"type": "observe", "name": "left", "value": "yes"})", 422, "true, false or null"},
      {R"({"type": "speed", "value": 1000})", 422, "must lie in"},
      {R"({"type": "speed", "value": 0})", 422, "must lie in [0.05, 20]"},
      {R"({"type": "speed", "value": -1})", 422, "must lie in [0.05, 20]"},
      {R"({"type": "speed", "value": 1e999})", 400, "number overflow"},
      {R"({"type": "speed", "value": "fast"})", 422, "must be a number"},
      {R"({"type": "speed"})", 422, "is required"},
      // nlohmann keeps the last of two keys: this one would have reset.
      {R"({"type":"pause","type":"reset"})", 400, "the key 'type' is given twice"},
      {R"({"type": "pause", "\u0074ype": "reset"})", 400, "the key 'type' is given twice"},
      {R"({"type": "event", "event": {"push": [1, 0, 0], "push": [0, 0, 9]}})", 400,
       "the key 'push' is given twice"},
      {R"({"type": "pause", "now": true})", 400, "a 'pause' command has no field 'now'"},
      {R"({"type": "speed", "value": 2, "units": "x"})", 400, "has no field 'units'"},
  };
  for (const Case& c : cases) {
    const CommandReply r = d->Command(c.body);
    EXPECT_EQ(r.status, c.status) << c.body.substr(0, 60) << " -> " << r.message;
    EXPECT_NE(r.message.find(c.says), std::string::npos) << r.message;
    EXPECT_FALSE(nlohmann::json::parse(r.message, nullptr, false).is_discarded()) << r.message;
  }
  // Still alive and well: a good command goes through and reaches the world: a
  // stain is drawn where it was dropped (the scenario has none there).
  EXPECT_EQ(StainsAt(*d, 0.45, -0.2), 0);
  EXPECT_EQ(
      d->Command(R"({"type": "event", "event": {"stain": [0.45, -0.2], "radius": 0.03}})").status,
      200);
  bool seen = false;
  for (int i = 0; i < 200 && !seen; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    seen = StainsAt(*d, 0.45, -0.2) == 1;
  }
  EXPECT_TRUE(seen);
  EXPECT_EQ(d->Command(R"({"type": "observe", "name": "left", "value": false})").status, 200);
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
  const auto bundle = client.Get("/app.js");
  ASSERT_TRUE(bundle);
  EXPECT_EQ(bundle->status, 200);
  const auto info = client.Get("/api/info");
  ASSERT_TRUE(info);
  const auto j = nlohmann::json::parse(info->body);
  EXPECT_EQ(j["observations"].size(), 4u);
  EXPECT_GT(j["automaton"]["states"].get<int>(), 0);
  // Over HTTP, with the page's token, a bad command is a 4xx, a good one 200; the
  // speed is range-checked there too.
  const std::string token = test::PageToken(d->port());
  ASSERT_EQ(token.size(), 32u);
  const httplib::Headers with_token = {{"X-Rtlplan-Token", token}};
  const auto bad = client.Post("/api/command", with_token, "{\"type\": 3}", "application/json");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
  const std::vector<std::pair<std::string, int>> speeds = {
      {R"({"type": "speed", "value": 0})", 422},
      {R"({"type": "speed", "value": -2})", 422},
      {R"({"type": "speed", "value": 1e400})", 400},  // no JSON double holds it
  };
  for (const auto& [speed, status] : speeds) {
    const auto r = client.Post("/api/command", with_token, speed, "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, status) << speed << " -> " << r->body;
  }
  const auto good =
      client.Post("/api/command", with_token, R"({"type": "event", "event": {"push": [0, 10, 0]}})",
                  "application/json");
  ASSERT_TRUE(good);
  EXPECT_EQ(good->status, 200);
  // The stream: read until two messages came.
  int messages = 0;
  std::string buffer;
  client.Get("/api/stream?token=" + token, [&](const char* data, std::size_t n) {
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

// The live episode's notes are kept apart from the frames (a slow reader skips frames,
// not notes): every switch is in /api/notes with the planner's reason, numbered; the
// frames say how far the notes go and carry none themselves; a reset starts them again.
TEST(Dashboard, KeepsEveryNoteOfTheLiveEpisodeForThePage) {
  auto d = Serve();
  httplib::Client client("127.0.0.1", d->port());
  // The scenario chooses the left half at 0 s: a switch to wleft.
  nlohmann::json notes;
  for (int i = 0; i < 200; ++i) {
    notes = nlohmann::json::parse(client.Get("/api/notes?since=0")->body);
    if (!notes["switches"].empty() && !notes["events"].empty()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_FALSE(notes["switches"].empty());
  EXPECT_EQ(notes["switches"][0]["to"], "wleft");
  EXPECT_NE(notes["switches"][0]["reason"].get<std::string>().find("takes edge"),
            std::string::npos);
  EXPECT_EQ(notes["events"][0]["kind"], "choose");
  const auto seq = notes["seq"].get<std::uint64_t>();
  EXPECT_GE(seq, 2u);
  const auto later =
      nlohmann::json::parse(client.Get("/api/notes?since=" + std::to_string(seq))->body);
  EXPECT_GE(later["seq"].get<std::uint64_t>(), seq);
  if (later["seq"] == seq) {
    EXPECT_TRUE(later["switches"].empty() && later["events"].empty());
  }
  const auto frame = nlohmann::json::parse(d->State());
  EXPECT_GE(frame["notes_seq"].get<std::uint64_t>(), seq);
  EXPECT_EQ(frame["episode"], notes["episode"]);
  EXPECT_FALSE(frame.contains("switches") || frame.contains("events") || frame.contains("reaches"));
  for (const char* bad :
       {"/api/notes?since=-1", "/api/notes?since=abc", "/api/notes?since=99999999999999999999"})
    EXPECT_EQ(client.Get(bad)->status, 400) << bad;
  // A reset: a new episode, its notes from the start.
  EXPECT_EQ(d->Command(R"({"type": "reset"})").status, 200);
  nlohmann::json again;
  for (int i = 0; i < 200; ++i) {
    again = nlohmann::json::parse(client.Get("/api/notes?since=0")->body);
    if (again["episode"] != notes["episode"] && !again["switches"].empty()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_NE(again["episode"], notes["episode"]);
  ASSERT_FALSE(again["switches"].empty());
  EXPECT_LT(again["switches"][0]["t"].get<double>(), 0.1)
      << "the new episode's notes start at its start";
  d->Stop();
}

// A page that connects late still draws the episode from its start: /api/history has
// one sample per frame from t = 0, within its bound however long the run (thinned:
// every other one dropped, the spacing doubled), and a reset starts it again.
TEST(Dashboard, GivesALatePageTheEpisodeFromItsStartWithinItsBound) {
  ServeOptions o = test::TestOptions();
  o.speed = 20;
  o.frame_rate = 120;
  o.max_history = 64;
  auto d = Serve(o);
  httplib::Client client("127.0.0.1", d->port());
  // 40 s of the run at 120 frames a second of 20 s each: about 240 frames, thinned twice.
  for (int i = 0; i < 1000 && d->Stats().sim_seconds < 40; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_GE(d->Stats().sim_seconds, 40);
  const auto got = client.Get("/api/history");
  ASSERT_TRUE(got);
  EXPECT_EQ(got->status, 200);
  const auto h = nlohmann::json::parse(got->body);
  const auto& samples = h["samples"];
  ASSERT_GE(samples.size(), 16u);
  EXPECT_LE(samples.size(), 64u);
  EXPECT_GT(h["spacing"].get<double>(), 0.0) << "a full history is thinned";
  EXPECT_EQ(samples[0]["t"].get<double>(), 0.0) << "the history starts at the run's start";
  double last = -1;
  for (const auto& s : samples) {
    EXPECT_GT(s["t"].get<double>(), last);
    last = s["t"].get<double>();
    for (const char* key : {"behaviour", "state", "barrier", "lyapunov", "speed", "contact_force"})
      EXPECT_TRUE(s.contains(key)) << key;
    EXPECT_EQ(s["x"].size(), 3u);
    EXPECT_EQ(s["f_cmd"].size(), 3u);
  }
  EXPECT_GE(last, 30.0) << "the history reaches the present";
  // The frames carry the tool's orientation, the commanded force and the barriers
  // (the whiteboard's board: a half-space 1 cm under its top, as its margin says).
  const auto frame = nlohmann::json::parse(d->State());
  EXPECT_EQ(frame["R"].size(), 9u);
  EXPECT_EQ(frame["f_cmd"].size(), 3u);
  ASSERT_EQ(frame["barriers"].size(), 1u);
  EXPECT_EQ(frame["barriers"][0]["name"], "board");
  EXPECT_EQ(frame["barriers"][0]["kind"], "half_space");
  EXPECT_NEAR(frame["barriers"][0]["d"].get<double>(), 0.01, 1e-9);
  // A reset: a new episode, its history from its own start.
  EXPECT_EQ(d->Command(R"({"type": "reset"})").status, 200);
  nlohmann::json again;
  for (int i = 0; i < 200; ++i) {
    again = nlohmann::json::parse(client.Get("/api/history")->body);
    if (again["episode"] != h["episode"] && !again["samples"].empty()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_NE(again["episode"], h["episode"]);
  ASSERT_FALSE(again["samples"].empty());
  EXPECT_EQ(again["samples"][0]["t"].get<double>(), 0.0);
  d->Stop();
}

// Every task of examples/ is served as it is: its spec's observations and behaviours,
// the scene's bodies in the state, and an event of its own scene's vocabulary taken
// and seen (a guest comes into the handover, the cook into the kitchen).
TEST(Dashboard, ServesEveryTaskFromItsFiles) {
  struct Task {
    std::string file, event, person;
    std::size_t observations;
  };
  const std::vector<Task> tasks = {
      {"examples/mannequin.yaml", R"({"enter": "person"})", "person", 4},
      {"examples/kitchen.yaml", R"({"enter": "cook"})", "cook", 4},
      {"examples/handover.yaml", R"({"enter": "guest"})", "guest", 2},
  };
  for (const Task& task : tasks) {
    auto d = std::make_unique<Dashboard>(test::ScenarioRunner(task.file), test::TestOptions());
    std::string error;
    ASSERT_TRUE(d->Start(&error)) << task.file << ": " << error;
    httplib::Client client("127.0.0.1", d->port());
    client.set_read_timeout(5, 0);
    const auto info = client.Get("/api/info");
    ASSERT_TRUE(info) << task.file;
    const auto j = nlohmann::json::parse(info->body);
    EXPECT_EQ(j["observations"].size(), task.observations) << task.file;
    const std::string token = test::PageToken(d->port());
    const auto reply =
        client.Post("/api/command", {{"X-Rtlplan-Token", token}},
                    R"({"type": "event", "event": )" + task.event + "}", "application/json");
    ASSERT_TRUE(reply) << task.file;
    EXPECT_EQ(reply->status, 200) << task.file << ": " << reply->body;
    // The person's parts are drawn once the loop has taken the event.
    bool drawn = false;
    for (int i = 0; i < 200 && !drawn; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      const auto s = nlohmann::json::parse(d->State(), nullptr, false);
      if (!s.is_object() || !s.contains("visuals")) continue;
      for (const auto& v : s["visuals"]) {
        if (v.contains("name") && v["name"].get<std::string>().rfind(task.person, 0) == 0)
          drawn = true;
      }
    }
    EXPECT_TRUE(drawn) << task.file << ": no part of " << task.person << " in the state";
    d->Stop();
  }
}

TEST(Dashboard, RefusesServeOptionsThatWouldFreezeOrMislead) {
  // --speed 0, negative or NaN froze the loop; --port 99999 printed 99999
  // and listened elsewhere.
  struct Case {
    ServeOptions options;
    std::string says;
  };
  const auto with = [](auto change) {
    ServeOptions o = test::TestOptions();
    change(o);
    return o;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Case> cases = {
      {with([](ServeOptions& o) { o.speed = 0; }), "speed must lie in [0.05, 20], got 0"},
      {with([](ServeOptions& o) { o.speed = -1; }), "speed must lie in [0.05, 20], got -1"},
      {with([&](ServeOptions& o) { o.speed = nan; }), "speed must lie in [0.05, 20], got nan"},
      {with([&](ServeOptions& o) { o.speed = inf; }), "speed must lie in [0.05, 20], got inf"},
      {with([](ServeOptions& o) { o.speed = 21; }), "speed must lie in [0.05, 20], got 21"},
      {with([](ServeOptions& o) { o.port = 99999; }), "port must lie in [0, 65535], got 99999"},
      {with([](ServeOptions& o) { o.port = -1; }), "port must lie in [0, 65535], got -1"},
      {with([](ServeOptions& o) { o.host = ""; }), "host must be an address"},
      {with([](ServeOptions& o) { o.host = "127.0.0.1 evil"; }), "host must be an address"},
      {with([](ServeOptions& o) { o.allowed_hosts = {"a\r\nb"}; }), "allowed host"},
      {with([](ServeOptions& o) { o.frame_rate = 0; }), "frame_rate must lie in [1, 120]"},
      {with([](ServeOptions& o) { o.max_streams = 0; }), "max_streams must lie in [1, 1024]"},
      {with([](ServeOptions& o) { o.max_connections = 0; }), "max_connections must lie"},
      {with([](ServeOptions& o) { o.request_timeout_ms = 0; }), "request_timeout_ms must lie"},
      {with([](ServeOptions& o) { o.idle_timeout_ms = -5; }), "idle_timeout_ms must lie"},
      {with([](ServeOptions& o) { o.max_history = 10; }), "max_history must lie in [64, 65536]"},
  };
  for (const Case& c : cases) {
    EXPECT_NE(CheckServeOptions(c.options).find(c.says), std::string::npos)
        << CheckServeOptions(c.options);
    // The second front end is protected too: the dashboard itself refuses them.
    try {
      Dashboard d(test::WhiteboardRunner(), c.options);
      ADD_FAILURE() << "accepted: " << c.says;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("Dashboard: " + c.says), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(CheckServeOptions(test::TestOptions()), "");
  EXPECT_EQ(CheckServeOptions(ServeOptions{}), "");
}

TEST(Dashboard, StartFailsWithAMessageWhenThePageIsMissing) {
  ServeOptions o = test::TestOptions();
  o.web_dir = (testing::SourceDir() / "no-such-folder").string();
  Dashboard d(test::WhiteboardRunner(), o);
  std::string error;
  EXPECT_FALSE(d.Start(&error));
  EXPECT_NE(error.find("the page is missing"), std::string::npos) << error;
}

TEST(Dashboard, AReplayServesItsRunsAndTakesNoCommands) {
  // A short recorded run, read back twice (side by side).
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("rtlplan_replay_test_" + std::to_string(getpid()) + ".jsonl"))
                               .string();
  runtime::RunOptions ro;
  ro.duration = 2.0;
  runtime::RecordRun(*test::WhiteboardRunner(), path, ro);
  std::vector<runtime::Recording> runs;
  for (int i = 0; i < 2; ++i) runs.push_back(runtime::ReadRecording(path).value());
  const std::string json = runs[0].json;
  ServeOptions o = test::TestOptions();
  Dashboard d(std::move(runs), o);
  std::string error;
  ASSERT_TRUE(d.Start(&error)) << error;
  httplib::Client client("127.0.0.1", d.port());
  const auto info = client.Get("/api/info");
  ASSERT_TRUE(info);
  const nlohmann::json j = nlohmann::json::parse(info->body);
  EXPECT_EQ(j["mode"], "replay");
  ASSERT_EQ(j["runs"].size(), 2u);
  EXPECT_EQ(j["runs"][1]["frames"], 201);
  const auto run = client.Get("/api/recording/1");
  ASSERT_TRUE(run);
  EXPECT_EQ(run->status, 200);
  EXPECT_EQ(run->body, json);
  EXPECT_EQ(client.Get("/api/recording/2")->status, 404);
  EXPECT_EQ(client.Get("/api/stream?token=" + test::PageToken(d.port()))->status, 404);
  const auto cmd = client.Post("/api/command", {{"X-Rtlplan-Token", test::PageToken(d.port())}},
                               R"({"type": "pause"})", "application/json");
  ASSERT_TRUE(cmd);
  EXPECT_EQ(cmd->status, 409);
  EXPECT_NE(cmd->body.find("replay"), std::string::npos);
  d.Stop();
  EXPECT_THROW(Dashboard(std::vector<runtime::Recording>{}, o), std::invalid_argument);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace rtlplan::dashboard
