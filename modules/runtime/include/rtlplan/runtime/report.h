#pragma once
/// @file
/// What a run leaves behind: the log (CSV, one row per log period: time, q, x,
/// ẋ_ref, behaviour, automaton state and state-set size, σu, barrier and Lyapunov
/// values, η, contact force; the JSON Lines log, a recording the dashboard
/// replays, is apps/dashboard's recording.h) and a report — a Markdown summary with
/// SVG plots (the tool path on the board or body, the behaviour timeline against
/// the events, B, V and η over time, the contact force) and verdicts: the trace
/// satisfies the spec (trace monitor), every STL deadline met and by how much, the
/// smallest safety-barrier value, what the world says (stains removed, …), pushes
/// recovered, and loop timing.
/// Allocates: yes.  Throws: std::runtime_error when a file cannot be written.
#include <string>

#include "rtlplan/runtime/runner.h"

namespace rtlplan::runtime {

/// Writes the run's log as CSV. @throws std::runtime_error if it cannot be written.
void WriteLog(const RunResult& result, const std::string& path);

/// Makes the folder `dir` (and its parents) unless it is one already.
/// @throws std::runtime_error naming the folder and the reason when it cannot be made
/// (a file is in the way, /dev/null, no permission, an empty path).
void MakeOutputFolder(const std::string& dir);

/// How the report's figures are set: their width (the height follows each figure's
/// shape; text is 9 pt, 7.5 pt at 4.5 in and below) and whether a PDF of each is written
/// beside its SVG.
struct ReportOptions {
  double width_in = 7.0;  ///< in: 7 a page, 3.5 a column of a two-column paper
  bool pdf = false;
};

/// Writes `dir`/report.md and its figures (path, timeline, barriers, lyapunov, force: SVG,
/// and PDF with `options.pdf`); returns the report's path.
/// @throws std::runtime_error naming the file when one cannot be written.
std::string WriteReport(const RunResult& result, const std::string& dir,
                        const ReportOptions& options = {});

/// A few lines for the terminal: verdicts and figures.
std::string Summary(const RunResult& result);

/// What a reader must know before the verdicts, as indented lines (empty when neither):
/// a run cut short (and how many of the scenario's events it did not reach), and each
/// event that changed nothing, with the world's reason.
std::string RunNotes(const RunResult& result);

}  // namespace rtlplan::runtime
