#include "rtlplan/dashboard/dashboard.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <thread>

#include "http_server.h"
#include "rtlplan/automata/automaton.h"
#include "rtlplan/control/panda.h"
#include "rtlplan/core/json_keys.h"
#include "rtlplan/runtime/events.h"
#include "rtlplan/runtime/recording.h"
#include "rtlplan/sim/scene_world.h"

namespace rtlplan::dashboard {

namespace {

using Json = nlohmann::json;
using runtime::FrameMaker;
using runtime::InfoJson;
using runtime::Recording;

// The page's files, as served: path, file in the web folder, MIME type. Nothing else is.
struct WebFile {
  const char* path;
  const char* file;
  const char* mime;
};
constexpr WebFile kWebFiles[] = {
    {"/", "index.html", "text/html; charset=utf-8"},
    {"/index.html", "index.html", "text/html; charset=utf-8"},
    {"/app.js", "app.js", "text/javascript; charset=utf-8"},
    {"/app.css", "app.css", "text/css; charset=utf-8"},
    {"/elk-worker.min.js", "elk-worker.min.js", "text/javascript; charset=utf-8"},
    {"/style.css", "style.css", "text/css; charset=utf-8"},
};
// Where index.html receives the server's token.
constexpr const char* kTokenSlot = "<meta name=\"rtlplan-token\" content=\"\">";

CommandReply Reply(int status, const std::string& message) {
  Json j;
  j["ok"] = status == 200;
  j["message"] = message;
  return {status, j.dump(-1, ' ', false, Json::error_handler_t::replace)};
}

bool ReadFile(const std::string& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  out.assign(std::istreambuf_iterator<char>(in), {});
  return !in.bad();
}

std::string OutOf(const char* what, double value, double lo, double hi) {
  std::ostringstream s;
  s << what << " must lie in [" << lo << ", " << hi << "], got " << value;
  return s.str();
}

bool IsHostName(const std::string& h) {
  return !h.empty() && h.size() <= 255 && std::all_of(h.begin(), h.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_' ||
           c == ':' || c == '[' || c == ']';
  });
}

// A number in [lo, hi] from j[key]; false (and a message) otherwise.
bool Number(const Json& j, const char* key, double lo, double hi, double& out, std::string& why,
            bool required = true) {
  if (!j.contains(key)) {
    if (!required) return true;
    why = std::string("'") + key + "' is required";
    return false;
  }
  if (!j[key].is_number()) {
    why = std::string("'") + key + "' must be a number";
    return false;
  }
  out = j[key].get<double>();
  if (!std::isfinite(out) || out < lo || out > hi) {
    std::ostringstream s;
    s << "'" << key << "' must lie in [" << lo << ", " << hi << "], got " << j[key].dump();
    why = s.str();
    return false;
  }
  return true;
}

}  // namespace

std::string DefaultWebDir() { return RTLPLAN_DASHBOARD_WEB_DIR; }

std::string CheckServeOptions(const ServeOptions& o) {
  if (!IsHostName(o.host)) return "host must be an address or a host name, got '" + o.host + "'";
  if (o.port < 0 || o.port > 65535) return OutOf("port", o.port, 0, 65535) + " (0: any free port)";
  if (!(std::isfinite(o.speed) && o.speed >= kMinSpeed && o.speed <= kMaxSpeed))
    return OutOf("speed", o.speed, kMinSpeed, kMaxSpeed) + " (simulated seconds per second)";
  if (!(std::isfinite(o.frame_rate) && o.frame_rate >= 1 && o.frame_rate <= 120))
    return OutOf("frame_rate", o.frame_rate, 1, 120);
  for (const std::string& h : o.allowed_hosts)
    if (!IsHostName(h)) return "allowed host must be an address or a host name, got '" + h + "'";
  if (o.max_connections < 1 || o.max_connections > 1024)
    return OutOf("max_connections", o.max_connections, 1, 1024);
  if (o.max_streams < 1 || o.max_streams > 1024)
    return OutOf("max_streams", o.max_streams, 1, 1024);
  if (o.request_timeout_ms < 100 || o.request_timeout_ms > 600000)
    return OutOf("request_timeout_ms", o.request_timeout_ms, 100, 600000);
  if (o.idle_timeout_ms < 100 || o.idle_timeout_ms > 600000)
    return OutOf("idle_timeout_ms", o.idle_timeout_ms, 100, 600000);
  if (o.max_history < 64 || o.max_history > 65536)
    return OutOf("max_history", o.max_history, 64, 65536);
  return "";
}

struct Dashboard::Impl {
  std::unique_ptr<runtime::Runner> owned;   // live; null in a replay or when watching
  const runtime::Runner* runner = nullptr;  // live or watched; null in a replay
  bool watching = false;                    // the owner ticks the session (Watch)
  runtime::Session* watched = nullptr;      // under session_mutex
  std::unique_ptr<FrameMaker> watch_frames;
  std::chrono::steady_clock::time_point watch_next_frame{};
  // A frame of `session` for the stream, with the loop's fields; the notes remembered.
  void Publish(runtime::Session& live, FrameMaker& frames, bool finished);
  std::vector<Recording> runs;  // a replay's recordings
  ServeOptions options;
  std::unique_ptr<sim::World> checker;  // validates events without touching the loop's world
  // The loop thread's session, and what it shares.
  std::unique_ptr<runtime::Session> session;
  std::mutex session_mutex;  // the pointer changes on reset; Push comes from HTTP threads
  std::thread loop;
  std::atomic<bool> stop{false}, paused{false}, reset{false};
  std::atomic<double> speed{1.0}, step_budget{0.0};
  mutable std::mutex state_mutex;
  std::condition_variable state_changed;
  std::string state_text = "{}";
  std::uint64_t state_seq = 0;
  std::unique_ptr<detail::HttpServer> http;
  int bound_port = -1;
  std::string info_text;

  // The notes of the live episode (switches, events, reaches), each with its number:
  // frames may be skipped by a slow reader, notes are not; the page asks for them.
  struct Note {
    std::uint64_t seq;
    int kind;  // 0 switch, 1 event, 2 reach
    std::string json;
  };
  mutable std::mutex notes_mutex;
  std::deque<Note> notes;
  std::uint64_t note_seq = 0, episode = 0;
  std::string NotesSince(std::uint64_t since) const;
  // The live episode's history (/api/history): one sample per frame from t = 0, thinned
  // when full (ServeOptions::max_history): every other one dropped, the spacing doubled.
  mutable std::mutex history_mutex;
  std::vector<std::string> history;
  double history_spacing = 0.0, history_last_t = -1.0;
  void Remember(double t, std::string sample);
  std::string HistoryText() const;
  std::atomic<std::uint64_t> frames_made{0}, ticks_run{0};
  std::atomic<double> frame_us_total{0.0}, tick_us_total{0.0}, sim_seconds{0.0};

  void Loop();
};

Dashboard::Dashboard(std::unique_ptr<runtime::Runner> runner, const ServeOptions& options)
    : impl_(std::make_unique<Impl>()) {
  if (const std::string problem = CheckServeOptions(options); !problem.empty())
    throw std::invalid_argument("Dashboard: " + problem);
  impl_->owned = std::move(runner);
  impl_->runner = impl_->owned.get();
  impl_->options = options;
  impl_->speed = options.speed;
  impl_->checker = sim::MakeSceneWorld(impl_->runner->scenario().scene);
  impl_->info_text = "{\"mode\":\"live\"," + InfoJson(*impl_->runner).substr(1);
  if (impl_->options.web_dir.empty()) impl_->options.web_dir = DefaultWebDir();
}

Dashboard::Dashboard(std::vector<Recording> runs, const ServeOptions& options)
    : impl_(std::make_unique<Impl>()) {
  if (const std::string problem = CheckServeOptions(options); !problem.empty())
    throw std::invalid_argument("Dashboard: " + problem);
  if (runs.empty() || runs.size() > kMaxReplayRuns)
    throw std::invalid_argument("Dashboard: a replay shows 1 to " + std::to_string(kMaxReplayRuns) +
                                " recordings");
  impl_->options = options;
  Json info;
  info["mode"] = "replay";
  info["runs"] = Json::array();
  for (const Recording& r : runs)
    info["runs"].push_back({{"path", r.path}, {"frames", r.frames}, {"duration", r.duration}});
  impl_->info_text = info.dump(-1, ' ', false, Json::error_handler_t::replace);
  impl_->runs = std::move(runs);
  if (impl_->options.web_dir.empty()) impl_->options.web_dir = DefaultWebDir();
}

std::unique_ptr<Dashboard> Dashboard::Watching(const runtime::Runner& runner,
                                               const ServeOptions& options) {
  if (const std::string problem = CheckServeOptions(options); !problem.empty())
    throw std::invalid_argument("Dashboard: " + problem);
  std::unique_ptr<Dashboard> d(new Dashboard(std::vector<Recording>{}, options, 0));
  Impl& m = *d->impl_;
  m.runner = &runner;
  m.watching = true;
  m.checker = sim::MakeSceneWorld(runner.scenario().scene);
  m.info_text = "{\"mode\":\"live\",\"watching\":true," + InfoJson(runner).substr(1);
  return d;
}

Dashboard::Dashboard(std::vector<Recording>, const ServeOptions& options, int)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  if (impl_->options.web_dir.empty()) impl_->options.web_dir = DefaultWebDir();
}

void Dashboard::Watch(runtime::Session& session) {
  Impl& m = *impl_;
  if (!m.watching) return;
  if (m.watched != &session) {
    {
      std::lock_guard<std::mutex> lock(m.session_mutex);
      m.watched = &session;
    }
    m.watch_frames = std::make_unique<FrameMaker>(*m.runner);
    m.Remember(session.time(), m.watch_frames->Sample(session));
  }
  m.watch_frames->AfterTick(session);
  ++m.ticks_run;
  const auto now = std::chrono::steady_clock::now();
  if (now < m.watch_next_frame) return;
  m.watch_next_frame = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(1.0 / m.options.frame_rate));
  m.sim_seconds = session.time();
  m.Publish(session, *m.watch_frames, session.finished());
}

void Dashboard::Unwatch() {
  Impl& m = *impl_;
  if (m.watched != nullptr && m.watch_frames) m.Publish(*m.watched, *m.watch_frames, true);
  std::lock_guard<std::mutex> lock(m.session_mutex);
  m.watched = nullptr;
}

Dashboard::~Dashboard() { Stop(); }

void Dashboard::Impl::Loop() {
  using Clock = std::chrono::steady_clock;
  runtime::RunOptions run;
  run.duration = std::max(runner->scenario().duration, 600.0);
  {
    std::lock_guard<std::mutex> lock(session_mutex);
    session = owned->Start(run);
  }
  auto frames = std::make_unique<FrameMaker>(*runner);
  Remember(0.0, frames->Sample(*session));  // the history starts at the episode's start
  auto wall = Clock::now();
  double sim_at_wall = 0.0;
  auto next_frame = Clock::now();
  while (!stop) {
    if (reset.exchange(false)) {
      std::lock_guard<std::mutex> lock(session_mutex);
      session.reset();
      session = owned->Start(run);
      frames = std::make_unique<FrameMaker>(*runner);
      {
        std::lock_guard<std::mutex> notes_lock(notes_mutex);
        std::lock_guard<std::mutex> history_lock(history_mutex);
        notes.clear();
        history.clear();
        history_spacing = 0.0;
        history_last_t = -1.0;
        ++episode;
      }
      Remember(0.0, frames->Sample(*session));
      wall = Clock::now();
      sim_at_wall = 0.0;
    }
    const auto now = Clock::now();
    if (paused) {
      // Stepping while paused: run the requested simulated time at once.
      double budget = step_budget.exchange(0.0);
      while (budget > 0 && !session->finished()) {
        session->Tick();
        frames->AfterTick(*session);
        budget -= 1e-3;
      }
      wall = now;
      sim_at_wall = session->time();
    } else {
      // Paced: simulated time follows the wall clock times the speed factor.
      const double target =
          sim_at_wall + std::chrono::duration<double>(now - wall).count() * speed.load();
      int ticks = 0;
      const auto started = Clock::now();
      while (session->time() < target && !session->finished() && ticks < 2000) {
        session->Tick();
        frames->AfterTick(*session);
        ++ticks;
      }
      if (ticks > 0) {
        tick_us_total = tick_us_total.load() +
                        std::chrono::duration<double, std::micro>(Clock::now() - started).count();
        ticks_run += static_cast<std::uint64_t>(ticks);
      }
      sim_seconds = session->time();
      if (ticks == 2000) {  // fell behind: do not try to catch up forever
        wall = now;
        sim_at_wall = session->time();
      }
    }
    if (now >= next_frame) {
      next_frame = now + std::chrono::duration_cast<Clock::duration>(
                             std::chrono::duration<double>(1.0 / options.frame_rate));
      Publish(*session, *frames, session->finished());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

void Dashboard::Impl::Publish(runtime::Session& live, FrameMaker& frames, bool finished) {
  using Clock = std::chrono::steady_clock;
  const auto made = Clock::now();
  Json extra;
  extra["paused"] = paused.load();
  extra["speed_factor"] = speed.load();
  extra["finished"] = finished;
  // The loop's own cost, for the page's status line.
  const std::uint64_t n = ticks_run.load(), f = frames_made.load();
  extra["loop"] = {{"tick_us", n ? tick_us_total.load() / static_cast<double>(n) : 0.0},
                   {"frame_us", f ? frame_us_total.load() / static_cast<double>(f) : 0.0}};
  FrameMaker::Notes fresh;
  std::string text = frames.Frame(live, true, &fresh);
  Remember(live.time(), frames.Sample(live));
  {
    std::lock_guard<std::mutex> notes_lock(notes_mutex);
    int kind = 0;
    for (auto* list : {&fresh.switches, &fresh.events, &fresh.reaches}) {
      for (std::string& note : *list) notes.push_back({++note_seq, kind, std::move(note)});
      ++kind;
    }
    while (notes.size() > kMaxNotes) notes.pop_front();
    // The frame says how far the notes go.
    extra["notes_seq"] = note_seq;
    extra["episode"] = episode;
  }
  // The loop's fields, appended to the frame (both are JSON objects' text).
  const std::string fields = extra.dump();
  text.back() = ',';
  text.append(fields, 1, std::string::npos);
  frame_us_total = frame_us_total.load() +
                   std::chrono::duration<double, std::micro>(Clock::now() - made).count();
  ++frames_made;
  {
    std::lock_guard<std::mutex> lock(state_mutex);
    state_text = std::move(text);
    ++state_seq;
  }
  state_changed.notify_all();
}

CommandReply Dashboard::Command(const std::string& body) {
  Impl& m = *impl_;
  if (!m.runner) return Reply(409, "this is a replay of recorded runs: it takes no commands");
  if (body.size() > kMaxCommandBytes)
    return Reply(413, "a command is at most " + std::to_string(kMaxCommandBytes) + " bytes");
  Json j;
  try {
    j = Json::parse(body);
  } catch (const Json::exception& e) {  // malformed, or a number out of range (1e999)
    return Reply(400, std::string("invalid JSON: ") + e.what());
  }
  // (nlohmann keeps the last of two equal keys: {"type":"pause","type":"reset"} would reset.)
  if (const std::optional<DuplicateKey> twice = FindDuplicateKey(body))
    return Reply(400, "the key '" + twice->key + "' is given twice (at byte " +
                          std::to_string(twice->offset + 1) + ")");
  if (!j.is_object() || !j.contains("type") || !j["type"].is_string())
    return Reply(400, "a command is a JSON object with a string 'type'");
  const std::string type = j["type"].get<std::string>();
  // Each command takes its own fields and no others: a field it does not read is a mistake.
  {
    static const std::map<std::string, std::set<std::string>> kFields = {
        {"pause", {"type"}},           {"resume", {"type"}},
        {"reset", {"type"}},           {"speed", {"type", "value"}},
        {"step", {"type", "seconds"}}, {"observe", {"type", "name", "value"}},
        {"event", {"type", "event"}}};
    if (const auto known = kFields.find(type); known != kFields.end()) {
      for (const auto& item : j.items()) {
        if (!known->second.count(item.key()))
          return Reply(400, "a '" + type + "' command has no field '" + item.key() + "'");
      }
    }
  }
  std::string why;
  runtime::LiveCommand c;
  sim::WorldEvent& e = c.event;
  if (m.watching &&
      (type == "pause" || type == "resume" || type == "reset" || type == "speed" || type == "step"))
    return Reply(409,
                 "this run is watched, not driven: the robot's clock runs it (a bridged "
                 "run takes events and observations only)");
  if (type == "pause" || type == "resume") {
    m.paused = type == "pause";
    return Reply(200, type == "pause" ? "paused" : "running");
  }
  if (type == "reset") {
    m.reset = true;
    return Reply(200, "reset");
  }
  if (type == "speed") {
    double v = 1;
    if (!Number(j, "value", kMinSpeed, kMaxSpeed, v, why)) return Reply(422, why);
    m.speed = v;
    return Reply(200, "speed set");
  }
  if (type == "step") {
    double v = 0.1;
    if (!Number(j, "seconds", 0.001, 10.0, v, why, false)) return Reply(422, why);
    m.paused = true;
    m.step_budget = m.step_budget.load() + v;
    return Reply(200, "stepping");
  }
  if (type == "observe") {
    if (!j.contains("name") || !j["name"].is_string())
      return Reply(422, "'name' must be an observation's name");
    const int index = m.runner->spec().ObservationIndex(j["name"].get<std::string>());
    if (index < 0)
      return Reply(422, "'" + j["name"].get<std::string>() + "' is not an observation of the spec");
    if (!j.contains("value") || !(j["value"].is_boolean() || j["value"].is_null()))
      return Reply(422, "'value' must be true, false or null (back to the world)");
    c.kind = runtime::LiveCommand::Kind::kOverride;
    c.observation = index;
    c.value = j["value"].is_null() ? -1 : (j["value"].get<bool>() ? 1 : 0);
  } else if (type == "event") {
    // The world's events, in the same vocabulary as the scenario files.
    if (!j.contains("event") || !j["event"].is_object())
      return Reply(422, "an event command carries {\"event\": {\"push\": [0, 20, 0], ...}}");
    std::string refused;
    if (!runtime::DecodeEventJson(j["event"].dump(), *m.checker, e, refused))
      return Reply(422, refused);
  } else {
    return Reply(400, "unknown command type '" + type +
                          "' (expected event, observe, pause, resume, step, speed, reset)");
  }
  std::lock_guard<std::mutex> lock(m.session_mutex);
  runtime::Session* target = m.watching ? m.watched : m.session.get();
  if (target == nullptr || !target->Push(c)) return Reply(503, "the loop is busy: try again");
  return Reply(200, "queued");
}

std::string Dashboard::Info() const { return impl_->info_text; }

std::string Dashboard::Impl::NotesSince(std::uint64_t since) const {
  std::lock_guard<std::mutex> lock(notes_mutex);
  std::string lists[3];
  for (const Note& n : notes) {
    if (n.seq <= since) continue;
    std::string& l = lists[n.kind];
    l += l.empty() ? "" : ",";
    l += n.json;
  }
  return "{\"episode\":" + std::to_string(episode) + ",\"seq\":" + std::to_string(note_seq) +
         ",\"switches\":[" + lists[0] + "],\"events\":[" + lists[1] + "],\"reaches\":[" + lists[2] +
         "]}";
}

std::string Dashboard::Notes(std::uint64_t since) const { return impl_->NotesSince(since); }

void Dashboard::Impl::Remember(double t, std::string sample) {
  std::lock_guard<std::mutex> lock(history_mutex);
  // Paused, the frames repeat one time: it is kept once.
  if (t <= history_last_t || t - history_last_t < history_spacing - 1e-9) return;
  if (history.size() >= static_cast<std::size_t>(options.max_history)) {
    // Full: every other sample goes (the first stays), and from now on half as many come.
    std::size_t kept = 1;
    for (std::size_t i = 2; i < history.size(); i += 2) history[kept++] = std::move(history[i]);
    history.resize(kept);
    history_spacing = history_spacing > 0 ? 2 * history_spacing : 2.0 / options.frame_rate;
  }
  history.push_back(std::move(sample));
  history_last_t = t;
}

std::string Dashboard::Impl::HistoryText() const {
  // The two locks in the order a reset takes them: the episode and its samples agree.
  std::lock_guard<std::mutex> notes_lock(notes_mutex);
  std::lock_guard<std::mutex> lock(history_mutex);
  const std::uint64_t at = episode;
  std::size_t bytes = 64;
  for (const std::string& h : history) bytes += h.size() + 1;
  std::string out;
  out.reserve(bytes);
  out += "{\"episode\":" + std::to_string(at) + ",\"spacing\":" + Json(history_spacing).dump() +
         ",\"samples\":[";
  for (std::size_t i = 0; i < history.size(); ++i) {
    if (i > 0) out += ',';
    out += history[i];
  }
  out += "]}";
  return out;
}

std::string Dashboard::History() const { return impl_->HistoryText(); }

Dashboard::LoopStats Dashboard::Stats() const {
  const Impl& m = *impl_;
  LoopStats s;
  s.sim_seconds = m.sim_seconds.load();
  s.ticks = m.ticks_run.load();
  s.tick_us = s.ticks ? m.tick_us_total.load() / static_cast<double>(s.ticks) : 0.0;
  s.frames = m.frames_made.load();
  s.frame_us = s.frames ? m.frame_us_total.load() / static_cast<double>(s.frames) : 0.0;
  return s;
}

std::string Dashboard::State() const {
  std::lock_guard<std::mutex> lock(impl_->state_mutex);
  return impl_->state_text;
}

bool Dashboard::Start(std::string* error) {
  Impl& m = *impl_;
  if (m.http) {
    if (error) *error = "the dashboard was started already";
    return false;
  }
  detail::HttpConfig config;
  config.host = m.options.host;
  config.port = m.options.port;
  config.allowed_hosts = m.options.allowed_hosts;
  config.max_connections = m.options.max_connections;
  config.max_streams = m.options.max_streams;
  config.request_timeout_ms = m.options.request_timeout_ms;
  config.idle_timeout_ms = m.options.idle_timeout_ms;
  config.max_body = kMaxCommandBytes;
  m.http = std::make_unique<detail::HttpServer>(config);
  detail::HttpServer& s = *m.http;
  // The page's files, read once; index.html gets the token the commands must carry.
  for (const WebFile& f : kWebFiles) {
    std::string body;
    const std::string file = m.options.web_dir + "/" + f.file;
    if (!ReadFile(file, body)) {
      if (error) *error = "the page is missing: no file " + file + " (was the front end built?)";
      return false;
    }
    if (std::string_view(f.file) == "index.html") {
      const std::size_t at = body.find(kTokenSlot);
      if (at == std::string::npos) {
        if (error) *error = file + " has no " + kTokenSlot + " for the token";
        return false;
      }
      body.replace(at, std::strlen(kTokenSlot),
                   "<meta name=\"rtlplan-token\" content=\"" + s.token() + "\">");
    }
    s.AddFile(f.path, std::move(body), f.mime);
  }
  s.AddJson("/api/info", [this] { return Info(); });
  if (!m.runner) {
    // A replay: the recordings, checked when they were read, and nothing to command.
    for (std::size_t i = 0; i < m.runs.size(); ++i) {
      const std::string* json = &m.runs[i].json;
      s.AddJson("/api/recording/" + std::to_string(i), [json] { return *json; });
    }
    s.AddCommand("/api/command", [this](const std::string& body) {
      const CommandReply r = Command(body);
      return detail::HttpReply{r.status, r.message};
    });
    if (!s.Start(error)) return false;
    m.bound_port = s.port();
    return true;
  }
  s.AddCommand("/api/command", [this](const std::string& body) {
    CommandReply r;
    try {
      r = Command(body);
    } catch (const std::exception& e) {  // nothing a client sends may take the server down
      r = Reply(400, std::string("bad command: ") + e.what());
    }
    return detail::HttpReply{r.status, r.message};
  });
  s.AddJsonSince("/api/notes", [&m](std::uint64_t since) { return m.NotesSince(since); });
  s.AddJson("/api/history", [&m] { return m.HistoryText(); });
  s.AddEventStream("/api/stream", [&m](std::uint64_t& seq, std::string& text) {
    std::unique_lock<std::mutex> lock(m.state_mutex);
    m.state_changed.wait_for(lock, std::chrono::milliseconds(100),
                             [&] { return m.state_seq != seq || m.stop; });
    if (m.state_seq == seq || m.state_text == "{}") return false;
    seq = m.state_seq;
    text = m.state_text;
    return true;
  });
  if (!s.Start(error)) return false;
  m.bound_port = s.port();
  if (m.watching) return true;  // the owner's thread makes the frames (Watch)
  m.loop = std::thread([&m] { m.Loop(); });
  // Wait for the first state, so that a client that connects at once sees one.
  for (int i = 0; i < 200 && State() == "{}"; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  return true;
}

int Dashboard::port() const noexcept { return impl_->bound_port; }

void Dashboard::Stop() {
  Impl& m = *impl_;
  m.stop = true;
  m.state_changed.notify_all();
  if (m.http) m.http->Stop();
  if (m.loop.joinable()) m.loop.join();
}

}  // namespace rtlplan::dashboard
