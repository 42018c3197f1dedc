#pragma once
/// @file
/// The live dashboard behind `rtlplan serve`: the closed loop paced to real time
/// (pause, step, slower, faster, reset) in its own thread, and an HTTP server for
/// the page and its data.
///
///     GET  /                 the page (and its scripts, three.js among them)
///     GET  /api/info         the scenario: observations, behaviours, the automaton
///     GET  /api/stream       server-sent events: the state, about 30 times a second
///     POST /api/command      one JSON command, e.g. {"type": "stain", "at": [0.45, 0.2]}
///
/// Commands: `set` {name, value: true|false|null} overrides an observation of the
/// spec (null hands it back to the world); `stain` {at: [x, y], radius}; `push`
/// {force: [fx, fy, fz], duration}; `drop_eraser`; `choose` / `gesture` / `person`
/// {value}; `dry_towel`; `pause`; `resume`; `step` {seconds}; `speed` {value}; `reset`.
/// Every request is checked: a body over 4 KiB is 413, malformed JSON or an unknown
/// type 400, a value out of range or one the world refuses 422 — each with a
/// message; nothing a client sends reaches the loop unchecked. The loop and the
/// server share only the command queue and the latest state text.
/// Listens on 127.0.0.1 unless told otherwise.
/// Allocates: yes (the server side).  Throws: std::runtime_error when it cannot bind.
#include <memory>
#include <string>

#include "rtlplan/runtime/runner.h"

namespace rtlplan::dashboard {

struct ServeOptions {
  std::string host = "127.0.0.1";
  int port = 8080;           ///< 0: any free port
  std::string web_dir;       ///< the built page; empty: the one this build made
  double speed = 1.0;        ///< simulated seconds per wall second
  double frame_rate = 30.0;  ///< state messages per second
};

/// The outcome of checking one command.
struct CommandReply {
  int status = 200;     ///< HTTP status
  std::string message;  ///< JSON {"ok": ..., "message": ...}
};

class Dashboard {
 public:
  /// @throws std::runtime_error if the runner's scenario cannot start.
  Dashboard(std::unique_ptr<runtime::Runner> runner, const ServeOptions& options);
  ~Dashboard();

  /// Binds and starts serving in background threads; false (and why) if it cannot bind.
  bool Start(std::string* error = nullptr);
  /// The port actually bound.
  int port() const noexcept;
  void Stop();

  /// Checks a command body and, if good, queues it. Thread-safe (the HTTP handler).
  CommandReply Command(const std::string& body);
  /// /api/info and the latest /api/stream message, as JSON text.
  std::string Info() const;
  std::string State() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Where this build put the page.
std::string DefaultWebDir();

}  // namespace rtlplan::dashboard
