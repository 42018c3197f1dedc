#pragma once
/// @file
/// The live dashboard behind `rtlplan serve`: the closed loop paced to real time
/// (pause, step, slower, faster, reset) in its own thread, and an HTTP server for
/// the page and its data.
///
///     GET  /                    the page, with the server's token in it (and its
///                               bundle: app.js, app.css; style.css; elk-worker.min.js)
///     GET  /api/info            live: {"mode": "live"} and the scenario (InfoJson:
///                               observations, behaviours, the automaton, the scene);
///                               a replay: {"mode": "replay", "runs": [{path, frames, duration}]}
///     GET  /api/stream?token=T  live: server-sent events, one frame (runtime/recording.h) about
///                               30 times a second
///     GET  /api/notes?since=N   live: the episode's switches (with the planner's reasons),
///                               events and settled reaches numbered above N (the last
///                               kMaxNotes), {"episode", "seq", "switches", "events",
///                               "reaches"}; each frame carries "notes_seq" and "episode"
///     GET  /api/history         live: the episode so far, from t = 0, one short sample per
///                               frame (FrameMaker::Sample): {"episode", "spacing",
///                               "samples"}, at most ServeOptions::max_history of them;
///                               when full, every other sample is dropped and the spacing
///                               between those kept doubles, so the whole episode stays,
///                               ever more thinly (kMaxHistory: about 2.4 MB at most)
///     GET  /api/recording/I     a replay: recorded run I, checked (Recording::json)
///     POST /api/command         one JSON command, e.g.
///                               {"type": "event", "event": {"push": [0, 20, 0]}}
///
/// Commands: `event` {event: {...}} applies one event of the scene's vocabulary, the
/// one scenario files use (docs/scene-format.md §5; checked against the scene);
/// `observe` {name, value: true|false|null} overrides an observation of the spec
/// (null hands it back to the world); `pause`; `resume`; `step` {seconds}; `speed`
/// {value}; `reset`.
/// Every command is checked: a body over kMaxCommandBytes (16 KiB) is 413, however
/// it is sent (chunked too: it is never read past the cap); malformed JSON or an
/// unknown type 400, a value out of range or one the world refuses 422 — each with
/// a JSON message; nothing a client sends reaches the loop unchecked. The loop and
/// the server share only the command queue and the latest state text.
///
/// Over HTTP, only the page itself may drive the loop: a request must name one of
/// the server's hosts (127.0.0.1, localhost, [::1], the host it listens on, or
/// ServeOptions::allowed_hosts, with the port) or it is 421 (DNS rebinding); an
/// Origin or Sec-Fetch-Site from another site is 403; a command must be
/// `Content-Type: application/json` (else 415) and carry the per-server random
/// token the page is served with, in `X-Rtlplan-Token` (else 403); a bad
/// Content-Length or Transfer-Encoding is 400. Only the page's files are served,
/// each with its MIME type (anything else is 404), with X-Frame-Options: DENY, a
/// strict Content-Security-Policy, X-Content-Type-Options: nosniff and
/// Referrer-Policy: no-referrer. Event streams do not hold the request threads:
/// at most max_streams at once (beyond, 503 with a message), and at most
/// max_connections request connections (beyond, 503), each request read whole
/// within request_timeout_ms (else 408, and the connection is dropped). See
/// src/http_server.h for the design.
///
/// Listens on 127.0.0.1 unless told otherwise.
/// Allocates: yes (the server side).  Throws: see the constructor and Start.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rtlplan/runtime/recording.h"
#include "rtlplan/runtime/runner.h"

namespace rtlplan::dashboard {

/// Bounds of ServeOptions::speed and of the `speed` command: simulated s per wall s.
inline constexpr double kMinSpeed = 0.05;
inline constexpr double kMaxSpeed = 20.0;
/// The most recordings a replay shows together (overlaid or side by side).
inline constexpr std::size_t kMaxReplayRuns = 2;
/// The live episode's notes kept for /api/notes (switches, events and reaches together).
inline constexpr std::size_t kMaxNotes = 3000;
/// The largest command body accepted, bytes (16 KiB).
inline constexpr std::size_t kMaxCommandBytes = 16384;
/// The most samples /api/history keeps of the live episode (about 300 bytes each):
/// 4.5 min at 30 frames a second before the first thinning.
inline constexpr std::size_t kMaxHistory = 8192;

struct ServeOptions {
  std::string host = "127.0.0.1";  ///< address to listen on
  int port = 8080;                 ///< 0: any free port; else 1..65535
  std::string web_dir;             ///< the built page; empty: the one this build made
  double speed = 1.0;              ///< simulated seconds per wall second, [kMinSpeed, kMaxSpeed]
  double frame_rate = 30.0;        ///< state messages per second, [1, 120]
  std::vector<std::string> allowed_hosts;  ///< more names to answer to (Host), e.g. "myhost"
  int max_connections = 64;                ///< request connections at once, [1, 1024]; beyond: 503
  int max_streams = 32;                    ///< event streams at once, [1, 1024]; beyond: 503
  int request_timeout_ms = 5000;           ///< a request must arrive whole within, [100, 600000]
  int idle_timeout_ms = 5000;              ///< keep-alive: the next request must start within, same
  int max_history = static_cast<int>(kMaxHistory);  ///< samples /api/history keeps, [64, 65536]
};

/// The first thing wrong with `options`, e.g. "speed must lie in [0.05, 20], got 0";
/// empty if nothing is. Allocates.  Throws: no.
std::string CheckServeOptions(const ServeOptions& options);

/// The outcome of checking one command.
struct CommandReply {
  int status = 200;     ///< HTTP status
  std::string message;  ///< JSON {"ok": ..., "message": ...}
};

class Dashboard {
 public:
  /// @throws std::invalid_argument if CheckServeOptions(options) finds a problem (its
  /// message, after "Dashboard: "); std::runtime_error if the scenario cannot start.
  Dashboard(std::unique_ptr<runtime::Runner> runner, const ServeOptions& options);
  /// A replay of recorded runs (1 or 2, compared): no loop; GET
  /// /api/recording/I gives run I (Recording::json); a command is 409.
  /// @throws std::invalid_argument on bad options or a number of runs out of [1, 2].
  Dashboard(std::vector<runtime::Recording> runs, const ServeOptions& options);
  /// Watching a loop someone else ticks (`rtlplan bridge --serve`: the robot's state paces
  /// it): the same page and stream, from Watch calls in the ticking thread; `event` and
  /// `observe` commands reach the session, `pause`, `resume`, `step`, `speed` and `reset` are
  /// 409 (the robot's clock runs the episode). `runner` must outlive the dashboard.
  /// @throws std::invalid_argument on bad options.
  static std::unique_ptr<Dashboard> Watching(const runtime::Runner& runner,
                                             const ServeOptions& options);
  ~Dashboard();
  /// Watching: call after each tick, from the thread that ticks `session` (it makes the
  /// frames, at ServeOptions::frame_rate). Unwatch before the session goes.
  void Watch(runtime::Session& session);
  void Unwatch();

  /// Loads the page, binds and starts serving in background threads; false (and why)
  /// if the page is missing or it cannot bind. Call once.
  bool Start(std::string* error = nullptr);
  /// The port actually bound.
  int port() const noexcept;
  void Stop();

  /// Checks a command body and, if good, queues it. Thread-safe (the HTTP handler).
  CommandReply Command(const std::string& body);
  /// What the live loop has done so far (zeros in a replay). Thread-safe.
  struct LoopStats {
    double sim_seconds = 0;   ///< simulated time of the running episode
    std::uint64_t ticks = 0;  ///< 1 ms ticks run since Start (all episodes)
    double tick_us = 0;  ///< mean wall time per tick, µs (the session's Tick and the frame watcher)
    std::uint64_t frames = 0;  ///< stream frames made
    double frame_us = 0;       ///< mean wall time to make one, µs (in the loop's thread)
  };
  LoopStats Stats() const;
  /// /api/notes?since=N, as JSON text. Thread-safe.
  std::string Notes(std::uint64_t since) const;
  /// /api/history, as JSON text. Thread-safe.
  std::string History() const;
  /// /api/info and the latest /api/stream message, as JSON text.
  std::string Info() const;
  std::string State() const;

 private:
  Dashboard(std::vector<runtime::Recording> none, const ServeOptions& options, int watching);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Where this build put the page.
std::string DefaultWebDir();

}  // namespace rtlplan::dashboard
