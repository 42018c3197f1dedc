#pragma once
/// @file
/// A run as the dashboard's page sees it, live or recorded: the scenario's
/// description (`InfoJson`: observations, behaviours, the automaton, the scene),
/// and one frame per period (`FrameMaker`: the arm's joints and tool, the world's
/// visuals, the planner's committed state, its consistent state set and its plan,
/// the barriers and the tracking, the switches with the planner's reasons, the
/// events and the reach deadlines as they settle). The live stream sends these
/// frames; `RecordRun` writes them, one per log period, as the JSON Lines log of
/// `rtlplan run --format jsonl`; `ReadRecording` reads such a log back, checked,
/// for `rtlplan serve --replay`. docs/formats.md §6 gives the format.
///
/// Allocates: yes.  Throws: std::runtime_error when a file cannot be written;
/// `ReadRecording` reports every mistake in the file as a located diagnostic.
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "rtlplan/core/result.h"
#include "rtlplan/runtime/runner.h"

namespace rtlplan::runtime {

/// The recording format's version (the first line's "rtlplan_recording").
inline constexpr int kRecordingVersion = 1;
/// Bounds of what ReadRecording accepts (a page holds a recording in memory: a 60 s
/// run is 7 MB and 6,000 frames).
inline constexpr std::size_t kMaxRecordingBytes = std::size_t{256} << 20;  ///< 256 MiB
inline constexpr std::size_t kMaxRecordingLine = std::size_t{4} << 20;     ///< 4 MiB per line
inline constexpr std::size_t kMaxRecordingFrames = 200000;
/// RecordRun writes at most this many frames: a run longer than 1,000 s at the default
/// 10 ms log period is recorded at a longer period (3,600 s: every 36 ms).
inline constexpr std::size_t kMaxWrittenFrames = 100000;

/// The page's description of the runner's scenario, as JSON text.
std::string InfoJson(const runtime::Runner& runner);

/// Watches one session and makes the page's frames. Call `AfterTick` after every
/// tick (it notes each switch of behaviour with the planner's explanation, made at
/// that tick), and `Frame` when a frame is due.
class FrameMaker {
 public:
  explicit FrameMaker(const runtime::Runner& runner);
  ~FrameMaker();
  FrameMaker(const FrameMaker&) = delete;
  FrameMaker& operator=(const FrameMaker&) = delete;

  /// Cheap unless the behaviour switched this tick. Call from the ticking thread.
  void AfterTick(const runtime::Session& session);
  /// The frame now, as a JSON object's text. `full`: every field; otherwise the
  /// world's visuals, the state set and the enabled edges only when they changed
  /// since the last frame (a reader carries them forward). Either way, the notes
  /// since the last frame: switches, events that happened, reaches that settled.
  /// With `notes`, the notes go
  /// there (one JSON object's text each) instead of into the frame: a live stream may
  /// skip frames, so the dashboard keeps them apart. Call from the ticking thread.
  struct Notes {
    std::vector<std::string> switches, events, reaches;
  };
  std::string Frame(const runtime::Session& session, bool full, Notes* notes = nullptr);
  /// The frame now in short, for a live page's history of the episode (what its
  /// plots, its timeline and the 3-D view's trails draw), as a JSON object's text with
  /// the frame's keys: t, behaviour, state, status, barrier, stl_barrier, V, eta, speed,
  /// force, person_distance, x, target, f_cmd. Call from the ticking thread.
  std::string Sample(const runtime::Session& session) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Runs one episode of `runner` and writes its recording to `path`: a header line
/// (the format's version and InfoJson), one frame every `options.log_every` or
/// longer (kMaxWrittenFrames), starting at t = 0, and an end line with the verdicts
/// and every reach. Makes the file's folder if it is missing.
/// @throws std::runtime_error if the file cannot be written.
runtime::RunResult RecordRun(runtime::Runner& runner, const std::string& path,
                             const runtime::RunOptions& options = {});

/// A recording read back and checked, as the page takes it.
struct Recording {
  std::string path;
  std::string
      json;  ///< {"path", "info", "frames": [...], "end": {...}}, re-made from what was checked
  std::size_t frames = 0;
  double duration = 0;  ///< s, the last frame's time
};

/// Reads a recording written by RecordRun. Every mistake is an error with the line
/// and column: not JSON, a missing or mistyped field, a number that is not finite
/// or out of its range, a time that goes back, a state the automaton does not
/// have, a behaviour or an observation the header does not name, more than the
/// bounds above.
Result<Recording> ReadRecording(const std::string& path);
/// The same, on a recording's text; `source` names it in the diagnostics.
Result<Recording> ParseRecording(std::string_view text, const std::string& source);

}  // namespace rtlplan::runtime
